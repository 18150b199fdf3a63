// A pinned reference run drawn under the live curves (see referenceoverlay.hpp).
#include "plot/referenceoverlay.hpp"

#include "figurestyle.hpp"
#include "plot/signalchart.hpp"

#include <QChart>
#include <QGraphicsSimpleTextItem>

namespace hsui {

ReferenceOverlay::ReferenceOverlay(PlotPanel& plots, const DisplayUnits& units, QObject* parent)
    : StaticLayer(plots, units, parent)
{
    connect(plots.chart(0)->chart(), &QChart::plotAreaChanged, this, &ReferenceOverlay::placeLegend);
}

ReferenceOverlay::~ReferenceOverlay() = default;

QPen ReferenceOverlay::pen(std::size_t, int plot, bool) const
{
    // Light, thin and dashed: the signal's own colour, mostly transparent.
    QColor color = style::signalColors[static_cast<std::size_t>(plot)];
    color.setAlpha(120);
    QPen pen(color);
    pen.setWidthF(1.4);
    pen.setCosmetic(true);
    pen.setStyle(Qt::DashLine);
    return pen;
}

void ReferenceOverlay::clear()
{
    clearRuns();
    delete m_legend;
    m_legend = nullptr;
    m_label.clear();
}

void ReferenceOverlay::pin(const History& history, const QString& label)
{
    clear();
    const auto pieces = history.segments(0, history.size());
    addRun(QStringLiteral("reference"), pieces);
    // The legend entry, in the top plot's corner.
    m_legend = new QGraphicsSimpleTextItem(plots().chart(0)->chart());
    m_legend->setBrush(style::textColor);
    m_legend->setZValue(100);
    setLabel(label);
}

void ReferenceOverlay::setLabel(const QString& label)
{
    m_label = label;
    if (!m_legend)
        return;
    m_legend->setText(QStringLiteral("- - - reference (%1)").arg(label));
    placeLegend();
}

void ReferenceOverlay::placeLegend()
{
    if (!m_legend)
        return;
    const QRectF area = plots().chart(0)->chart()->plotArea();
    const QRectF box = m_legend->boundingRect();
    m_legend->setPos(area.right() - box.width() - 6, area.top() + 2);
}

} // namespace hsui
