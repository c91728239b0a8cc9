// UserGuideReaction and AboutReaction (help_reactions.h).
#include "app/gui/reactions/help_reactions.h"

#include <vtkVersion.h>
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QMessageBox>
#include <QPushButton>
#include <QTextBrowser>
#include <QVBoxLayout>
#include <QWidget>

#include <algorithm>

namespace motionlab {

UserGuideReaction::UserGuideReaction(QAction* parent, QWidget& window)
    : Reaction(parent), window_(window) {}

QString UserGuideReaction::guideUrl() { return QStringLiteral("qrc:/guide/user_guide.html"); }

// One guide window, non-modal: it stays open beside the main window while the user tries.
void UserGuideReaction::onTriggered() {
  auto* dialog = window_.findChild<QDialog*>(QStringLiteral("userGuide"));
  if (!dialog) {
    dialog = new QDialog(&window_);
    dialog->setObjectName("userGuide");
    dialog->setWindowTitle(tr("MotionLab user guide"));
    auto* browser = new QTextBrowser;
    browser->setObjectName("userGuideBrowser");
    browser->setOpenExternalLinks(true);
    browser->setSource(QUrl(guideUrl()));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    QObject::connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::hide);
    auto* layout = new QVBoxLayout(dialog);
    layout->addWidget(browser);
    layout->addWidget(buttons);
    // Fits a small screen: at most two thirds of the main window's size.
    dialog->resize(std::min(720, std::max(360, window_.width() * 2 / 3)),
                   std::min(640, std::max(300, window_.height() * 2 / 3)));
  }
  dialog->show();
  dialog->raise();
  dialog->activateWindow();
}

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
