// The animated servo: the spool in its sleeve, the chambers coloured by pressure on a fixed scale,
// the flows, the piston and the load on its surface, and the free-body diagram of the load with
// the stiction margin and the lock mark while it is stuck (servoscene.hpp places the parts,
// servomaps.hpp holds the maps). It draws a plain ServoState, whatever instant that is: the newest
// sample while running, the one at the plots' cursor, or any recorded instant a replay feeds it.
// Values read in the current unit system (DisplayUnits). Vector drawing on a fixed canvas scaled
// into the widget: sharp at any size, and the same picture in a PNG or SVG export.
#pragma once

#include "servoscene.hpp"

#include <QTransform>
#include <QWidget>

namespace hsui {

class DisplayUnits;

class ServoView : public QWidget {
    Q_OBJECT
public:
    explicit ServoView(const DisplayUnits& units, QWidget* parent = nullptr);

    // The parameters of the run the states belong to (the lap, the stroke, the spring and damper,
    // the force scale); then each instant to show.
    void setParameters(const hs::Parameters& p);
    void setState(const servo::ServoState& state);
    // The state of a recorded sample under the parameters last set.
    void showSample(const hs::Sample& sample);

    const servo::ServoScene& scene() const { return m_scene; }
    // Canvas coordinates -> widget pixels (the scene's rectangles land here).
    QTransform canvasToWidget() const;
    // Paint the scene into `target` (the widget's paint event, an export, a benchmark).
    void paintInto(QPainter& painter, const QRectF& target) const;
    // Every label this many times its size (Present mode), the drawing unchanged.
    void setTextScale(double scale);
    double textScale() const { return m_textScale; }

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    void rebuild();

    const DisplayUnits& m_units;
    hs::Parameters m_parameters;
    servo::ServoGeometry m_geometry;
    double m_forceScale = 0.54;
    double m_textScale = 1.0;
    servo::ServoState m_state;
    servo::ServoScene m_scene;
};

} // namespace hsui
