// The map dialog's picture (mapview.hpp).
#include "study/mapview.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>

namespace hsui {

MapView::MapView(QWidget* parent) : QWidget(parent)
{
    setMouseTracking(true);
    setAttribute(Qt::WA_OpaquePaintEvent);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void MapView::setFigure(MapFigure figure)
{
    const std::optional<std::size_t> keep = m_figure.highlight;
    m_figure = std::move(figure);
    m_figure.highlight = keep && *keep < m_figure.points.size() ? keep : std::nullopt;
    update();
}

std::optional<std::size_t> MapView::pointAt(QPointF position) const
{
    const MapLayout layout = layoutMap(m_figure, size());
    const std::optional<std::array<double, 2>> f = layout.fractionsAt(position);
    if (!f)
        return std::nullopt;
    return nearestMapPoint(m_figure, (*f)[0], (*f)[1]);
}

QPointF MapView::positionOf(std::size_t index) const
{
    const MapLayout layout = layoutMap(m_figure, size());
    const hs::MapPoint& p = m_figure.points.at(index);
    return layout.at(axisFraction(m_figure.options.x, p.x), axisFraction(m_figure.options.y, p.y));
}

void MapView::setHighlight(std::optional<std::size_t> index)
{
    if (index == m_figure.highlight)
        return;
    m_figure.highlight = index;
    update();
    emit hovered(index ? static_cast<int>(*index) : -1);
}

void MapView::paintEvent(QPaintEvent*)
{
    QPainter painter(this);
    painter.fillRect(rect(), Qt::white);
    paintMap(painter, m_figure, size());
}

void MapView::mouseMoveEvent(QMouseEvent* event)
{
    const std::optional<std::size_t> at = pointAt(event->position());
    setHighlight(at);
    if (at)
        QToolTip::showText(event->globalPosition().toPoint(), describeMapPoint(m_figure, m_figure.points[*at]), this);
    else
        QToolTip::hideText();
}

void MapView::mouseReleaseEvent(QMouseEvent* event)
{
    if (event->button() != Qt::LeftButton)
        return;
    if (const std::optional<std::size_t> at = pointAt(event->position()))
        emit clicked(static_cast<int>(*at));
}

void MapView::leaveEvent(QEvent*)
{
    setHighlight(std::nullopt);
}

} // namespace hsui
