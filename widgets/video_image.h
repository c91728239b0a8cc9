#pragma once
// Frames of a video data set (core/experiments/video_frames.h: one row of grey levels 0-255 per
// frame, row-major) as QImages for the video panels, through OpenCV's core and imgproc
// (rounding and clipping to 8 bits, the colour map): the frame itself, the frame with its
// missing pixels painted in the mask colour, and an absolute-error heat map on a colour map.
// Nothing is decoded or modelled here: io/video.h reads the clips, core/ reconstructs them.
#include <Eigen/Core>
#include <QColor>
#include <QImage>
#include <vector>

namespace motionlab {

// The colour missing pixels are painted in (Okabe-Ito vermillion: no grey level has it).
QColor videoMaskColour();

// One frame (width * height * channels values, grey levels, rounded and clipped to 0..255) as
// a QImage: Grayscale8 for one channel, RGB888 for three (stored B, G, R as OpenCV reads them).
// std::invalid_argument when the sizes disagree.
QImage videoFrameImage(const Eigen::Ref<const Eigen::RowVectorXd>& frame, int width, int height,
                       int channels = 1);
// The frame in RGB with every pixel whose column is missing (mask[column], one entry per
// value of a grey frame) painted in videoMaskColour().
QImage maskedVideoFrameImage(const Eigen::Ref<const Eigen::RowVectorXd>& frame, int width,
                             int height, const std::vector<bool>& mask);
// |prediction - truth| per pixel through the viridis colour map, 0 at its dark purple end and
// `scale` grey levels (and above) at its yellow end.
QImage errorHeatMapImage(const Eigen::Ref<const Eigen::RowVectorXd>& prediction,
                         const Eigen::Ref<const Eigen::RowVectorXd>& truth, int width, int height,
                         double scale);
// The heat map's colour at `value` grey levels of error (clipped to 0..scale).
QColor errorHeatMapColour(double value, double scale);
// A round scale for a heat map whose largest error is `largest` (1, 2, 5 times a power of 10).
double niceErrorScale(double largest);

}  // namespace motionlab
