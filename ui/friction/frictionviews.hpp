// The friction views, for seeing why and when the piston sticks and breaks away (docs/model.md
// section 3):
//   1. friction force against velocity (the paper's Fig. 4): the static characteristic of the
//      current parameters as the friction law gives it (model/friction.hpp: the sliding branches
//      for v < 0 and v > 0 - flat for coulomb, the dip for stribeck - and the stick band from
//      -f_s to +f_s at v = 0, both at the newest state's pressures under seal friction), the recent trajectory
//      (v, F_f) faint under it, and the live operating point;
//   2. the phase portrait, velocity against displacement: recent trajectory, a marker where each
//      stick phase held the piston, and the live point;
//   3. the driving force F_d = p1 - p2 - K y over the scrolling time window against the lines
//      +f_s and -f_s (the law's stiction threshold at the newest state), stuck intervals shaded, and the current margin |F_d| - f_s while stuck.
// They draw the samples the main plots draw (the controller's history, no second simulation),
// once per frame, decimated: the trajectories to about one point per pixel travelled, newest first
// within a point budget; the driving force to two points per pixel column. Values follow the
// nondimensional / physical switch. A hidden view costs nothing.
#pragma once

#include "plot/windowdigest.hpp"

#include <QList>
#include <QPointF>
#include <QSize>
#include <QImage>
#include <QWidget>

#include <array>
#include <cmath>
#include <vector>
#include <optional>

class QLabel;

namespace hsui {

class DisplayUnits;
class SignalChart;
class SimController;
class XYChart;

class FrictionViews : public QWidget {
    Q_OBJECT
public:
    // Points of a trajectory at most (newest first), per plot.
    static constexpr int trajectoryBudget = 3000;

    FrictionViews(const SimController& controller, const DisplayUnits& units, QWidget* parent = nullptr);

    // Length of the driving-force window and of the recent trajectories, nondimensional.
    void setWindowLength(double length);
    // Redraw from the controller's history and parameters (connected to its frames).
    void refresh();
    // The instant the live points, the threshold and the margin show: the time cursor's state
    // (its event's exact state on an event), or none for the newest sample.
    void setCursorSample(std::optional<hs::Sample> sample);
    // Hold the driving-force window's end at t, as the main plots do (PlotPanel::setWindowEnd: the
    // time cursor's view); NaN: it scrolls with the newest sample. Never past the newest sample.
    void setWindowEnd(double t);
    // The time cursor's marks (nondimensional; empty: none), dashed on the driving-force plot.
    void setMarkTimes(std::vector<double> times);
    // The driving-force plot's time axis is relative to this instant (the cursor's, or the newest
    // sample's), in display units: "t - t_cursor" or "t - t_now".
    double axisOrigin() const { return m_axisOrigin; }
    std::pair<double, double> drivingTimeRange() const; // display units, relative to axisOrigin

    // What is on show, in display units, for the tests.
    // The characteristic: 0 = v < 0 branch, 1 = the segment at v = 0, 2 = v > 0 branch.
    QList<QPointF> characteristicLine(int index) const;
    QPointF operatingPoint() const; // (v, F_f) of the newest sample (or the cursor's)
    QPointF phasePoint() const;     // (y, v) of the newest sample (or the cursor's)
    int trajectoryPoints() const;   // of the friction-velocity plot
    // The threshold lines of the driving-force plot: 0 = +f_s, 1 = -f_s.
    QList<QPointF> thresholdLine(int index) const { return m_thresholds[static_cast<std::size_t>(index)]; }
    QString marginText() const;
    // The driving-force chart as drawn, its plot area and value range (tests of where lines land).
    QImage drivingImage() const;
    QRect drivingPlotArea() const;
    std::pair<double, double> drivingValueRange() const;

    // The classroom view (View > Present): the driving force against +-f_s alone, its fonts at
    // `scale` times their size; false and 1: the three views as normal.
    void setPresentation(bool drivingOnly, double scale);

    QSize sizeHint() const override;

protected:
    void showEvent(QShowEvent* event) override;

private:
    void restyle();
    void drawTrajectories();
    void drawDrivingForce();

    const hs::Sample* shownSample() const;

    const SimController& m_controller;
    std::optional<hs::Sample> m_cursorSample;
    const DisplayUnits& m_units;
    double m_window = 100.0;
    double m_windowEnd = std::nan("");
    double m_axisOrigin = 0; // nondimensional
    bool m_relativeToCursor = false;
    std::vector<double> m_markTimes;
    WindowDigest m_drivingDigest;
    Digest m_drivingResult;

    XYChart* m_fv = nullptr;
    XYChart* m_phase = nullptr;
    SignalChart* m_driving = nullptr;
    QLabel* m_margin = nullptr;
    QWidget* m_fvColumn = nullptr;
    QWidget* m_phaseColumn = nullptr;
    // Series indices in the x-y charts.
    int m_fvTrajectory = 0, m_fvNegative = 0, m_fvSegment = 0, m_fvPositive = 0, m_fvLive = 0;
    int m_phTrajectory = 0, m_phStuck = 0, m_phLive = 0;
    std::array<QList<QPointF>, 2> m_thresholds;
    // Buffers kept from frame to frame.
    QList<QPointF> m_fvPoints, m_phPoints, m_stuckPoints;
};

} // namespace hsui
