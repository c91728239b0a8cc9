// The physics report, the cleanup and the gait report, on the CMU-35 skeleton: a real trial's
// figures held, a motion with known contacts and a known slide detected and fixed, a clean
// motion left alone, clamping, and the refusals.
#include <gtest/gtest.h>

#include "core/motion/gait_report.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/foot_cleanup.h"
#include "core/physics/physics_report.h"
#include "io/asf_amc.h"
#include "test_support.h"

namespace motionlab {
namespace {

using test_support::cmuData;
using test_support::expectInvalid;

PhysicsMotion trial(const std::string& name) {
  PhysicsMotion motion;
  motion.skeleton = readAsf(cmuData("35.asf"));
  motion.frames = readAmc(cmuData(name + ".amc"), motion.skeleton).frames;
  motion.frameRate = 120.0;
  motion.metresPerUnit = asfLengthToMetres(motion.skeleton);
  return motion;
}
const PhysicsMotion& walk01() {
  static const PhysicsMotion motion = trial("35_01");
  return motion;
}

TEST(PhysicsReport, FindsFeetAndUnitsOfTheCmuSkeleton) {
  const auto feet = findFeet(walk01().skeleton);
  EXPECT_EQ(walk01().skeleton.bones[static_cast<size_t>(feet[0].foot)].name, "lfoot");
  EXPECT_EQ(walk01().skeleton.bones[static_cast<size_t>(feet[1].tibia)].name, "rtibia");
  EXPECT_EQ(walk01().skeleton.bones[static_cast<size_t>(feet[1].toes)].name, "rtoes");
  EXPECT_NEAR(walk01().metresPerUnit, 0.0254 / 0.45, 1e-12);
  std::string name;
  EXPECT_NEAR(inferMetresPerUnit(walk01().skeleton, &name), 0.0254 / 0.45, 1e-12);
  EXPECT_NE(name.find("CMU"), std::string::npos);
}

// The report of CMU 35_01 (120 fps), held: a real walk has a planted foot that barely moves.
TEST(PhysicsReport, RealCmuTrialHeld) {
  std::array<FootTrack, 2> tracks;
  const PhysicsReport r = physicsReport(walk01(), {}, &tracks);
  EXPECT_EQ(r.frames, 358);
  for (const FootSummary& foot : r.feet) {
    EXPECT_GE(foot.spans, 2);
    EXPECT_LE(foot.spans, 4);
    EXPECT_GT(foot.plantedShare, 0.3);
    EXPECT_LT(foot.plantedShare, 0.8);
    EXPECT_LT(foot.plantedSpeed, 0.25);
  }
  // Figures of this code on 35_01 (a change to any measure shows here).
  EXPECT_EQ(r.feet[0].spans, 3);
  EXPECT_EQ(r.feet[1].spans, 3);
  EXPECT_NEAR(std::max(r.feet[0].maxDrift, r.feet[1].maxDrift), 97.27, 0.05);
  EXPECT_NEAR(r.ground.floorHeight, 0.01630, 0.00005);
  EXPECT_NEAR(r.penetrationMean, 0.156, 0.002);
  EXPECT_NEAR(r.meanJerk, 4737.5, 1.0);
  // The subject's wrists and thumbs leave their ASF limits (35.asf's rwrist ry, lthumb rz).
  EXPECT_EQ(r.asfLimits.outside, 988);
  EXPECT_EQ(r.asfLimits.worstChannel, "lthumb.rz");
  EXPECT_NEAR(r.asfLimits.maxExcess, 24.125, 0.001);
  EXPECT_FALSE(r.empiricalLimits.available);
  EXPECT_EQ(r.balance.segmentsFound, 14);
  EXPECT_NEAR(r.skatingRatio, 0.3855, 0.0005);
  EXPECT_EQ(r.balance.slowFrames, 0);  // a steady walk: the centre of mass never slows down
}

// The jerk by part partitions the joints: its parts, weighted by their joint counts, give the
// mean jerk; the real walk carries most of its jerk at the feet (heel strike, toe-off).
TEST(PhysicsReport, JerkByPartPartitionsTheJointsOfARealWalk) {
  const PhysicsReport r = physicsReport(walk01());
  const JerkByPart& parts = r.jerkParts;
  ASSERT_EQ(parts.perJoint.size(), walk01().skeleton.bones.size() + 1);
  ASSERT_EQ(parts.names.size(), parts.perJoint.size());
  EXPECT_EQ(parts.names[0], "root");
  EXPECT_EQ(parts.names[5], "ltoes");
  double sum = 0.0;
  for (double jerk : parts.perJoint) sum += jerk;
  EXPECT_NEAR(sum / static_cast<double>(parts.perJoint.size()), r.meanJerk, 1e-9 * r.meanJerk);
  // CMU-35: 6 foot points, 5 other bone ends (head, fingers, thumbs), 19 other joints.
  EXPECT_NEAR((parts.root + 6.0 * parts.feet + 5.0 * parts.otherEnds + 19.0 * parts.rest) / 31.0,
              r.meanJerk, 1e-9 * r.meanJerk);
  EXPECT_GT(parts.feet, 1.5 * parts.rest);
  EXPECT_GT(parts.feet, 1.5 * parts.root);
  // Figures of this code on 35_01 at 120 fps.
  EXPECT_NEAR(parts.root, 2830.6, 1.0);
  EXPECT_NEAR(parts.feet, 8042.0, 1.0);
  const std::string json = physicsReportJson(r);
  EXPECT_NE(json.find("\"jerk_by_part_m_s3\": {\"root\": "), std::string::npos) << json;
  EXPECT_NE(json.find("\"ltoes\": "), std::string::npos) << json;
}

// Jerk put into one joint shows in that joint's part only: the left toes flapping at the frame
// rate move the toe tip alone, so only the feet part is nonzero.
TEST(PhysicsReport, JerkByPartPlacesJerkWhereTheMotionIs) {
  PhysicsMotion motion = walk01();
  motion.frames = Eigen::MatrixXd::Zero(60, motion.skeleton.channelCount());
  const int toes = motion.skeleton.findBone("ltoes");
  const int toeChannel = motion.skeleton.firstChannelOfBone(toes);
  for (int f = 0; f < 60; ++f) motion.frames(f, toeChannel) = (f % 2) ? 10.0 : -10.0;
  const PhysicsReport r = physicsReport(motion);
  const JerkByPart& parts = r.jerkParts;
  for (size_t j = 0; j < parts.perJoint.size(); ++j)
    if (j == static_cast<size_t>(toes) + 1)
      EXPECT_GT(parts.perJoint[j], 1000.0);
    else
      EXPECT_NEAR(parts.perJoint[j], 0.0, 1e-6) << parts.names[j];
  EXPECT_NEAR(parts.feet, parts.perJoint[static_cast<size_t>(toes) + 1] / 6.0, 1e-9);
  EXPECT_EQ(parts.root, 0.0);
  EXPECT_NEAR(parts.otherEnds, 0.0, 1e-6);
  EXPECT_NEAR(parts.rest, 0.0, 1e-6);
}

// Names from a motion file reach the JSON as valid strings.
TEST(PhysicsReport, JsonEscapesNamesFromTheFile) {
  PhysicsMotion motion = walk01();
  motion.frames = motion.frames.topRows(20).eval();
  for (AsfBone& bone : motion.skeleton.bones)
    if (bone.name == "head") bone.name = "he\"ad\\1";
  const std::string json = physicsReportJson(physicsReport(motion));
  EXPECT_NE(json.find("\"he\\\"ad\\\\1\": "), std::string::npos) << json;
}

TEST(PhysicsReport, RefusesBadOptionsAndSkeletonsWithoutFeet) {
  PhysicsReportOptions options;
  options.contact.heightThreshold = -0.05;
  expectInvalid([&] { physicsReport(walk01(), options); },
                "contact height threshold must be positive");
  options.contact = ContactOptions{};
  options.contact.exitFactor = 0.5;
  expectInvalid([&] { physicsReport(walk01(), options); }, "exit factor must be at least 1");
  options.contact = ContactOptions{};
  options.contact.speedWindow = 0;
  expectInvalid([&] { physicsReport(walk01(), options); }, "speed window");
  PhysicsMotion footless = walk01();
  for (AsfBone& bone : footless.skeleton.bones)
    if (bone.name == "rfoot") bone.name = "rpaw";
  expectInvalid([&] { physicsReport(footless, {}); }, "no right foot");
  PhysicsMotion noRate = walk01();
  noRate.frameRate = 0.0;
  expectInvalid([&] { physicsReport(noRate, {}); }, "frame rate must be positive");
  CleanupOptions cleanup;
  cleanup.blendFrames = -1;
  expectInvalid([&] { cleanupMotion(walk01(), cleanup); }, "blend frames");
}

TEST(PhysicsCleanup, ClampingRespectsTheAsfLimits) {
  PhysicsMotion motion = walk01();
  motion.frames = motion.frames.topRows(40).eval();  // eval: a block of itself (ASan)
  Eigen::MatrixXd frames = motion.frames;
  const int knee = motion.skeleton.firstChannelOfBone(motion.skeleton.findBone("ltibia"));
  frames.col(knee).array() += 200.0;  // past the knee's 170 degrees
  frames(3, knee + 1) -= 400.0;       // the next bone far below its limit
  const Eigen::MatrixXd before = frames;
  ASSERT_GT(asfLimitSummary(motion.skeleton, frames).outside, 0);
  const int moved = clampToLimits(motion.skeleton, frames);
  EXPECT_GT(moved, 40);
  const LimitSummary after = asfLimitSummary(motion.skeleton, frames);
  EXPECT_EQ(after.outside, 0);
  EXPECT_GT(after.checked, 0);
  for (Eigen::Index f = 0; f < frames.rows(); ++f) {
    EXPECT_DOUBLE_EQ(frames(f, knee), 170.0);
    for (Eigen::Index c = 0; c < frames.cols(); ++c)
      if (frames(f, c) != before(f, c)) {
        // Only values outside their limits moved, and onto the nearest limit.
        const LimitSummary single = asfLimitSummary(motion.skeleton, before.row(f));
        EXPECT_GT(single.outside, 0);
      }
  }
  // The root and unlimited values are untouched.
  EXPECT_EQ(frames.leftCols(6), before.leftCols(6));
}

TEST(PhysicsCleanup, CleanMotionIsLeftUnchanged) {
  // Standing in the rest pose (feet on the floor, nothing outside a limit) while the arms swing.
  PhysicsMotion motion = walk01();
  motion.frames = Eigen::MatrixXd::Zero(90, motion.skeleton.channelCount());
  const int shoulder = motion.skeleton.firstChannelOfBone(motion.skeleton.findBone("lhumerus"));
  for (int f = 0; f < 90; ++f) motion.frames(f, shoulder) = 30.0 * std::sin(0.1 * f);
  ASSERT_EQ(asfLimitSummary(motion.skeleton, motion.frames).outside, 0);
  const CleanupResult result = cleanupMotion(motion);
  EXPECT_LE((result.frames - motion.frames).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(result.framesChanged, 0);
  const PhysicsReport report = physicsReport(motion);
  EXPECT_EQ(report.feet[0].spans, 1);
  EXPECT_NEAR(report.feet[0].maxDrift, 0.0, 1e-9);
  EXPECT_EQ(report.penetrationMean, 0.0);
  EXPECT_GT(report.meanJerk, 0.0);                                 // the arm swings
  EXPECT_EQ(report.balance.supported, report.balance.slowFrames);  // standing balanced
  EXPECT_EQ(report.balance.segmentsFound, 14);
}

// Known contacts by construction (the real walk with its planted feet pinned by the cleanup),
// then a known slide (the root drifting 3 cm/s sideways): detected, and fixed back.
TEST(PhysicsCleanup, SyntheticSlideIsDetectedAndFixed) {
  const CleanupResult pinned = cleanupMotion(walk01());
  PhysicsMotion base = walk01();
  base.frames = pinned.frames;
  PhysicsReportOptions same;
  same.ground = &pinned.ground;
  std::array<FootTrack, 2> baseTracks;
  const PhysicsReport clean = physicsReport(base, same, &baseTracks);
  for (const FootSummary& foot : clean.feet) EXPECT_LE(foot.maxDrift, 2.0);

  PhysicsMotion slid = base;
  const double perFrame = 0.03 / base.frameRate / base.metresPerUnit;
  for (Eigen::Index f = 0; f < slid.frames.rows(); ++f) slid.frames(f, 0) += perFrame * f;
  std::array<FootTrack, 2> slidTracks;
  const PhysicsReport before = physicsReport(slid, same, &slidTracks);
  for (size_t side = 0; side < 2; ++side) {
    EXPECT_EQ(slidTracks[side].spans.size(), baseTracks[side].spans.size());
    for (size_t s = 0; s < before.feet[side].spanDrift.size(); ++s) {
      const ContactSpan& span = slidTracks[side].spans[s];
      const double expected = 30.0 * (span.length() - 1) / base.frameRate;  // mm
      EXPECT_NEAR(before.feet[side].spanDrift[s], expected, 2.0 + 0.1 * expected);
    }
  }
  const CleanupResult fixed = cleanupMotion(slid);
  PhysicsMotion after = slid;
  after.frames = fixed.frames;
  std::array<FootTrack, 2> afterTracks;
  const PhysicsReport report = physicsReport(after, same, &afterTracks);
  for (size_t side = 0; side < 2; ++side) {
    EXPECT_LE(report.feet[side].maxDrift, 2.0);
    // Pinned where the slid foot stood on average: the base position plus the mean slide.
    for (const ContactSpan& span : slidTracks[side].spans) {
      const double meanSlide = perFrame * base.metresPerUnit * (span.start + span.end - 1) / 2.0;
      const int middle = (span.start + span.end) / 2;
      const Eigen::Vector3d wanted =
          baseTracks[side].ball.col(middle) + Eigen::Vector3d(meanSlide, 0.0, 0.0);
      EXPECT_LT((afterTracks[side].ball.col(middle) - wanted).norm(), 0.004);
    }
  }
  EXPECT_LE(report.penetrationMean, 0.0 + 1e-12);
}

// What the cleanup pins is what the measurement of its result calls planted: the blend next to
// a span slows the foot, so the result's own contacts can reach past the pinned frames; those
// are pinned too. At 30 fps with the feet sliding (as generated walks' do) before this, spans
// of the cleaned motion kept up to 70 mm of drift in their last frames.
TEST(PhysicsCleanup, TheCleanedMotionsOwnContactsDoNotSlide) {
  PhysicsMotion at30 = walk01();
  at30.frames.resize(walk01().frames.rows() / 4, walk01().frames.cols());
  for (Eigen::Index f = 0; f < at30.frames.rows(); ++f)
    at30.frames.row(f) = walk01().frames.row(4 * f);
  at30.frameRate = 30.0;
  // m/s taken off the root's advance (it walks along +Z, channel root.TZ): the planted feet
  // slide forward, as a generated walk's do when its legs lag the root. Without the extra
  // pinning these kept 8-27 mm of drift.
  for (const double slide : {0.1, 0.2, 0.3, 0.4}) {
    PhysicsMotion slid = at30;
    const double perFrame = slide / slid.frameRate / slid.metresPerUnit;
    for (Eigen::Index f = 0; f < slid.frames.rows(); ++f) slid.frames(f, 2) -= perFrame * f;
    const CleanupResult fixed = cleanupMotion(slid);
    PhysicsMotion after = slid;
    after.frames = fixed.frames;
    PhysicsReportOptions same;
    same.ground = &fixed.ground;
    const PhysicsReport report = physicsReport(after, same);
    for (const FootSummary& foot : report.feet)
      EXPECT_LE(foot.maxDrift, 2.0) << "slide " << slide << " m/s";
  }
}

// The ground pass: a 30 fps walk sunk 3 cm into the floor for single frames here and there
// (as generated walks dip) comes out with no penetration, and the root's raise has no corner
// (the maximum of shifted blend curves had steps in its slope where the frame setting it
// changed): a smaller third difference.
TEST(PhysicsCleanup, TheGroundPassRaisesWithoutCorners) {
  PhysicsMotion at30 = walk01();
  at30.frames.resize(walk01().frames.rows() / 4, walk01().frames.cols());
  for (Eigen::Index f = 0; f < at30.frames.rows(); ++f)
    at30.frames.row(f) = walk01().frames.row(4 * f);
  at30.frameRate = 30.0;
  const double sink = 0.03 / at30.metresPerUnit;  // root.TY lowered 3 cm
  PhysicsMotion dipped = at30;
  for (Eigen::Index f = 10; f + 10 < dipped.frames.rows(); f += 13) dipped.frames(f, 1) -= sink;
  CleanupOptions groundOnly;
  groundOnly.skate = false;
  groundOnly.limits = false;
  const CleanupResult fixed = cleanupMotion(dipped, groundOnly);
  PhysicsMotion after = dipped;
  after.frames = fixed.frames;
  PhysicsReportOptions same;
  same.ground = &fixed.ground;
  EXPECT_LE(physicsReport(after, same).penetrationMean, 1e-12);
  EXPECT_GT(fixed.framesRaised, 0);
  const Eigen::VectorXd raise = (fixed.frames.col(1) - dipped.frames.col(1)) * at30.metresPerUnit;
  EXPECT_GE(raise.minCoeff(), 0.0);
  double third = 0.0;
  for (Eigen::Index f = 3; f < raise.size(); ++f)
    third =
        std::max(third, std::abs(raise(f) - 3 * raise(f - 1) + 3 * raise(f - 2) - raise(f - 3)));
  // A 3 cm jump in one frame would give 9 cm here; the maximum of shifted blend curves (the
  // pass before) gave 8.6 mm, the dilated and averaged raise gives 5.4 mm.
  EXPECT_LT(third, 0.0065) << "largest third difference of the raise, m";
}

TEST(GaitReport, RealWalkAtThirtyFramesPerSecond) {
  PhysicsMotion motion = walk01();
  Eigen::MatrixXd every4(motion.frames.rows() / 4, motion.frames.cols());
  for (Eigen::Index f = 0; f < every4.rows(); ++f) every4.row(f) = motion.frames.row(4 * f);
  motion.frames = every4;
  motion.frameRate = 30.0;
  std::array<FootTrack, 2> tracks;
  physicsReport(motion, {}, &tracks);
  const auto feet = findFeet(motion.skeleton);
  std::array<GaitLeg, 2> legs;
  for (size_t side = 0; side < 2; ++side) {
    legs[side].femur = feet[side].femur;
    legs[side].tibia = feet[side].tibia;
    for (const ContactSpan& span : tracks[side].spans) legs[side].footStrikes.push_back(span.start);
  }
  GaitOptions options;
  options.frameRate = 30.0;
  options.metresPerUnit = motion.metresPerUnit;
  const GaitReport gait = gaitReport(motion.skeleton, motion.frames, legs, options);
  EXPECT_EQ(gait.windows.size(), 1u);
  // The table: real walks 1.24-1.30 m/s with a 55-57 degree knee range.
  EXPECT_NEAR(gait.tail.rootSpeed, 1.2877, 0.001);
  EXPECT_NEAR(gait.tail.cadence, 125.0, 0.01);
  EXPECT_NEAR(gait.tail.stepLength, 0.6181, 0.001);
  EXPECT_NEAR(gait.tail.kneeRange, 55.28, 0.01);
  EXPECT_NEAR(gait.tail.hipRange, 43.53, 0.01);
  options.windowSeconds = -1.0;
  expectInvalid([&] { gaitReport(motion.skeleton, motion.frames, legs, options); },
                "window seconds");
  const GaitReference reference = gaitReference({gait.tail, gait.tail});
  EXPECT_TRUE(compareGait(gait.tail, reference).within);
  GaitMeasures slow = gait.tail;
  slow.rootSpeed *= 0.5;
  EXPECT_FALSE(compareGait(slow, reference).within);
}

}  // namespace
}  // namespace motionlab
