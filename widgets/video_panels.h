#pragma once
// Five frames side by side: original | observed (missing pixels in the mask colour) | VGPDS
// reconstruction | NN reconstruction | absolute-error heat map with its colour scale bar. Each
// panel draws a QImage scaled to fit with its aspect kept, pixel for pixel (nearest
// neighbour: a 32 x 32 frame stays sharp), or a short text when it has none. Pure display:
// video_dock.h decides what goes in.
#include <QImage>
#include <QString>
#include <QWidget>
#include <array>

namespace motionlab {

class ElidedLabel;

class VideoFramePanel : public QWidget {
  Q_OBJECT

 public:
  explicit VideoFramePanel(QWidget* parent = nullptr);
  // A null image shows `placeholder` instead.
  void setImage(const QImage& image, const QString& placeholder = {});
  const QImage& image() const { return image_; }
  QString placeholder() const { return placeholder_; }
  // Where the image is drawn, in widget coordinates (empty without an image).
  QRect imageRect() const;
  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QImage image_;
  QString placeholder_;
};

// A vertical viridis ramp from 0 (bottom) to the scale (top), labelled in grey levels.
class ErrorScaleBar : public QWidget {
  Q_OBJECT

 public:
  explicit ErrorScaleBar(QWidget* parent = nullptr);
  void setScale(double scale);
  double scale() const { return scale_; }
  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  double scale_ = 1.0;
};

class VideoPanels : public QWidget {
  Q_OBJECT

 public:
  enum Panel { Original, Observed, Vgpds, Nearest, Error, PanelCount };
  explicit VideoPanels(QWidget* parent = nullptr);
  VideoFramePanel* panel(Panel which) const { return panels_[which]; }
  void setTitle(Panel which, const QString& title);
  QString title(Panel which) const;
  ErrorScaleBar* scaleBar() const { return scaleBar_; }

 private:
  std::array<VideoFramePanel*, PanelCount> panels_{};
  std::array<ElidedLabel*, PanelCount> titles_{};
  ErrorScaleBar* scaleBar_ = nullptr;
};

}  // namespace motionlab
