#pragma once
// A clip of video frames as the GP models see it: one frame per row, one column per pixel
// value, in grey levels 0-255 (doubles). The flattening order is part of the format:
//   column = (row * width + col) * channels + channel       (row-major, channels innermost)
// and its exact inverse is pixelOf(column). Grey clips have 1 channel, colour ones 3 (B, G, R,
// OpenCV's order).
#include <Eigen/Core>
#include <string>

namespace motionlab {

struct VideoFrames {
  Eigen::MatrixXd values;  // frames x (height * width * channels)
  int width = 0, height = 0, channels = 1;
  double fps = 25.0;
  std::string codec;  // as read ("gray8", "mp4v", "jpeg sequence", ...), informational

  int frames() const { return static_cast<int>(values.rows()); }
  Eigen::Index pixelValues() const { return static_cast<Eigen::Index>(width) * height * channels; }
  Eigen::Index column(int row, int col, int channel = 0) const {
    return (static_cast<Eigen::Index>(row) * width + col) * channels + channel;
  }
  struct Pixel {
    int row, col, channel;
  };
  Pixel pixelOf(Eigen::Index column) const {
    const Eigen::Index perRow = static_cast<Eigen::Index>(width) * channels;
    return Pixel{static_cast<int>(column / perRow), static_cast<int>((column % perRow) / channels),
                 static_cast<int>(column % channels)};
  }
};

}  // namespace motionlab
