// The animated servo (see servoview.hpp): the widget around the scene; servopainter.cpp paints it.
#include "servo/servoview.hpp"

#include "servopainter.hpp"
#include "units/displayunits.hpp"
#include "units/figureunits.hpp"

#include <QPainter>
#include <QPaintEvent>
#include <QScreen>

#include <algorithm>
#include <cmath>

namespace hsui {

using namespace servo;

ServoView::ServoView(const DisplayUnits& units, QWidget* parent) : QWidget(parent), m_units(units)
{
    setAttribute(Qt::WA_OpaquePaintEvent);
    connect(&units, &DisplayUnits::changed, this, qOverload<>(&QWidget::update));
    setParameters(hs::Parameters{});
}

QSize ServoView::sizeHint() const
{
    // A fifth of the screen's width (the right column at 1280x720 keeps its width, so that the
    // plots and friction views keep theirs), in the canvas's proportions.
    const QScreen* where = screen();
    const int width = where ? std::clamp(where->availableGeometry().width() / 5, 250, 400) : 250;
    return {width, static_cast<int>(width * canvasSize.height() / canvasSize.width())};
}

QSize ServoView::minimumSizeHint() const
{
    return {240, 160};
}

void ServoView::setParameters(const hs::Parameters& p)
{
    m_parameters = p;
    m_geometry = servoGeometryOf(p);
    m_forceScale = forceFullScale(p);
    rebuild();
}

void ServoView::setState(const ServoState& state)
{
    m_state = state;
    rebuild();
}

void ServoView::showSample(const hs::Sample& sample)
{
    setState(servoStateOf(sample, m_parameters));
}

void ServoView::rebuild()
{
    m_scene = buildScene(m_state, m_geometry, m_forceScale);
    update();
}

QTransform ServoView::canvasToWidget() const
{
    const QRectF target(QPointF(0, 0), QSizeF(size()));
    const double scale = std::min(target.width() / canvasSize.width(), target.height() / canvasSize.height());
    const QPointF offset((target.width() - canvasSize.width() * scale) / 2,
                         (target.height() - canvasSize.height() * scale) / 2);
    return QTransform::fromTranslate(offset.x(), offset.y()).scale(scale, scale);
}

void ServoView::setTextScale(double scale)
{
    if (scale == m_textScale)
        return;
    m_textScale = scale;
    update();
}

void ServoView::paintEvent(QPaintEvent*)
{
    QPainter painter(this);
    painter.fillRect(rect(), Qt::white);
    paintInto(painter, QRectF(rect()));
}

void ServoView::paintInto(QPainter& p, const QRectF& target) const
{
    paintServo(p, m_scene, figureUnits(m_units), target, m_textScale);
}

} // namespace hsui
