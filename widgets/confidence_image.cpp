// confidenceImage (confidence_image.h): the confidence field's shading.
#include "widgets/confidence_image.h"

#include <algorithm>
#include <cmath>

namespace motionlab {

QImage confidenceImage(const LatentDecoder& decoder, int dimX, int dimY,
                       const Eigen::RowVectorXd& heldAt, int grid, GridAxis* xAxis,
                       GridAxis* yAxis) {
  const GridAxis x = latentAxis(decoder, dimX, grid), y = latentAxis(decoder, dimY, grid);
  if (xAxis) *xAxis = x;
  if (yAxis) *yAxis = y;
  const ConfidenceField field = confidenceField(decoder, dimX, dimY, heldAt, x, y);
  // -D/2 log variance (lvmVisualise's shading), scaled from the slice's least confident
  // point (dark) to the median confidence at the training points (white and above): the
  // contrast is where the data are, whatever the model's noise level.
  const Eigen::MatrixXd logVariance = field.variance.array().max(1e-300).log().matrix();
  const double uncertain = logVariance.maxCoeff();
  const double confident = std::min(
      uncertain - 1e-12, std::log(std::max(1e-300, decoder.trainingVarianceQuantile(0.5))));
  const double scale = 1.0 / (uncertain - confident);
  QImage image(static_cast<int>(logVariance.cols()), static_cast<int>(logVariance.rows()),
               QImage::Format_RGB32);
  for (int r = 0; r < image.height(); ++r) {
    auto* line = reinterpret_cast<QRgb*>(image.scanLine(image.height() - 1 - r));
    for (int c = 0; c < image.width(); ++c) {
      const double t = std::clamp((uncertain - logVariance(r, c)) * scale, 0.0, 1.0);
      const int grey = static_cast<int>(70.0 + 185.0 * t);  // 1: as confident as the data
      line[c] = qRgb(grey, grey, std::min(255, grey + 8));
    }
  }
  return image;
}

}  // namespace motionlab
