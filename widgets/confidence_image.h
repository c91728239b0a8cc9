#pragma once
// The confidence field of a GP model on a 2-D slice of its latent space
// (core/authoring/latent_decoder.h) as an image, lvmVisualise's shading: -D/2 log variance,
// dark where the model guesses, light where it is as sure as at its training points. Shared by
// the Authoring dock's background and the latent view's 3-D slice.
#include <Eigen/Core>
#include <QImage>

#include "core/authoring/latent_decoder.h"

namespace motionlab {

// grid x grid pixels over latentAxis(decoder, dimX / dimY, grid), the other dimensions held at
// `heldAt`; row 0 is the top of the y axis. `xAxis` and `yAxis` receive the extent.
QImage confidenceImage(const LatentDecoder& decoder, int dimX, int dimY,
                       const Eigen::RowVectorXd& heldAt, int grid, GridAxis* xAxis,
                       GridAxis* yAxis);

}  // namespace motionlab
