#pragma once
// A horizontal colour bar for a latent view coloured by a value: the quantity's name and unit,
// the value at the low end, the viridis ramp (LatentView::timeColour) from low to high, and
// the value at the high end. It shrinks with its dock: the title is elided before the ramp.
#include <QString>
#include <QWidget>

namespace motionlab {

class ColourBar : public QWidget {
  Q_OBJECT

 public:
  explicit ColourBar(QWidget* parent = nullptr);
  // name: "lfemur.rx"; unit: "degrees" (may be empty).
  void setQuantity(const QString& name, const QString& unit, double low, double high);
  QString name() const { return name_; }
  QString unit() const { return unit_; }
  double low() const { return low_; }
  double high() const { return high_; }
  // "lfemur.rx (degrees)": what the bar's title says before eliding.
  QString title() const;
  // A number as the bar's end labels show it (4 significant digits).
  static QString formatValue(double value);
  // The ramp's colour at a value, as the latent view draws a point of that value.
  QColor colourAt(double value) const;
  // The ramp's horizontal extent in widget coordinates (for tests: its ends are low and high).
  QRect rampRect() const;
  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString name_, unit_;
  double low_ = 0.0, high_ = 1.0;
};

}  // namespace motionlab
