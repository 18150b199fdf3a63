// The two layers of the live charts (plot/layeredchartview.hpp): Qt Charts' part is rendered again
// only when it changes, not on every frame, and a file gets the ordinary painting; and the friction
// views' own line painting (plot/xychart.hpp): a wide line that goes round the same loop many times
// is stroked about once per loop and looks the same, a thin one keeps every segment, and a point
// is drawn where the axes put it.
#include "plot/signalchart.hpp"
#include "plot/xychart.hpp"

#include <QApplication>
#include <QChart>
#include <QElapsedTimer>
#include <QGraphicsScene>
#include <QGraphicsTextItem>
#include <QImage>
#include <QList>
#include <QPointF>
#include <QTest>

#include <cmath>
#include <numbers>

using hsui::SignalChart;
using XYPlot = hsui::XYChart;

namespace {

// n points round an ellipse of radii (0.8, 0.6) about the origin, repeated `loops` times.
QList<QPointF> loop(int n, int loops)
{
    QList<QPointF> out;
    for (int k = 0; k < loops; ++k)
        for (int i = 0; i < n; ++i) {
            const double a = 2 * std::numbers::pi * i / n;
            out.append(QPointF(0.8 * std::cos(a), 0.6 * std::sin(a)));
        }
    out.append(QPointF(0.8, 0.0));
    return out;
}

// Fraction of the pixels of two equal-sized images that differ by more than `tolerance` in a channel.
double differingFraction(const QImage& a, const QImage& b, int tolerance)
{
    if (a.size() != b.size())
        return 1.0;
    qint64 differing = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const QColor p = a.pixelColor(x, y), q = b.pixelColor(x, y);
            if (std::abs(p.red() - q.red()) > tolerance || std::abs(p.green() - q.green()) > tolerance ||
                std::abs(p.blue() - q.blue()) > tolerance)
                ++differing;
        }
    return static_cast<double>(differing) / (a.width() * a.height());
}

} // namespace

class TestGuiCharts : public QObject {
    Q_OBJECT
private slots:
    void wideLineStrokedOncePerCellPair();
    void thinLineKeepsEverySegment();
    void pointsDrawnWhereTheAxesPutThem();
    void stillLayerRenderedOnlyWhenItChanges();
    void valueLabelsFitWhateverTheFrames_data();
    void valueLabelsFitWhateverTheFrames();
};

void TestGuiCharts::wideLineStrokedOncePerCellPair()
{
    XYPlot chart;
    chart.resize(320, 260);
    const int line = chart.addLine(QStringLiteral("recent"), QColor(20, 90, 200, 90), 5.0);
    chart.fit({-1, 1, true}, {-1, 1, true}, true, true);
    chart.show();
    QVERIFY(QTest::qWaitForWindowExposed(&chart));

    chart.replace(line, loop(400, 1));
    const QImage once = chart.grab().toImage();
    const int segmentsOnce = chart.segmentsDrawn();
    chart.replace(line, loop(400, 300));
    const QImage many = chart.grab().toImage();
    const int segmentsMany = chart.segmentsDrawn();
    // 120,000 segments of input: the same loop's cells, stroked once (plus a few at the seam).
    QVERIFY2(segmentsOnce > 50, qPrintable(QString::number(segmentsOnce)));
    QVERIFY2(segmentsMany <= segmentsOnce + 10,
             qPrintable(QStringLiteral("%1 segments for 300 loops, %2 for one").arg(segmentsMany).arg(segmentsOnce)));
    // And it looks the same: a translucent line is not darkened by going round again.
    QVERIFY2(differingFraction(once, many, 12) < 0.002, qPrintable(QString::number(differingFraction(once, many, 12))));
}

void TestGuiCharts::thinLineKeepsEverySegment()
{
    XYPlot chart;
    chart.resize(320, 260);
    const int line = chart.addLine(QStringLiteral("recent"), Qt::blue, 1.2);
    chart.fit({-1, 1, true}, {-1, 1, true}, true, true);
    chart.show();
    QVERIFY(QTest::qWaitForWindowExposed(&chart));
    const QList<QPointF> points = loop(400, 3);
    chart.replace(line, points);
    chart.grab();
    QCOMPARE(chart.segmentsDrawn(), static_cast<int>(points.size()) - 1);
}

void TestGuiCharts::pointsDrawnWhereTheAxesPutThem()
{
    XYPlot chart;
    chart.resize(320, 260);
    const int markers = chart.addMarkers(QStringLiteral("now"), QColor(220, 30, 30), 10.0);
    chart.fit({-2, 3, true}, {-1, 5, true});
    chart.show();
    QVERIFY(QTest::qWaitForWindowExposed(&chart));
    QCoreApplication::processEvents();
    // The axes' corners map to the plot area's corners (the plot size is what the axes span).
    const QSizeF size = chart.plotSize();
    const QPointF topLeft = chart.mapToView(QPointF(chart.xMin(), chart.yMax()));
    const QPointF bottomRight = chart.mapToView(QPointF(chart.xMax(), chart.yMin()));
    QCOMPARE(bottomRight.x() - topLeft.x(), size.width());
    QCOMPARE(bottomRight.y() - topLeft.y(), size.height());
    // A marker at (1, 2) is painted red at its mapped position, and nowhere near the opposite one.
    chart.replace(markers, {QPointF(1.0, 2.0)});
    const QImage image = chart.grab().toImage();
    const QPoint at = chart.mapToView(QPointF(1.0, 2.0)).toPoint() * image.devicePixelRatio();
    const QColor c = image.pixelColor(at);
    QVERIFY2(c.red() > 180 && c.green() < 90 && c.blue() < 90, qPrintable(c.name()));
    const QPoint away = chart.mapToView(QPointF(-1.0, 0.0)).toPoint() * image.devicePixelRatio();
    QVERIFY(image.pixelColor(away).red() < 180 || image.pixelColor(away).green() > 90);
}

void TestGuiCharts::stillLayerRenderedOnlyWhenItChanges()
{
    SignalChart chart;
    chart.resize(600, 200);
    chart.setValueRange(-1.0, 1.0);
    chart.setAutoscale(false);
    chart.show();
    QVERIFY(QTest::qWaitForWindowExposed(&chart));
    // Settled: the first paints have rendered Qt Charts' layer (and again in the next frame, after
    // Qt Charts' own layout pass), so that a repaint now reuses the image.
    QTRY_VERIFY(chart.paintCount() > 0 && [&chart] {
        const quint64 renders = chart.sceneRenders();
        chart.viewport()->repaint();
        return chart.sceneRenders() == renders;
    }());
    // Thirty frames of a scrolling curve: the time axis moves, Qt Charts' part does not. The layer
    // is also renewed at least every half second of wall time (layeredchartview.hpp): on a loaded
    // machine the thirty frames may take longer than that, and each half second allows one render.
    const quint64 renders0 = chart.sceneRenders();
    const quint64 paints0 = chart.paintCount();
    QElapsedTimer clock;
    clock.start();
    for (int frame = 0; frame < 30; ++frame) {
        QList<QPointF> points;
        for (int i = 0; i <= 200; ++i)
            points.append(QPointF(frame + i * 0.5, std::sin(0.1 * (frame + i * 0.5))));
        chart.setTimeRange(frame, frame + 100.0);
        chart.replaceSeries(0, points);
        chart.viewport()->repaint();
    }
    const quint64 halfSeconds = static_cast<quint64>(clock.elapsed() / 500);
    QVERIFY(chart.paintCount() - paints0 >= 30);
    QVERIFY2(chart.sceneRenders() - renders0 <= 3 + halfSeconds,
             qPrintable(QStringLiteral("%1 renders in 30 frames (%2 ms)")
                            .arg(chart.sceneRenders() - renders0)
                            .arg(clock.elapsed())));
    // The time ticks follow the window: round multiples inside it.
    QVERIFY(!chart.timeTicks().empty());
    for (const auto& tick : chart.timeTicks())
        QVERIFY(tick.t >= chart.timeMin() - 1e-9 && tick.t <= chart.timeMax() + 1e-9);
    // A new value range is a change of Qt Charts' part: rendered again in the next frame.
    const quint64 renders1 = chart.sceneRenders();
    chart.setValueRange(-3.0, 3.0);
    chart.viewport()->repaint();
    QVERIFY(chart.sceneRenders() > renders1);
}

// The value labels of a chart as Qt Charts laid them out (visible, non-empty text items left of
// the plot area), and every visible text of the scene.
QStringList valueLabels(const QChartView& view, QStringList* all)
{
    QStringList labels;
    const QRectF area = view.chart()->plotArea();
    for (QGraphicsItem* item : view.chart()->scene()->items()) {
        auto* text = dynamic_cast<QGraphicsTextItem*>(item);
        if (!text || !text->isVisible() || text->toPlainText().isEmpty() || text->defaultTextColor().alpha() == 0)
            continue;
        *all << text->toPlainText();
        if (std::abs(text->rotation()) < 1.0 && text->sceneBoundingRect().right() <= area.left() + 1)
            labels << text->toPlainText();
    }
    return labels;
}

// Issue 27: after a unit switch at 1280x720 the driving-force plot showed '0...' and '-...' when
// few frames came between the switch and the look (AddressSanitizer, a loaded machine). Qt Charts
// 6.4 lays the value axis out against the labels it had at its last layout pass; labels that grow
// later ("0" -> "-0.0125") are elided until something else asks for a layout. Here the range
// changes with no event loop turn in between, the slowest possible frames: the labels must fit
// at once. Each row: a first range with short labels, then one with long labels, at the size of
// the friction views' plots at 1280x720 and smaller.
void TestGuiCharts::valueLabelsFitWhateverTheFrames_data()
{
    QTest::addColumn<QSize>("size");
    QTest::addColumn<double>("lo0");
    QTest::addColumn<double>("hi0");
    QTest::addColumn<double>("lo1");
    QTest::addColumn<double>("hi1");
    QTest::newRow("friction view at 1280x720, to small forces") << QSize(420, 150) << -1.0 << 1.0 << -0.0125 << 0.0125;
    QTest::newRow("friction view at 1280x720, to newtons") << QSize(420, 150) << -0.25 << 0.25 << -2500.0 << 2500.0;
    QTest::newRow("a low plot") << QSize(300, 110) << -1.0 << 1.0 << -0.035 << 0.035;
    QTest::newRow("time plot") << QSize(900, 160) << 0.0 << 1.0 << -12.5 << 1012.5;
}

void TestGuiCharts::valueLabelsFitWhateverTheFrames()
{
    QFETCH(QSize, size);
    QFETCH(double, lo0);
    QFETCH(double, hi0);
    QFETCH(double, lo1);
    QFETCH(double, hi1);
    for (int kind = 0; kind < 2; ++kind) {
        SignalChart signal;
        XYPlot xy;
        QChartView& view = kind == 0 ? static_cast<QChartView&>(signal) : static_cast<QChartView&>(xy);
        const QString what = kind == 0 ? QStringLiteral("time plot") : QStringLiteral("XY plot");
        if (kind == 0) {
            signal.setValueTitle(QStringLiteral("F_d [P_s A_p]"));
            signal.setAutoscale(false);
            signal.setValueRange(lo0, hi0);
        } else {
            xy.setAxisTitles(QStringLiteral("v [Z_max/T_c]"), QStringLiteral("F_f [P_s A_p]"));
            xy.fit({lo0, hi0, true}, {lo0, hi0, true}, true, true);
        }
        view.resize(size);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QCoreApplication::processEvents();
        if (kind == 0)
            signal.setValueRange(lo1, hi1);
        else
            xy.fit({lo1, hi1, true}, {lo1, hi1, true}, true, true);
        QStringList all;
        const QStringList labels = valueLabels(view, &all);
        QVERIFY2(labels.size() >= 2,
                 qPrintable(what + QStringLiteral(": labels [%1]").arg(all.join(QLatin1Char('|')))));
        for (const QString& s : all)
            QVERIFY2(!s.contains(QStringLiteral("...")) && !s.contains(QChar(0x2026)),
                     qPrintable(what + QStringLiteral(": elided '%1' in [%2]").arg(s, all.join(QLatin1Char('|')))));
        for (const QString& s : labels) {
            bool ok = false;
            const double value = s.toDouble(&ok);
            // The XY plot is fitted symmetric about 0 here.
            const double m = std::max(std::abs(lo1), std::abs(hi1)), span = hi1 - lo1;
            const bool inRange =
                kind == 0 ? value >= lo1 - 1e-9 * span && value <= hi1 + 1e-9 * span : std::abs(value) <= 1.2 * m;
            QVERIFY2(ok && inRange, qPrintable(what + QStringLiteral(": label '%1' is not a tick of the new range [%2]")
                                                          .arg(s, all.join(QLatin1Char('|')))));
        }
    }
}

QTEST_MAIN(TestGuiCharts)
#include "tst_gui_charts.moc"
