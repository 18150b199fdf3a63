// Nondimensional or physical display units (see displayunits.hpp).
#include "units/displayunits.hpp"

#include "qtext.hpp"

namespace hsui {

DisplayUnits::DisplayUnits(QObject* parent) : QObject(parent), m_scales(hs::computeScales(m_base)) {}

void DisplayUnits::setBase(const hs::PhysicalBase& base)
{
    if (base == m_base)
        return;
    m_base = base;
    m_scales = hs::computeScales(base);
    emit changed();
}

void DisplayUnits::setPhysical(bool physical)
{
    if (physical == m_physical)
        return;
    m_physical = physical;
    emit changed();
}

double DisplayUnits::factor(hs::PhysicalDim dim) const
{
    return m_physical ? m_scales.factor(dim) : 1.0;
}

QString DisplayUnits::unit(const hs::ParamSpec& spec) const
{
    if (m_physical && spec.dim != hs::PhysicalDim::None)
        return qs(hs::physicalUnit(spec.dim));
    return qs(spec.unit);
}

QString DisplayUnits::unit(const hs::SignalSpec& spec) const
{
    if (m_physical && spec.dim != hs::PhysicalDim::None)
        return qs(hs::physicalUnit(spec.dim));
    return qs(spec.unit);
}

QString DisplayUnits::timeUnit() const
{
    return m_physical ? QStringLiteral("s") : QStringLiteral("T_c");
}

QString formatDisplay(double value)
{
    return QString::number(value, 'g', 6);
}

QString formatSpeed(double timesRealTime)
{
    // Three significant digits below 100, whole numbers above.
    const QString number = timesRealTime >= 99.95   ? QString::number(timesRealTime, 'f', 0)
                           : timesRealTime >= 0.001 ? QString::number(timesRealTime, 'g', 3)
                                                    : QString::number(timesRealTime, 'g', 2);
    return number + QLatin1Char('x');
}

} // namespace hsui
