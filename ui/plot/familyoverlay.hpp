// A family of runs (the paper's Figs 7, 9, 13, 14: one scenario for several values of one
// parameter) drawn into the four live plots: one line series per member and plot, in the family
// palette of figurestyle.hpp, attached to the plots' own axes so that the family and the live run
// share the time and value axes. Like the live curves, each member is decimated to at most two
// points per pixel column (the same one-pass digest) and handed to its series in one replace();
// this happens only when the visible time range, the plot width or the units change, not on
// every frame. The value ranges of the family widen each plot's autoscale (extendRange).
#pragma once

#include "decimate.hpp"
#include "history.hpp"

#include <QColor>
#include <QList>
#include <QObject>
#include <QPointF>
#include <QString>
#include <QStringList>

#include <array>
#include <span>
#include <vector>

class QLineSeries;

namespace hsui {

class DisplayUnits;
class PlotPanel;

// One member as handed over: its legend label and its samples (copied by setFamily).
struct FamilyCurve {
    QString label;
    std::span<const hs::Sample> samples;
};

class FamilyOverlay : public QObject {
    Q_OBJECT
public:
    FamilyOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent = nullptr);
    ~FamilyOverlay() override;

    void setFamily(const std::vector<FamilyCurve>& curves);
    void clear();

    int curveCount() const { return static_cast<int>(m_members.size()); }
    QStringList labels() const;
    QColor color(int member) const;
    // Latest end time over the members (nondimensional).
    double duration() const { return m_duration; }
    // The samples of a member and its decimated points in one plot (display units), for tests.
    std::span<const hs::Sample> samples(int member) const;
    QList<QPointF> points(int member, int plot) const;

    // Bring the series up to date with the plots' time window [t0, t1] (nondimensional) and their
    // width in pixel columns; re-decimates only when something changed.
    void update(double t0, double t1, int columns, bool overlayPressures);
    // The live range of a plot widened by the family's values in the window (display units).
    Range extendRange(int plot, Range live) const;

private:
    struct Member {
        QString label;
        QColor color;
        History history;
        std::array<QLineSeries*, 4> series{};
    };
    void removeSeries();

    PlotPanel& m_plots;
    const DisplayUnits& m_units;
    std::vector<Member> m_members;
    std::array<Range, 4> m_ranges{};
    double m_duration = 0;
    // What the series were last decimated for.
    double m_t0 = 0, m_t1 = 0, m_timeFactor = 0;
    int m_columns = 0;
    bool m_overlay = false;
    bool m_dirty = true;
    DigestRequest m_request;
    Digest m_digest;
};

} // namespace hsui
