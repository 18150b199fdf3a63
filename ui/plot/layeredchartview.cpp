// Qt Charts' layer as an image, the moving part painted over it (see layeredchartview.hpp).
#include "plot/layeredchartview.hpp"

#include "io/exporter.hpp"

#include <QChart>
#include <QPaintEvent>
#include <QPainter>
#include <QTimer>
#include <QValueAxis>

namespace hsui {

LayeredChartView::LayeredChartView(QWidget* parent) : QChartView(parent) {}

void LayeredChartView::watchChart()
{
    connect(chart(), &QChart::plotAreaChanged, this, &LayeredChartView::markSceneStale);
    markSceneStale();
}

void LayeredChartView::watchAxis(QValueAxis* axis)
{
    connect(axis, &QValueAxis::rangeChanged, this, &LayeredChartView::markSceneStale);
    connect(axis, &QValueAxis::tickIntervalChanged, this, &LayeredChartView::markSceneStale);
    connect(axis, &QValueAxis::labelFormatChanged, this, &LayeredChartView::markSceneStale);
}

void LayeredChartView::markSceneStale()
{
    m_sceneStale = 2;
    viewport()->update();
}

void LayeredChartView::drawForeground(QPainter* painter, const QRectF& rect)
{
    QChartView::drawForeground(painter, rect);
    ++m_paints;
}

void LayeredChartView::paintEvent(QPaintEvent* event)
{
    syncScene();
    if (renderingToFile()) {
        QChartView::paintEvent(event);
        return;
    }
    const qreal dpr = viewport()->devicePixelRatioF();
    const QSize pixels = viewport()->size() * dpr;
    const bool moving = !chart()->series().isEmpty();
    if (m_sceneStale > 0 || moving || m_scene.size() != pixels || !m_sceneAge.isValid() || m_sceneAge.elapsed() > 500) {
        if (m_scene.size() != pixels)
            m_scene = QPixmap(pixels);
        m_scene.setDevicePixelRatio(dpr);
        m_scene.fill(backgroundBrush().color());
        QPainter layer(&m_scene);
        layer.setRenderHints(renderHints());
        scene()->render(&layer, QRectF(QPointF(0, 0), QSizeF(viewport()->size())),
                        mapToScene(viewport()->rect()).boundingRect());
        m_sceneAge.start();
        ++m_sceneRenders;
        // Qt Charts lays out part of a change (label sizes) in the next pass of the event loop:
        // a change is rendered again in the next frame.
        if (m_sceneStale > 0 && --m_sceneStale > 0)
            QTimer::singleShot(0, viewport(), qOverload<>(&QWidget::update));
    }
    QPainter painter(viewport());
    painter.setRenderHints(renderHints());
    painter.drawPixmap(0, 0, m_scene);
    // The foreground in scene coordinates, as QGraphicsView paints it.
    painter.setWorldTransform(viewportTransform());
    drawForeground(&painter, mapToScene(event->rect()).boundingRect());
}

} // namespace hsui
