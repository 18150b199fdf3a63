// The unit system the GUI shows: nondimensional (as inside the model) or physical, with the
// scales of the scenario's hs::PhysicalBase (SimController::physicalBase(); the default base of
// paper Table 1 and the documented defaults when the scenario has none). One object
// serves the parameter panel, the plots, the cursor read-out and the status bar, so that all of
// them switch together and show the same run.
#pragma once

#include "parameters.hpp"
#include "signals.hpp"
#include "units.hpp"

#include <QObject>
#include <QString>

namespace hsui {

class DisplayUnits : public QObject {
    Q_OBJECT
public:
    explicit DisplayUnits(QObject* parent = nullptr);

    bool physical() const { return m_physical; }
    void setPhysical(bool physical);

    // Display value = nondimensional value * factor(dim).
    double factor(hs::PhysicalDim dim) const;
    double factor(const hs::ParamSpec& spec) const { return factor(spec.dim); }
    double factor(const hs::SignalSpec& spec) const { return factor(spec.dim); }
    QString unit(const hs::ParamSpec& spec) const;
    QString unit(const hs::SignalSpec& spec) const;
    // The time axis: T_c in nondimensional units, seconds in physical units.
    double timeFactor() const { return factor(hs::PhysicalDim::Time); }
    QString timeUnit() const;
    const hs::Scales& scales() const { return m_scales; }
    // The base the physical scales come from (changed() when it changes).
    const hs::PhysicalBase& base() const { return m_base; }
    void setBase(const hs::PhysicalBase& base);

signals:
    void changed();

private:
    hs::PhysicalBase m_base;
    hs::Scales m_scales;
    bool m_physical = false;
};

// Number formatting shared by the panel, the read-out and the status bar (6 significant digits).
QString formatDisplay(double value);
// A speed in times real time: "0.02x", "24.3x", "1000x" (never an exponent).
QString formatSpeed(double timesRealTime);

} // namespace hsui
