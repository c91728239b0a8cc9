#pragma once
// What the skeleton view's overlay needs, computed on the thread pool: the latest GP model's
// reconstruction or the CRBM's generation of the sequence shown (raw channels, from which
// raw frame they start), and the Physics dock's reports of the sequence and the overlay
// (widgets/physics_display.h), with the overlay given the walks' detail and cleaned up when
// the dock asks for it.
#include <Eigen/Core>
#include <QString>
#include <memory>

#include "widgets/training_types.h"

namespace motionlab {

struct Crbm;
struct Dataset;

struct OverlayRequest {
  std::shared_ptr<const Dataset> dataset;
  int sequence = -1;
  std::shared_ptr<const TrainingData> data;  // the model's training data (null: no overlay)
  RowRange range;                            // the sequence's rows in it
  GpSnapshot gp;                             // a GP model's snapshot, or
  std::shared_ptr<const Crbm> crbm;          // a CRBM
  QString overlayName;                       // "GP reconstruction", "CRBM generation"
  bool physics = false;                      // compute the reports
  bool detail = false;                       // and show the overlay with the walks' detail
  bool cleanup = false;                      // and show the overlay cleaned up
};

struct OverlayResult {
  Eigen::MatrixXd frames;  // raw channels (with the detail and cleanup asked for)
  int start = 0;           // raw frame of row 0
  QString error;
  QString physicsTable;    // the reports side by side (with physics)
  QString physicsProblem;  // what they could not include
};

// Runs on any thread; errors are returned, not thrown.
OverlayResult computeOverlay(const OverlayRequest& request);

}  // namespace motionlab
