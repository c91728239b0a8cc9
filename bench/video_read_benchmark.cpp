// What decoding video files in the helper process (io/video_container.h) costs: the frames of a
// container (default: the bundled sea-wave AVI, 250 frames of 352 x 288, colour) decoded by the
// helper and received here, against the same frames decoded in this process by
// cv::VideoCapture; the header likewise; and readVideo as a whole (the helper, then grey / crop
// / resize / flattening into doubles). Prints the best of N repetitions of each. Usage:
// motionlab_bench_video_read [VIDEO] [repetitions]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "io/datasets.h"
#include "io/video.h"
#include "io/video_container.h"

using namespace motionlab;

namespace {

template <typename F>
double bestSeconds(int repetitions, F&& run) {
  double best = 1e300;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    run();
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path =
      argc > 1 ? argv[1] : bundledDataDirectory() + "/video/ocean-dyntex-seawave/seawave.avi";
  const int repetitions = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  VideoReadOptions colour;
  colour.colour = true;
  int frames = 0;
  const double helper =
      bestSeconds(repetitions, [&] { frames = readVideo(path, colour).frames(); });
  int received = 0;
  const double throughHelper = bestSeconds(repetitions, [&] {
    ContainerDecoder decoder(path, false);
    cv::Mat frame;
    int index = 0;
    received = 0;
    while (decoder.next(frame, index)) ++received;
    decoder.finish();
  });
  int decoded = 0;
  const double inProcess = bestSeconds(repetitions, [&] {
    cv::VideoCapture capture(path, cv::CAP_FFMPEG);
    cv::Mat frame;
    decoded = 0;
    while (capture.read(frame)) ++decoded;
  });
  const double probe = bestSeconds(repetitions, [&] {
    ContainerDecoder decoder(path, true);
    decoder.finish();
  });
  const double open = bestSeconds(repetitions, [&] {
    cv::VideoCapture capture(path, cv::CAP_FFMPEG);
    (void)capture.get(cv::CAP_PROP_FRAME_COUNT);
  });
  std::printf("%s: %d frames (%d through the helper, %d decoded in process), best of %d\n",
              path.c_str(), frames, received, decoded, repetitions);
  std::printf("frames decoded by the helper, received  %8.1f ms\n", 1e3 * throughHelper);
  std::printf("frames decoded in process               %8.1f ms\n", 1e3 * inProcess);
  std::printf("header from the helper                  %8.1f ms\n", 1e3 * probe);
  std::printf("header in process                       %8.1f ms\n", 1e3 * open);
  std::printf("readVideo (colour, doubles)             %8.1f ms\n", 1e3 * helper);
  return 0;
}
