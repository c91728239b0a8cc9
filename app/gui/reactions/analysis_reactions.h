#pragma once
// The Analysis menu's reactions: Taylor reconstruction of 35_29 (a window beside the main one
// with the TaylorPanel: the CMU-35 missing-data task with the window's latest GP model or
// CRBM, or a row of the survey's Table 1; kept between uses, its model list refreshed when
// a run ends or a model is opened).
#include <QPointer>

#include "app/gui/reactions/reaction.h"

class QDialog;

namespace motionlab {

class MainWindow;
class TaylorPanel;

class TaylorReconstructionReaction : public Reaction {
  Q_OBJECT

 public:
  TaylorReconstructionReaction(QAction* parent, MainWindow& window);
  // The panel once the action has been triggered (null before).
  TaylorPanel* panel() const { return panel_; }

 protected:
  void onTriggered() override;

 private:
  void refreshModels();
  MainWindow& window_;
  QPointer<QDialog> dialog_;
  TaylorPanel* panel_ = nullptr;
};

}  // namespace motionlab
