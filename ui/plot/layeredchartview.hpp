// A Qt Charts view in two layers: what Qt Charts draws (axes, grid, titles, and any series it
// holds) is rendered once into an image and reused until it changes; what moves on every frame
// (the live curves, markers, bands, the cursor, a scrolling time axis) the subclass paints itself
// in drawForeground, over that image.
//
// (decision) Repainting Qt Charts' scene on every frame, with its rich-text axis labels and its
// stroked hit-test shapes of every series, cost most of the GUI thread at a long window
// (docs/performance.md). The image is renewed when a watched axis changes (range, ticks, label
// format), when the plot area moves, when a subclass says so (markSceneStale), on every frame
// while the chart holds series (a measured record's markers; a family's or a reference's runs are
// painted by SignalChart, frozencurves.hpp), and at the latest every half second (a change that
// no trigger names shows for at most that long). Painting into a file (renderingToFile(): PNG,
// SVG, the --screenshot) takes the ordinary path: vectors, the file's resolution.
#pragma once

#include <QChartView>
#include <QElapsedTimer>
#include <QPixmap>

class QValueAxis;

namespace hsui {

class LayeredChartView : public QChartView {
    Q_OBJECT
public:
    explicit LayeredChartView(QWidget* parent = nullptr);

    // Number of times the view has been painted (the redraw-rate measurement counts these).
    quint64 paintCount() const { return m_paints; }
    // Number of times Qt Charts' layer was rendered (a test checks that it is not every frame).
    quint64 sceneRenders() const { return m_sceneRenders; }

protected:
    void paintEvent(QPaintEvent* event) override;
    void drawForeground(QPainter* painter, const QRectF& rect) override;
    // Call after setChart: the plot area and these axes invalidate the image.
    void watchChart();
    void watchAxis(QValueAxis* axis);
    // What Qt Charts draws has changed (a title, a series' pen): render it again.
    void markSceneStale();
    // Called before the layer is used, to bring Qt Charts up to date (an axis that follows the window).
    virtual void syncScene() {}

private:
    QPixmap m_scene;
    int m_sceneStale = 2; // frames in which the image is to be rendered again
    QElapsedTimer m_sceneAge;
    quint64 m_paints = 0;
    quint64 m_sceneRenders = 0;
};

} // namespace hsui
