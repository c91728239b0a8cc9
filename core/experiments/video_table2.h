#pragma once
// The survey's Table 2 (raw-pixel video, MODELS.md section 5, after the original toolbox's
// demHighDimVargplvm3.m): which frames train and test, which pixels are missing, the k-NN
// baseline, the error measures, and VGPDS on a clip (trained on the training frames, then the
// missing pixels of the test frames reconstructed from the present ones, or from time alone).
// Data arrive as VideoFrames (grey levels 0-255); io/ reads them.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/experiments/video_frames.h"
#include "core/numerics/optimizer.h"
#include "core/numerics/progress.h"

namespace motionlab {

// One row of Table 2: the clip's split, mask and model settings.
struct VideoProtocol {
  std::string name;              // "missa", "ocean", "dog"
  std::vector<int> train, test;  // 0-based frame indices
  std::vector<bool> missing;     // per column of a frame (true: missing on every test frame)
  std::string missingRule;       // e.g. "top 70 of 128 rows"
  std::string timeKernel;        // VGPDS time kernel, e.g. "matern32+bias+white"
  int initialLatentDim = 20;
  unsigned splitSeed = 0;                // Ocean's random blocks (0 where the split is fixed)
  double surveyVgpds = 0, surveyNn = 0;  // the survey's MAE figures
  int surveyQ = 0;
};

// The protocols, for a clip of `frames` frames of height x width pixels (channels 1):
//  missa: blocks of 4 frames alternating train / test from train, frames 48 63 78 86 96 111
//         118 (1-based, those the clip has) moved into training; top round(0.545 h) rows missing;
//         Matern 3/2 time kernel; initial Q 25.
//  ocean: the first min(150, frames) frames; random blocks of 1-8 frames alternating from
//         train (std::mt19937 seeded by splitSeed), the last 5 frames training; left
//         round(0.625 w) columns missing; RBF time kernel; initial Q 20.
//  dog:   training all but the last 7 frames, test the last 7; left round(0.588 w) columns
//         missing; RBF + periodic time kernel; initial Q 35.
// std::invalid_argument for an unknown name or a clip too short for the split.
VideoProtocol videoProtocol(const std::string& name, int frames, int height, int width,
                            unsigned splitSeed = 1);
const std::vector<std::string>& videoProtocolNames();  // missa, ocean, dog

// The time stamps of the toolbox: linspace(0, 2 pi, F + 1)(1:F) for a clip of F frames, so
// frame f (0-based) sits at 2 pi (f + 1) / F.
Eigen::VectorXd videoTimeStamps(int frames);

struct PixelErrors {
  double mae = 0;  // mean |prediction - truth| over the missing pixels of all test frames
  double mse = 0;  // mean squared error over the same pixels
  long long count = 0;
};
// prediction and truth: test frames x D (grey levels); only the missing columns are read.
PixelErrors missingPixelErrors(const Eigen::MatrixXd& prediction, const Eigen::MatrixXd& truth,
                               const std::vector<bool>& missing);

// k-NN on the present pixels: squared Euclidean distance to every training frame, missing
// pixels = mean of the k nearest training frames. Returns one prediction per k = 1..maxK
// (test frames x D; present columns copied from the test frames).
std::vector<Eigen::MatrixXd> nearestNeighbourVideo(const Eigen::MatrixXd& train,
                                                   const Eigen::MatrixXd& test,
                                                   const std::vector<bool>& missing, int maxK);

struct VideoSchedule {
  // Training, L-BFGS, the fixed-noise warm-up included. The warm-up is long (300 iterations)
  // and starts at a lower signal-to-noise ratio than the toolbox's 100: measured on the three
  // clips (docs/BENCHMARKS.md, "Third round"), 50 warm-up iterations at SNR 100 let Dog's
  // signal variance collapse to 0 (the data explained as noise, bound -1.26e7) and Missa's end
  // at a bound of -2.5e4; 300 at SNR 20 reach -9.5e6 and +2.8e5 after 1000 iterations, and
  // -9.3e6 and +3.2e5 after 3000 (still rising slowly; the toolbox ran 16,000-20,000).
  int iterations = 3000;
  int fixedBetaIterations = 300;  // warm-up with beta and the signal variance fixed
  double signalToNoise = 20.0;    // initial var(Y) * beta
  // The time kernel's initial inverse width (RBF, Matern, periodic) is this over the squared
  // range of all the clip's time stamps, its white variance timeWhiteVariance: the video
  // demo's invWidthMultDyn = 100 and whiteVar = 0.1 (vargplvmInitDynKernel.m). 0: the
  // model's CMU-35 default (30 over the training range squared; Matern width 1).
  double timeInverseWidthMultiplier = 100.0;
  double timeWhiteVariance = 0.1;
  int testIterations = 100;                            // test-time optimisation of the test latents
  int latentDim = 0;                                   // 0: the protocol's initial Q
  OptimiserMethod optimiser = OptimiserMethod::Lbfgs;  // training (test time: L-BFGS)
  // Seeded initialisation: the latent start (PCA, unit variance per dimension) and the
  // inducing inputs each get N(0, initialJitter^2) noise drawn from `seed`
  // (GpTrainingOptions::initialJitter); the split (Ocean's splitSeed) does not depend on it.
  unsigned seed = 1;
  double initialJitter = 0.1;
  // Restarts of the training optimiser after a line-search failure (a fresh L-BFGS memory
  // from the point reached), within `iterations` in all.
  int restarts = 20;
  // false: each method's test-frame prediction is scored and dropped (VideoMethodResult::
  // prediction stays empty), so at most one T x D prediction is alive at a time.
  bool keepPredictions = true;
};

// The warm-up of the schedule above for another iteration budget: 30% of it, rounded, at most
// 300.
int videoFixedNoiseIterations(int iterations);

struct VideoMethodResult {
  // "vgpds", "vgpds (joint)", "vgpds (re-optimised)", "vgpds (time only)", "nn k=1" ..
  std::string method;
  PixelErrors errors;
  int latentKept = 0;  // ARD dimensions kept (VGPDS), 0 for NN
  double seconds = 0;
  Eigen::MatrixXd prediction;  // test frames x D, grey levels (empty: !keepPredictions)
};

struct VideoRunResult {
  // vgpds, vgpds (joint), vgpds (re-optimised), vgpds (time only), nn k=1..5
  std::vector<VideoMethodResult> methods;
  std::vector<double> boundTrace;  // the training bound per evaluation
  std::string stopReason;          // the optimiser's, for the last training phase
  int restarts = 0;                // line-search failures the training went on after
  double trainingSeconds = 0;
  int parameters = 0;
};

// Trains VGPDS on the protocol's training frames (data centred per pixel and divided by one
// global standard deviation, the toolbox's sqrt(var(Ytr(:))); inducing points = the training
// frames, mapping kernel ARD RBF + bias + white), reconstructs the test frames' missing pixels with
// the fixed-mask variants (core/gp/fixed_mask_reconstruction.h: decoupled, and joint with training
// fixed; core/gp/fixed_mask_reoptimise.h: the toolbox's, training latents, time kernel and
// inducing inputs re-optimised with the test block) and from time alone, and runs k-NN. The
// table's row is the decoupled variant.
VideoRunResult runVideoTable2(const VideoFrames& clip, const VideoProtocol& protocol,
                              const VideoSchedule& schedule, ProgressObserver* observer = nullptr);

}  // namespace motionlab
