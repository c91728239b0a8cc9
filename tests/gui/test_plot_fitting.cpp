// Tier 2 (offscreen): widgets/plot_fitting on a bare QCustomPlot. A long heading wraps to the
// plot's width instead of widening it, an axis label longer than its axis is elided with the
// full text in the plot's tool tip, tick counts follow the axis' length, and the legend drops
// to one column when two would be cut; made wide again, the plot shows everything in full.
#include <qcustomplot.h>

#include <QApplication>
#include <QFontMetrics>
#include <QtTest>

#include "widgets/plot_fitting.h"

using motionlab::fitPlotToSize;
using motionlab::plotHeading;
using motionlab::setPlotHeading;
using motionlab::ticksThatFit;

class TestPlotFitting : public QObject {
  Q_OBJECT

 private:
  static QCPTextElement* heading(QCustomPlot& plot) {
    return qobject_cast<QCPTextElement*>(plot.plotLayout()->element(0, 0));
  }
  static void layOut(QCustomPlot& plot, int width, int height) {
    plot.resize(width, height);
    if (!plot.isVisible()) plot.show();  // resize events (the plot's viewport) need a shown plot
    QCoreApplication::processEvents();
    plot.replot();  // fits, then lays out with the fitted texts
    plot.replot();
  }

 private slots:
  void ticksFollowTheAxisLength() {
    QCOMPARE(ticksThatFit(60, 15), 2);    // a 60-pixel axis: two labels
    QCOMPARE(ticksThatFit(150, 15), 5);   // 150 / (2 x 15)
    QCOMPARE(ticksThatFit(2000, 15), 6);  // never more than asked
    QCOMPARE(ticksThatFit(10, 15), 2);    // never fewer than two
  }

  void aNarrowPlotWrapsElidesAndStacks() {
    QCustomPlot plot;
    plot.plotLayout()->insertRow(0);
    plot.plotLayout()->addElement(0, 0, new QCPTextElement(&plot, QString(), QFont()));
    const QString title = QStringLiteral("Held-out log-likelihood per frame (AIS, three sigma)");
    setPlotHeading(&plot, title);
    plot.yAxis->setLabel(QStringLiteral("nats per frame of the held-out motion (AIS estimate)"));
    for (const QString& name :
         {QStringLiteral("reconstruction error"), QStringLiteral("held-out free energy")})
      plot.addGraph()->setName(name);
    plot.legend->setVisible(true);
    plot.legend->setWrap(2);
    plot.legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
    fitPlotToSize(&plot);

    layOut(plot, 180, 170);
    QCOMPARE(plotHeading(&plot), title);
    const QStringList lines = heading(plot)->text().split('\n');
    QVERIFY2(lines.size() >= 2, qPrintable(heading(plot)->text()));
    QCOMPARE(lines.join(' '), title);  // only the breaks differ
    const QFontMetrics metrics(heading(plot)->font());
    for (const QString& line : lines)
      QVERIFY2(metrics.horizontalAdvance(line) <= 180, qPrintable(line));
    const int minimumWidth = plot.plotLayout()->minimumOuterSizeHint().width();
    QVERIFY2(minimumWidth <= 180, qPrintable(QString::number(minimumWidth)));
    QVERIFY2(plot.yAxis->label().endsWith(QChar(0x2026)), qPrintable(plot.yAxis->label()));
    QVERIFY2(plot.toolTip().contains(
                 QStringLiteral("nats per frame of the held-out motion (AIS estimate)")),
             qPrintable(plot.toolTip()));
    QCOMPARE(plot.legend->wrap(), 1);
    const int narrowYTicks = plot.yAxis->ticker()->tickCount();
    const int narrowXTicks = plot.xAxis->ticker()->tickCount();
    QCOMPARE(narrowYTicks, ticksThatFit(plot.axisRect()->height(),
                                        QFontMetrics(plot.yAxis->tickLabelFont()).height()));

    layOut(plot, 900, 600);
    QCOMPARE(heading(plot)->text(), title);
    QCOMPARE(plot.yAxis->label(),
             QStringLiteral("nats per frame of the held-out motion (AIS estimate)"));
    QVERIFY(plot.toolTip().isEmpty());
    QCOMPARE(plot.legend->wrap(), 2);
    QVERIFY(plot.xAxis->ticker()->tickCount() > narrowXTicks);
    QVERIFY(plot.yAxis->ticker()->tickCount() > narrowYTicks);

    // A label set anew by its owner is the new full text, not the old one elided.
    plot.yAxis->setLabel(QStringLiteral("weight"));
    layOut(plot, 180, 170);
    QCOMPARE(plot.yAxis->label(), QStringLiteral("weight"));
  }
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  TestPlotFitting test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_plot_fitting.moc"
