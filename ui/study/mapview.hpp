// The regime map of the map dialog: render/mapfigure.hpp's picture painted into a widget (the same
// drawing as the PNG), with the point under the mouse ringed and described (hovered()), and a
// click naming the point under it (clicked()).
#pragma once

#include "mapfigure.hpp"

#include <QWidget>

#include <optional>

namespace hsui {

class MapView : public QWidget {
    Q_OBJECT
public:
    explicit MapView(QWidget* parent = nullptr);

    // The picture (its points, axes, colour and overlays); the highlight is the view's own.
    void setFigure(MapFigure figure);
    const MapFigure& figure() const { return m_figure; }
    // The point whose cell is under a widget position (nullopt: outside the map, or none has run).
    std::optional<std::size_t> pointAt(QPointF position) const;
    // Where a point is drawn, in widget coordinates (for the tests and the tooltip).
    QPointF positionOf(std::size_t index) const;
    std::optional<std::size_t> highlighted() const { return m_figure.highlight; }

    QSize sizeHint() const override { return {760, 560}; }
    QSize minimumSizeHint() const override { return {420, 320}; }

signals:
    void hovered(int index); // -1: none
    void clicked(int index);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    void setHighlight(std::optional<std::size_t> index);

    MapFigure m_figure;
};

} // namespace hsui
