// Video frames as QImages (video_image.h) through OpenCV core / imgproc: saturating 8-bit
// conversion (round to nearest, clip to 0..255), absolute differences and the viridis map.
#include "widgets/video_image.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace motionlab {
namespace {

void checkSize(Eigen::Index values, int width, int height, int channels) {
  if (width < 1 || height < 1 || (channels != 1 && channels != 3) ||
      values != static_cast<Eigen::Index>(width) * height * channels)
    throw std::invalid_argument("a video frame of " + std::to_string(values) + " values is not " +
                                std::to_string(width) + "x" + std::to_string(height) + "x" +
                                std::to_string(channels));
}

// The frame's values as an 8-bit image (a copy: Eigen's buffer is only borrowed).
cv::Mat eightBit(const Eigen::Ref<const Eigen::RowVectorXd>& frame, int width, int height,
                 int channels) {
  checkSize(frame.size(), width, height, channels);
  const cv::Mat values(height, width, CV_MAKETYPE(CV_64F, channels),
                       const_cast<double*>(frame.data()));
  cv::Mat bytes;
  values.convertTo(bytes, CV_MAKETYPE(CV_8U, channels));  // saturate_cast: round, clip
  return bytes;
}

// An 8-bit OpenCV image (1 channel, or 3 in RGB order) as a QImage that owns its pixels.
QImage toQImage(const cv::Mat& image) {
  const QImage::Format format =
      image.channels() == 1 ? QImage::Format_Grayscale8 : QImage::Format_RGB888;
  return QImage(image.data, image.cols, image.rows, static_cast<qsizetype>(image.step), format)
      .copy();
}

cv::Mat viridis(const cv::Mat& levels) {
  cv::Mat bgr, rgb;
  cv::applyColorMap(levels, bgr, cv::COLORMAP_VIRIDIS);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

}  // namespace

QColor videoMaskColour() { return QColor(213, 94, 0); }

QImage videoFrameImage(const Eigen::Ref<const Eigen::RowVectorXd>& frame, int width, int height,
                       int channels) {
  cv::Mat bytes = eightBit(frame, width, height, channels);
  if (channels == 3) cv::cvtColor(bytes, bytes, cv::COLOR_BGR2RGB);
  return toQImage(bytes);
}

QImage maskedVideoFrameImage(const Eigen::Ref<const Eigen::RowVectorXd>& frame, int width,
                             int height, const std::vector<bool>& mask) {
  if (mask.size() != static_cast<std::size_t>(frame.size()))
    throw std::invalid_argument("the mask has " + std::to_string(mask.size()) +
                                " entries for a frame of " + std::to_string(frame.size()));
  cv::Mat rgb;
  cv::cvtColor(eightBit(frame, width, height, 1), rgb, cv::COLOR_GRAY2RGB);
  const QColor colour = videoMaskColour();
  const cv::Vec3b painted(static_cast<uchar>(colour.red()), static_cast<uchar>(colour.green()),
                          static_cast<uchar>(colour.blue()));
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c)
      if (mask[static_cast<std::size_t>(r) * width + c]) rgb.at<cv::Vec3b>(r, c) = painted;
  return toQImage(rgb);
}

QImage errorHeatMapImage(const Eigen::Ref<const Eigen::RowVectorXd>& prediction,
                         const Eigen::Ref<const Eigen::RowVectorXd>& truth, int width, int height,
                         double scale) {
  checkSize(prediction.size(), width, height, 1);
  checkSize(truth.size(), width, height, 1);
  const cv::Mat a(height, width, CV_64F, const_cast<double*>(prediction.data()));
  const cv::Mat b(height, width, CV_64F, const_cast<double*>(truth.data()));
  cv::Mat difference, levels;
  cv::absdiff(a, b, difference);
  difference.convertTo(levels, CV_8U, 255.0 / std::max(scale, 1e-9));
  return toQImage(viridis(levels));
}

QColor errorHeatMapColour(double value, double scale) {
  // The map's 256 colours, made once (applyColorMap builds its table on every call).
  static const cv::Mat table = [] {
    cv::Mat levels(1, 256, CV_8U);
    for (int i = 0; i < 256; ++i) levels.at<uchar>(0, i) = static_cast<uchar>(i);
    return viridis(levels);
  }();
  const double level = std::clamp(value / std::max(scale, 1e-9), 0.0, 1.0) * 255.0;
  const cv::Vec3b rgb = table.at<cv::Vec3b>(0, static_cast<int>(std::lround(level)));
  return QColor(rgb[0], rgb[1], rgb[2]);
}

double niceErrorScale(double largest) {
  if (!(largest > 0) || !std::isfinite(largest)) return 1.0;
  const double power = std::pow(10.0, std::floor(std::log10(largest)));
  for (const double step : {1.0, 2.0, 5.0, 10.0})
    if (largest <= step * power) return step * power;
  return 10.0 * power;
}

}  // namespace motionlab
