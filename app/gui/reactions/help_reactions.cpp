// AboutReaction (help_reactions.h).
#include "app/gui/reactions/help_reactions.h"

#include <vtkVersion.h>
#include <QApplication>
#include <QMessageBox>
#include <QWidget>

namespace motionlab {

AboutReaction::AboutReaction(QAction* parent, QWidget& window)
    : Reaction(parent), window_(window) {}

void AboutReaction::onTriggered() {
  QMessageBox::about(&window_, tr("About MotionLab"),
                     tr("<h3>MotionLab %1</h3>"
                        "<p>Models of human motion learnt from motion capture data.</p>"
                        "<p>Qt %2, VTK %3</p>")
                         .arg(QApplication::applicationVersion(), QString::fromLatin1(qVersion()),
                              QString::fromLatin1(vtkVersion::GetVTKVersion())));
}

}  // namespace motionlab
