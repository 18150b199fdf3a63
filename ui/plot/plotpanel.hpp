// The four time-aligned live plots: piston velocity, displacement, chamber pressures P1 and P2
// (optionally P1 and P2 overlaid in one plot). Each frame the visible window of the history is
// decimated to two points per pixel column and handed to each series in one replace(); stuck
// intervals are shaded on all plots, end-stop contacts marked as a strip at the top and cavitation
// as a strip at the bottom of the pressure plots. A cursor line follows the mouse on all plots.
//
// With a family on show (a layer with lanes), the live run is drawn in style::liveOverFamilyColor,
// a colour no member takes, and shades its stuck intervals in the lane under the members' lanes;
// the window ends at the family's end (its length is the Window box's), so that the last periods
// of the family stay on show while the live run catches up with them (the main window pauses the
// live run there).
#pragma once

#include "figurewindow.hpp"
#include "plot/band.hpp"
#include "plot/historydigest.hpp"
#include "plot/windowdigest.hpp"
#include "sim/history.hpp"

#include <QList>
#include <QPointF>
#include <QPointer>
#include <QWidget>

#include <array>
#include <cmath>
#include <vector>

class QLabel;

namespace hsui {

class DisplayUnits;
class EventLog;
class SignalChart;
class StaticLayer;

class PlotPanel : public QWidget {
    Q_OBJECT
public:
    // The plots, top to bottom, show style::plottedKeys: v, y, p1, p2.
    static constexpr int plotCount = 4;
    static constexpr int pressure1Plot = 2;
    static constexpr int pressure2Plot = 3;
    // The plot that shows signal `signal` (its index in plottedKeys): with the pressures overlaid,
    // P2 is drawn in P1's plot and the fourth plot is hidden.
    static constexpr int plotShowing(int signal, bool overlayPressures)
    {
        return overlayPressures && signal == pressure2Plot ? pressure1Plot : signal;
    }

    explicit PlotPanel(const DisplayUnits& units, QWidget* parent = nullptr);

    // The window on show after the last refresh, nondimensional.
    TimeWindow shownWindow() const { return m_shown; }
    // The colour of the live curve in a plot (the signal's, or the live colour over a family).
    QColor liveColor(int plot) const;
    // Length of the scrolling time window, nondimensional.
    void setWindowLength(double length);
    double windowLength() const { return m_window; }
    void setOverlayPressures(bool on);
    bool overlayPressures() const { return m_overlay; }
    void setAutoscale(bool on);
    // Show one plot alone (an index of plottedKeys; -1: all of them), with the time axis under it:
    // the classroom view (View > Present).
    void setOnlyPlot(int index);
    int onlyPlot() const { return m_only; }
    // The plots' tick labels and titles at `scale` times their size (1: as Qt Charts draws them).
    void setFontScale(double scale);
    bool autoscale() const;

    // Redraw from the history (call once per frame when new samples arrived): the live curves and
    // every static layer (a family, a pinned reference), whose values widen the autoscale.
    void refresh(const History& history);
    // A static layer drawn into these plots; a StaticLayer adds itself when it is made.
    void addLayer(StaticLayer* layer);
    // The legend above the plots anew (a layer's legendHtml() changed).
    void refreshLegend() { showLegend(); }
    // Cursor at a nondimensional time; NaN hides it.
    void setCursorTime(double t);
    // The events the stuck shading takes its exact edges from (render/decimate.hpp snapRuns); none:
    // from the first to the last stuck sample.
    void setEventLog(const EventLog* events) { m_events = events; }
    // The time cursor's marks (nondimensional times; empty: none), dashed on every plot.
    void setMarkTimes(std::vector<double> times);
    // The recorded events as marks on the time axis (nondimensional times).
    void setMarkers(std::vector<Marker> markers);
    // Hold the window's end at t (the time cursor's view: the plots follow the cursor); NaN: the
    // window scrolls with the newest sample again. A layer that holds the window (a family) wins.
    void setWindowEnd(double t) { m_windowEnd = t; }
    double windowEnd() const { return m_windowEnd; }

    // For the tests and the measurements.
    SignalChart* chart(int index) const { return m_charts[static_cast<std::size_t>(index)]; }
    // The widget that receives the mouse for a plot, and its plot area in that widget's coordinates.
    QWidget* plotViewport(int index) const;
    QRect plotArea(int index) const;
    quint64 paintCount() const;
    quint64 framesPainted() const; // of the velocity plot: paints with new curve data
    int pointsInSeries(int index) const;
    QString valueTitle(int index) const;
    // The legend above the plots (rich text).
    QString legendText() const;

signals:
    void cursorMoved(double time); // nondimensional
    void cursorLeft();
    void autoscaleChanged(bool on);

protected:
    void resizeEvent(QResizeEvent* event) override;
    void fitHint();

private:
    void restyle();
    void showLegend();

    const DisplayUnits& m_units;
    std::vector<QPointer<StaticLayer>> m_layers;
    const EventLog* m_events = nullptr;
    std::array<SignalChart*, plotCount> m_charts{};
    std::array<const hs::SignalSpec*, plotCount> m_signals{};
    DigestRequest m_request;
    Digest m_digest;
    WindowDigest m_windowDigest;
    QLabel* m_legend = nullptr;
    QLabel* m_hint = nullptr;
    double m_window = 100.0;
    TimeWindow m_shown;
    int m_lanes = 0; // the stuck lanes the layers take (0: no family on show)
    bool m_overlay = false;
    int m_only = -1;
    double m_cursorTime = std::nan("");
    std::vector<double> m_markTimes;
    double m_windowEnd = std::nan("");
    std::array<QString, plotCount> m_titles;
};

} // namespace hsui
