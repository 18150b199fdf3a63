// The four time-aligned live plots: piston velocity, displacement, chamber pressures P1 and P2
// (optionally P1 and P2 overlaid in one plot). Each frame the visible window of the history is
// decimated to two points per pixel column and handed to each series in one replace(); stuck
// intervals are shaded on all plots, end-stop contacts marked as a strip at the top and cavitation
// as a strip at the bottom of the pressure plots. A cursor line follows the mouse on all plots.
#pragma once

#include "decimate.hpp"
#include "history.hpp"

#include <QList>
#include <QPointF>
#include <QWidget>

#include <array>
#include <cmath>

class QLabel;

namespace hsui {

class DisplayUnits;
class FamilyOverlay;
class ReferenceOverlay;
class SignalChart;

class PlotPanel : public QWidget {
    Q_OBJECT
public:
    static constexpr int plotCount = 4;

    explicit PlotPanel(const DisplayUnits& units, QWidget* parent = nullptr);

    // Length of the scrolling time window, nondimensional.
    void setWindowLength(double length);
    double windowLength() const { return m_window; }
    void setOverlayPressures(bool on);
    bool overlayPressures() const { return m_overlay; }
    void setAutoscale(bool on);
    bool autoscale() const;

    // Redraw from the history (call once per frame when new samples arrived).
    void refresh(const History& history);
    // A family drawn into these plots (updated and included in autoscale by refresh()); may be null.
    void setFamilyOverlay(FamilyOverlay* family) { m_family = family; }
    // Cursor at a nondimensional time; NaN hides it.
    void setCursorTime(double t);
    // A pinned reference run, drawn under the live curves and brought up to date on refresh.
    void setReferenceOverlay(ReferenceOverlay* overlay) { m_referenceOverlay = overlay; }

    // For the tests and the measurements.
    SignalChart* chart(int index) const { return m_charts[static_cast<std::size_t>(index)]; }
    // The widget that receives the mouse for a plot, and its plot area in that widget's coordinates.
    QWidget* plotViewport(int index) const;
    QRect plotArea(int index) const;
    quint64 paintCount() const;
    int pointsInSeries(int index) const;
    QString valueTitle(int index) const;

signals:
    void cursorMoved(double time);   // nondimensional
    void cursorLeft();
    void autoscaleChanged(bool on);

private:
    void restyle();

    const DisplayUnits& m_units;
    FamilyOverlay* m_family = nullptr;
    std::array<SignalChart*, plotCount> m_charts{};
    std::array<const hs::SignalSpec*, plotCount> m_signals{};
    DigestRequest m_request;
    Digest m_digest;
    QLabel* m_legend = nullptr;
    double m_window = 100.0;
    bool m_overlay = false;
    ReferenceOverlay* m_referenceOverlay = nullptr;
    double m_cursorTime = std::nan("");
    std::array<QString, plotCount> m_titles;
};

} // namespace hsui
