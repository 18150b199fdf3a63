// A pinned reference run drawn faintly in the four live plots, under the live curves: its own copy
// of the samples (a snapshot: nothing is shared with the live history, which goes on and may be
// reset), one thin dashed light line series per plot on the plot's own axes, decimated over the
// plots' time window like the live curves (two points per pixel column, one replace() per frame,
// and only when the window, the width or the units changed). A legend entry "reference (...)"
// sits in the top plot. Its value ranges widen each plot's autoscale (extendRange).
#pragma once

#include "decimate.hpp"
#include "history.hpp"

#include <QList>
#include <QObject>
#include <QPointF>
#include <QString>

#include <array>
#include <memory>
#include <span>

class QGraphicsSimpleTextItem;
class QLineSeries;

namespace hsui {

class DisplayUnits;
class PlotPanel;

class ReferenceOverlay : public QObject {
    Q_OBJECT
public:
    ReferenceOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent = nullptr);
    ~ReferenceOverlay() override;

    // Copy these samples as the reference (replacing any earlier one); the label names it.
    void pin(const History& history, const QString& label);
    void clear();
    void setLabel(const QString& label);

    bool pinned() const { return m_history != nullptr; }
    QString label() const { return m_label; }
    // The snapshot and the points on show in a plot (display units), for the tests.
    const History* history() const { return m_history.get(); }
    QList<QPointF> points(int plot) const;

    // Bring the series up to date with the plots' window [t0, t1] (nondimensional) and width.
    void update(double t0, double t1, int columns, bool overlayPressures);
    // The live range of a plot widened by the reference's values in the window (display units).
    Range extendRange(int plot, Range live) const;

private:
    void removeSeries();
    void placeLegend();

    PlotPanel& m_plots;
    const DisplayUnits& m_units;
    std::unique_ptr<const History> m_history;
    QString m_label;
    std::array<QLineSeries*, 4> m_series{};
    QGraphicsSimpleTextItem* m_legend = nullptr;
    std::array<Range, 4> m_ranges{};
    // What the series were last decimated for.
    double m_t0 = 0, m_t1 = 0;
    int m_columns = 0;
    bool m_overlay = false;
    bool m_dirty = true;
    std::array<double, 5> m_factors{};
    DigestRequest m_request;
    Digest m_digest;
};

} // namespace hsui
