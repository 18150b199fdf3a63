// A family of runs drawn into the four live plots (see familyoverlay.hpp).
#include "plot/familyoverlay.hpp"

#include "figurestyle.hpp"

#include <algorithm>

namespace hsui {

FamilyOverlay::FamilyOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent)
    : StaticLayer(plots, units, parent)
{
}

void FamilyOverlay::clear()
{
    clearRuns();
    m_colors.clear();
    m_legendLabels.clear();
    m_duration = 0;
}

void FamilyOverlay::setFamily(const std::vector<FamilyCurve>& curves, std::shared_ptr<const void> owner)
{
    clear();
    for (std::size_t k = 0; k < curves.size(); ++k)
        m_colors.push_back(style::familyColor(k, curves.size()));
    for (const FamilyCurve& curve : curves) {
        const std::span<const hs::Sample> pieces[] = {curve.samples};
        if (owner)
            addSharedRun(curve.label, curve.samples, owner);
        else
            addRun(curve.label, pieces);
        if (!curve.samples.empty())
            m_duration = std::max(m_duration, curve.samples.back().t);
    }
}

QPen FamilyOverlay::pen(std::size_t run, int, bool overlaid) const
{
    QPen pen(m_colors.at(run));
    pen.setWidthF(2.0);
    pen.setCosmetic(true);
    pen.setStyle(overlaid ? Qt::DashLine : Qt::SolidLine);
    return pen;
}

void FamilyOverlay::addBands(int, double tf, std::vector<Band>& bands) const
{
    // One lane per member in its colour; the live run takes the lane after the last member.
    const int lanes = curveCount() + 1;
    for (std::size_t k = 0; k < runs().size(); ++k) {
        Shading shading = stuck(k);
        for (Interval& iv : shading.intervals) {
            iv.from *= tf;
            iv.to *= tf;
        }
        QColor color = m_colors[k];
        color.setAlpha(style::laneAlpha);
        bands.push_back({std::move(shading.intervals), std::move(shading.weights), color, Band::Place::Lane,
                         static_cast<int>(k), lanes});
    }
}

QString FamilyOverlay::legendHtml() const
{
    const QStringList shown = m_legendLabels.size() == curveCount() ? m_legendLabels : labels();
    QString html;
    for (int i = 0; i < shown.size(); ++i)
        html += QStringLiteral("<span style='color:%1'><b>&#9644;&#9644;</b></span>&nbsp;%2 &nbsp; ")
                    .arg(color(i).name(), shown[i].toHtmlEscaped());
    return html;
}

QStringList FamilyOverlay::labels() const
{
    QStringList out;
    for (const auto& run : runs())
        out << run.label;
    return out;
}

QColor FamilyOverlay::color(int member) const
{
    return m_colors.at(static_cast<std::size_t>(member));
}

std::span<const hs::Sample> FamilyOverlay::samples(int member) const
{
    const Run& run = runs().at(static_cast<std::size_t>(member));
    return run.segments(0, run.size())[0];
}

} // namespace hsui
