// A pinned reference run drawn faintly in the four live plots, under the live curves: a static
// layer (staticlayer.hpp) with one run, a snapshot of the history, in thin dashed light lines of
// each signal's colour. A legend entry "reference (...)" sits in the top plot's corner.
#pragma once

#include "plot/staticlayer.hpp"

class QGraphicsSimpleTextItem;

namespace hsui {

class ReferenceOverlay : public StaticLayer {
    Q_OBJECT
public:
    ReferenceOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent = nullptr);
    ~ReferenceOverlay() override;

    // Copy these samples as the reference (replacing any earlier one); the label names it.
    void pin(const History& history, const QString& label);
    void clear();
    void setLabel(const QString& label);

    bool pinned() const { return runCount() > 0; }
    QString label() const { return m_label; }
    // The snapshot and the points on show in a plot (display units), for the tests.
    const History* history() const { return pinned() ? &runs().front().history : nullptr; }
    QList<QPointF> points(int plot) const { return pinned() ? StaticLayer::points(0, plot) : QList<QPointF>{}; }

protected:
    QPen pen(std::size_t run, int plot, bool overlaid) const override;
    // Drawn under the live curves and under a family.
    int depth() const override { return -1; }

private:
    void placeLegend();

    QString m_label;
    QGraphicsSimpleTextItem* m_legend = nullptr;
};

} // namespace hsui
