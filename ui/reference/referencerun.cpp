// The pinned reference run and its actions (see referencerun.hpp).
#include "reference/referencerun.hpp"

#include "units/displayunits.hpp"
#include "qtext.hpp"
#include "plot/referenceoverlay.hpp"
#include "sim/simcontroller.hpp"

#include <QAction>
#include <QStringList>

namespace hsui {

namespace {
// At most this many differing parameters are named in the legend.
constexpr int maxNamed = 3;

QString displayValue(const hs::ParamSpec& spec, double value, const DisplayUnits& units)
{
    if (spec.isChoice()) {
        const auto i = static_cast<std::size_t>(value);
        return i < spec.choices.size() ? qs(spec.choices[i]) : QString::number(value);
    }
    const QString unit = units.unit(spec);
    const QString number = formatDisplay(value * units.factor(spec));
    return unit == QLatin1String("-") || unit.isEmpty() ? number : QStringLiteral("%1 %2").arg(number, unit);
}
} // namespace

ReferenceRun::ReferenceRun(const SimController& controller, PlotPanel& plots, const DisplayUnits& units,
                           QObject* parent)
    : QObject(parent), m_controller(controller), m_units(units)
{
    m_overlay = new ReferenceOverlay(plots, units, this);
    m_pin = new QAction(tr("&Pin reference"), this);
    m_pin->setToolTip(tr("Keep a copy of the current run and draw it faintly under the live curves; "
                         "change a parameter, reset and compare"));
    m_pin->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_P));
    m_clear = new QAction(tr("C&lear reference"), this);
    m_clear->setToolTip(tr("Remove the pinned reference run"));
    m_clear->setEnabled(false);
    connect(m_pin, &QAction::triggered, this, &ReferenceRun::pin);
    connect(m_clear, &QAction::triggered, this, &ReferenceRun::clear);
    connect(&controller, &SimController::parametersChanged, this, &ReferenceRun::relabel);
    connect(&units, &DisplayUnits::changed, this, &ReferenceRun::relabel);
}

bool ReferenceRun::pinned() const
{
    return m_overlay->pinned();
}

void ReferenceRun::pin()
{
    m_parameters = m_controller.parameters();
    m_overlay->pin(m_controller.history(), label());
    m_clear->setEnabled(true);
    emit changed();
}

void ReferenceRun::clear()
{
    m_overlay->clear();
    m_clear->setEnabled(false);
    emit changed();
}

QString ReferenceRun::label() const
{
    const hs::Parameters& now = m_controller.parameters();
    QStringList named;
    int differing = 0;
    for (const hs::ParamSpec& spec : hs::parameterTable()) {
        const double then = hs::getValue(m_parameters, spec);
        if (then == hs::getValue(now, spec))
            continue;
        if (++differing <= maxNamed)
            named << QStringLiteral("%1 = %2").arg(qs(spec.symbol), displayValue(spec, then, m_units));
    }
    if (differing == 0)
        return tr("same parameters as now");
    if (differing > maxNamed)
        named << tr("%n more", nullptr, differing - maxNamed);
    return named.join(QStringLiteral(", "));
}

void ReferenceRun::relabel()
{
    if (!pinned())
        return;
    m_overlay->setLabel(label());
    emit changed();
}

} // namespace hsui
