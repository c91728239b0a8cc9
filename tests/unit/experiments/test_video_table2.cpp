// Table 2's protocol pieces (core/experiments/video_table2.h): the splits and masks of the
// three clips, the error measures, k-NN on the present pixels, and VGPDS beating k-NN on a
// synthetic video of a blob moving along a smooth path.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>

#include "core/experiments/video_table2.h"

using namespace motionlab;

TEST(VideoTable2, MissaSplitAlternatesBlocksOfFourAndMovesTheToolboxFrames) {
  const VideoProtocol p = videoProtocol("missa", 128, 128, 128);
  EXPECT_EQ(p.train.size(), 71u);  // 16 blocks of 4 + the 7 moved frames
  EXPECT_EQ(p.test.size(), 57u);
  const std::set<int> train(p.train.begin(), p.train.end());
  for (int f : {0, 1, 2, 3, 8, 47, 62, 77, 85, 95, 110, 117}) EXPECT_TRUE(train.count(f)) << f;
  for (int f : {4, 7, 12, 127}) EXPECT_FALSE(train.count(f)) << f;
  // The top round(0.545 * 128) = 70 rows are missing.
  EXPECT_EQ(std::count(p.missing.begin(), p.missing.end(), true), 70 * 128);
  EXPECT_TRUE(p.missing[69 * 128 + 127]);
  EXPECT_FALSE(p.missing[70 * 128]);
  EXPECT_EQ(p.timeKernel, "matern32+bias+white");
  EXPECT_EQ(p.initialLatentDim, 25);
}

TEST(VideoTable2, OceanSplitIsSeededBlocksOfOneToEightEndingInTraining) {
  const VideoProtocol a = videoProtocol("ocean", 250, 8, 16, 7);
  const VideoProtocol b = videoProtocol("ocean", 250, 8, 16, 7);
  const VideoProtocol c = videoProtocol("ocean", 250, 8, 16, 8);
  EXPECT_EQ(a.train, b.train);
  EXPECT_NE(a.train, c.train);
  EXPECT_EQ(a.train.size() + a.test.size(), 150u);  // the first 150 frames
  EXPECT_EQ(a.train.front(), 0);
  for (int f = 145; f < 150; ++f)
    EXPECT_NE(std::find(a.train.begin(), a.train.end(), f), a.train.end()) << f;
  // Runs of consecutive test frames are 1..8 long.
  int run = 0;
  for (int f = 0; f < 150; ++f) {
    const bool test = std::find(a.test.begin(), a.test.end(), f) != a.test.end();
    run = test ? run + 1 : 0;
    EXPECT_LE(run, 8);
  }
  // The left round(0.625 * 16) = 10 columns of every row are missing.
  EXPECT_EQ(std::count(a.missing.begin(), a.missing.end(), true), 8 * 10);
  EXPECT_TRUE(a.missing[16 + 9]);
  EXPECT_FALSE(a.missing[16 + 10]);
}

TEST(VideoTable2, DogExtrapolatesTheLastSevenFrames) {
  const VideoProtocol p = videoProtocol("dog", 60, 36, 64);
  EXPECT_EQ(p.train.size(), 53u);
  EXPECT_EQ(p.test.front(), 53);
  EXPECT_EQ(p.test.back(), 59);
  EXPECT_EQ(std::count(p.missing.begin(), p.missing.end(), true), 36 * 38);  // round(37.6)
  EXPECT_EQ(p.timeKernel, "rbf+periodic+bias+white");
  EXPECT_THROW(videoProtocol("waves", 60, 36, 64), std::invalid_argument);
}

TEST(VideoTable2, TimeStampsAreTheToolboxLinspace) {
  const Eigen::VectorXd t = videoTimeStamps(4);
  EXPECT_NEAR(t(0), 2 * M_PI / 4, 1e-15);
  EXPECT_NEAR(t(3), 2 * M_PI, 1e-15);
}

TEST(VideoTable2, ErrorsCountOnlyMissingPixels) {
  Eigen::MatrixXd truth(2, 3), prediction(2, 3);
  truth << 10, 20, 30, 40, 50, 60;
  prediction << 12, 99, 27, 40, -50, 61;
  const PixelErrors e = missingPixelErrors(prediction, truth, {true, false, true});
  EXPECT_EQ(e.count, 4);
  EXPECT_DOUBLE_EQ(e.mae, (2 + 3 + 0 + 1) / 4.0);
  EXPECT_DOUBLE_EQ(e.mse, (4 + 9 + 0 + 1) / 4.0);
  EXPECT_THROW(missingPixelErrors(prediction, truth, {false, false, false}), std::invalid_argument);
}

TEST(VideoTable2, NearestNeighboursUsePresentPixelsAndAverageTheKNearest) {
  Eigen::MatrixXd train(3, 2), test(1, 2);
  // Column 0 present, column 1 missing.
  train << 0, 100, 1, 200, 5, 300;
  test << 0.9, -1;
  const std::vector<Eigen::MatrixXd> p = nearestNeighbourVideo(train, test, {false, true}, 3);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[0](0, 1), 200);  // nearest on column 0: training frame 1
  EXPECT_DOUBLE_EQ(p[1](0, 1), 150);
  EXPECT_DOUBLE_EQ(p[2](0, 1), 200);
  EXPECT_DOUBLE_EQ(p[0](0, 0), 0.9);  // present pixels are kept
  EXPECT_THROW(nearestNeighbourVideo(train, test, {false, true}, 4), std::invalid_argument);
}

TEST(VideoTable2, VgpdsBeatsNearestNeighboursOnASyntheticMovingBlob) {
  // A Gaussian blob moving along a smooth closed path: 48 frames of 12 x 12 pixels.
  VideoFrames clip;
  clip.width = clip.height = 12;
  const int frames = 48;
  clip.values.resize(frames, 144);
  for (int f = 0; f < frames; ++f) {
    const double phase = 2 * M_PI * f / 24.0;
    const double cx = 5.5 + 3.5 * std::cos(phase), cy = 5.5 + 3.5 * std::sin(phase);
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c)
        clip.values(f, clip.column(r, c)) =
            30 + 200 * std::exp(-((r - cy) * (r - cy) + (c - cx) * (c - cx)) / 6.0);
  }
  const VideoProtocol protocol = videoProtocol("missa", frames, 12, 12);
  VideoSchedule schedule;
  schedule.iterations = 120;
  schedule.fixedBetaIterations = 30;
  schedule.testIterations = 60;
  schedule.latentDim = 4;
  const VideoRunResult run = runVideoTable2(clip, protocol, schedule);
  ASSERT_EQ(run.methods.size(), 9u);
  EXPECT_EQ(run.methods[0].method, "vgpds");
  EXPECT_EQ(run.methods[1].method, "vgpds (joint)");
  EXPECT_EQ(run.methods[2].method, "vgpds (re-optimised)");
  EXPECT_EQ(run.methods[3].method, "vgpds (time only)");
  double bestNn = 1e300;
  for (const VideoMethodResult& m : run.methods)
    if (m.method.rfind("nn", 0) == 0) bestNn = std::min(bestNn, m.errors.mae);
  EXPECT_LT(run.methods[0].errors.mae, bestNn);
  EXPECT_LT(run.methods[2].errors.mae, bestNn);  // the toolbox's procedure beats k-NN too
  EXPECT_GT(run.methods[0].latentKept, 0);
  EXPECT_GT(run.boundTrace.back(), run.boundTrace.front());
}

TEST(VideoTable2, DroppingPredictionsKeepsTheScoresAndSeedsMoveTheStart) {
  // A blob on a smooth path (as above, smaller): the scores do not depend on whether the
  // predictions are kept, and two seeds of the initial jitter give two different fits.
  VideoFrames clip;
  clip.width = clip.height = 8;
  const int frames = 32;
  clip.values.resize(frames, 64);
  for (int f = 0; f < frames; ++f) {
    const double phase = 2 * M_PI * f / 16.0;
    const double cx = 3.5 + 2.5 * std::cos(phase), cy = 3.5 + 2.5 * std::sin(phase);
    for (int r = 0; r < 8; ++r)
      for (int c = 0; c < 8; ++c)
        clip.values(f, clip.column(r, c)) =
            30 + 200 * std::exp(-((r - cy) * (r - cy) + (c - cx) * (c - cx)) / 4.0);
  }
  const VideoProtocol protocol = videoProtocol("dog", frames, 8, 8);
  VideoSchedule schedule;
  schedule.iterations = 30;
  schedule.fixedBetaIterations = 10;
  schedule.testIterations = 10;
  schedule.latentDim = 3;
  const VideoRunResult kept = runVideoTable2(clip, protocol, schedule);
  schedule.keepPredictions = false;
  const VideoRunResult dropped = runVideoTable2(clip, protocol, schedule);
  ASSERT_EQ(kept.methods.size(), dropped.methods.size());
  for (size_t i = 0; i < kept.methods.size(); ++i) {
    EXPECT_EQ(kept.methods[i].method, dropped.methods[i].method);
    EXPECT_EQ(kept.methods[i].errors.mae, dropped.methods[i].errors.mae) << kept.methods[i].method;
    EXPECT_EQ(kept.methods[i].prediction.rows(), 7);
    EXPECT_EQ(dropped.methods[i].prediction.size(), 0);
  }
  // The kept predictions hold the present pixels as observed.
  const Eigen::MatrixXd& vgpds = kept.methods[0].prediction;
  EXPECT_EQ(vgpds(0, 63), clip.values(protocol.test[0], 63));
  schedule.seed = 2;
  const VideoRunResult other = runVideoTable2(clip, protocol, schedule);
  EXPECT_NE(other.boundTrace.front(), dropped.boundTrace.front());
  EXPECT_EQ(other.methods[4].errors.mae, dropped.methods[4].errors.mae);  // k-NN: no seed
  EXPECT_EQ(other.methods[4].method, "nn k=1");
}
