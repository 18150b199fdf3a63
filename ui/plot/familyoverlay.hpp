// A family of runs (the paper's Figs 7, 9, 13, 14: one scenario for several values of one
// parameter) drawn into the four live plots: a static layer (staticlayer.hpp) with one run per
// member, in the family palette of figurestyle.hpp, solid lines (P2 dashed when the pressures share
// a plot), and no entries in the charts' legends (the study panel lists the members). Each member
// shades its stuck intervals in a lane of its own at the top of every plot (the lanes of
// `hydroservo-cli figures`), and the plots' window ends where the longest member ends, so that a
// window of the last periods shows the family's steady state as the CLI figure does.
#pragma once

#include "plot/staticlayer.hpp"

#include <QColor>
#include <QStringList>

namespace hsui {

// One member as handed over: its legend label and its samples (copied by setFamily, or drawn as
// they are when setFamily is given their owner).
struct FamilyCurve {
    QString label;
    std::span<const hs::Sample> samples;
};

class FamilyOverlay : public StaticLayer {
    Q_OBJECT
public:
    FamilyOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent = nullptr);

    // With an owner, the curves' samples are drawn without a copy: `owner` keeps them alive and
    // unchanged for as long as the family is shown (the study's Family).
    void setFamily(const std::vector<FamilyCurve>& curves, std::shared_ptr<const void> owner = {});
    void clear();

    int curveCount() const { return runCount(); }
    QStringList labels() const;
    QColor color(int member) const;
    // Latest end time over the members (nondimensional).
    double duration() const { return m_duration; }
    // The samples of a member, for tests (points(member, plot): its decimated points in a plot).
    std::span<const hs::Sample> samples(int member) const;

    void addBands(int plot, double tf, std::vector<Band>& bands) const override;
    int lanes() const override { return curveCount(); }
    double windowEnd() const override { return m_duration; }
    // One swatch and label per member, as the CLI figure's legend has them.
    QString legendHtml() const override;
    // The labels shown in the legend (the study panel's, in the display units); setFamily sets
    // the curves' own labels.
    void setLegendLabels(const QStringList& labels) { m_legendLabels = labels; }

protected:
    QPen pen(std::size_t run, int plot, bool overlaid) const override;

private:
    std::vector<QColor> m_colors;
    QStringList m_legendLabels;
    double m_duration = 0;
};

} // namespace hsui
