// The Physical base group (see physicalbasepanel.hpp).
#include "params/physicalbasepanel.hpp"

#include "params/valuespinbox.hpp"
#include "qtext.hpp"
#include "units/displayunits.hpp"

#include <QGridLayout>
#include <QLabel>
#include <QSignalBlocker>

namespace hsui {

namespace {

// The keys of the group and the unit each is shown in (SI per shown unit).
struct Shown {
    std::string_view key;
    const char* unit;
    double siPerShown;
};
constexpr Shown kShown[] = {
    {"supply_pressure", "bar", 1e5}, {"piston_area", "cm\u00B2", 1e-4},  {"bore_diameter", "mm", 1e-3},
    {"rod_diameter", "mm", 1e-3},    {"spool_diameter", "mm", 1e-3},     {"max_spool_travel", "mm", 1e-3},
    {"bulk_modulus", "MPa", 1e6},    {"total_volume", "cm\u00B3", 1e-6}, {"discharge_coefficient", "-", 1},
    {"density", "kg/m\u00B3", 1},    {"rated_flow", "l/min", 1.0 / 6e4}, {"rated_pressure_drop", "bar", 1e5},
};

} // namespace

PhysicalBasePanel::PhysicalBasePanel(QWidget* parent) : QGroupBox(tr("Physical base"), parent)
{
    auto* grid = new QGridLayout(this);
    grid->setContentsMargins(6, 4, 6, 4);
    grid->setVerticalSpacing(2);
    grid->setColumnStretch(1, 1);
    int line = 0;
    for (const Shown& shown : kShown) {
        Row row;
        row.key = hs::findPhysicalKey(shown.key);
        row.siPerShown = shown.siPerShown;
        row.unit = QString::fromUtf8(shown.unit);
        row.spin = new ValueSpinBox(this);
        row.spin->setMinimumWidth(92);
        const hs::PhysicalKey* key = row.key;
        const double siPerShown = row.siPerShown;
        const QString unit = row.unit;
        auto* symbol = new QLabel(qs(key->symbol), this);
        symbol->setFixedWidth(64);
        const QString tip = QStringLiteral("<b>%1</b> (physical.%2)<br>%3")
                                .arg(qs(key->symbol), qs(key->key), qs(key->description).toHtmlEscaped());
        symbol->setToolTip(tip);
        row.spin->setToolTip(tip);
        // A typed value: within the key's range (a load key's range at this base), in the shown unit.
        row.spin->setCheck([this, key, siPerShown, unit](const QString& text) -> QString {
            bool ok = false;
            const double shownValue = text.toDouble(&ok);
            const hs::PhysicalRange range = hs::physicalRange(*key, m_base);
            const QString problem = tr("%1 must be a number in [%2, %3] %4")
                                        .arg(qs(key->symbol), formatDisplay(range.minimum / siPerShown),
                                             formatDisplay(range.maximum / siPerShown), unit);
            if (!ok)
                return problem;
            hs::PhysicalBase base = m_base;
            hs::Parameters p = m_parameters;
            const std::string error = hs::setPhysical(*key, shownValue * siPerShown, base, p);
            return error.empty() ? QString()
                                 : tr("%1 = %2 %3 not changed: %4").arg(qs(key->symbol), text, unit, qs(error));
        });
        connect(row.spin, &ValueSpinBox::refused, this, &PhysicalBasePanel::refused);
        connect(row.spin, &QDoubleSpinBox::valueChanged, this,
                [this, key, siPerShown](double shownValue) { emit edited(key, shownValue * siPerShown); });
        grid->addWidget(symbol, line, 0);
        grid->addWidget(row.spin, line, 1);
        grid->addWidget(new QLabel(unit, this), line, 2);
        m_rows.push_back(row);
        ++line;
    }
    // The derived scales, read-only.
    const auto derived = [&](const QString& symbol, const QString& tip) {
        auto* name = new QLabel(symbol, this);
        auto* value = new QLabel(this);
        name->setToolTip(tip);
        value->setToolTip(tip);
        grid->addWidget(name, line, 0);
        grid->addWidget(value, line, 1, 1, 2);
        ++line;
        return value;
    };
    m_tc = derived(QStringLiteral("T_c"), tr("Time scale T_c = A_p Z_max / Q_max"));
    m_qmax = derived(QStringLiteral("Q_max"), tr("Flow scale Q_max = C_d pi D sqrt(2/rho) Z_max sqrt(P_s/2)"));
    m_bv = derived(QStringLiteral("B_v"),
                   tr("Orifice coefficient: Q = B_v x sqrt(dp) through one land; C_d pi D sqrt(2/rho), "
                      "or from the datasheet Q_N / (Z_max sqrt(dp_N / 2)) when Q_N > 0"));
    m_omega = derived(QStringLiteral("\u03C9_h"),
                      tr("Hydraulic natural frequency at y(0): sqrt(4 beta A_p^2 / (V_t M)) at mid-stroke"));
}

void PhysicalBasePanel::setState(const hs::PhysicalBase& base, const hs::Parameters& p)
{
    m_base = base;
    m_parameters = p;
    for (const Row& row : m_rows) {
        const hs::PhysicalRange range = hs::physicalRange(*row.key, base);
        const QSignalBlocker block(row.spin);
        row.spin->setRange(range.minimum / row.siPerShown, range.maximum / row.siPerShown);
        row.spin->setValue(hs::physicalValue(*row.key, base, p) / row.siPerShown);
        if (!row.spin->editing())
            row.spin->clearProblem();
    }
    const hs::Scales s = hs::computeScales(base);
    m_tc->setText(tr("%1 ms").arg(formatDisplay(s.tc * 1e3)));
    m_qmax->setText(tr("%1 l/min").arg(formatDisplay(s.qmax * 6e4)));
    m_bv->setText(tr("%1 m\u00B2/(s \u221APa)").arg(formatDisplay(s.bv)));
    const double omega = hs::hydraulicNaturalFrequency(base, p);
    m_omega->setText(tr("%1 rad/s (%2 Hz)").arg(formatDisplay(omega), formatDisplay(omega / (2 * M_PI))));
}

ValueSpinBox* PhysicalBasePanel::spinBox(std::string_view key) const
{
    for (const Row& row : m_rows)
        if (row.key->key == key)
            return row.spin;
    return nullptr;
}

} // namespace hsui
