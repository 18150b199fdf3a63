// The "Physical base" group of the parameter dock, shown with physical units on: the constants
// that fix the scales (P_s, A_p, D, Z_max, C_d, rho) and the oil (beta, V_t), each a key of
// hs::physicalKeys() edited in a practical unit (bar, cm^2, mm, MPa, cm^3), with the derived
// T_c, Q_max and hydraulic natural frequency shown as they change. An edit is sent as its SI value
// (edited()); the owner applies it with hs::setPhysical (a base constant keeps the servo's SI
// load, beta sets K1, V_t sets K2). A typed value outside the key's range stays in the field,
// marked, with the message (ValueSpinBox).
#pragma once

#include "units.hpp"

#include <QGroupBox>

#include <vector>

class QLabel;

namespace hsui {

class ValueSpinBox;

class PhysicalBasePanel : public QGroupBox {
    Q_OBJECT
public:
    explicit PhysicalBasePanel(QWidget* parent = nullptr);

    // Show a base and the parameters it scales (no edit signals).
    void setState(const hs::PhysicalBase& base, const hs::Parameters& p);

    // For the tests: the row of a key (null when the group has none), the derived read-outs.
    ValueSpinBox* spinBox(std::string_view key) const;
    QLabel* tcLabel() const { return m_tc; }
    QLabel* qmaxLabel() const { return m_qmax; }
    QLabel* omegaLabel() const { return m_omega; }

signals:
    void edited(const hs::PhysicalKey* key, double siValue);
    void refused(const QString& message);

private:
    struct Row {
        const hs::PhysicalKey* key = nullptr;
        double siPerShown = 1.0; // SI value = shown value * siPerShown
        QString unit;
        ValueSpinBox* spin = nullptr;
    };
    std::vector<Row> m_rows;
    hs::PhysicalBase m_base;
    hs::Parameters m_parameters;
    QLabel* m_tc = nullptr;
    QLabel* m_qmax = nullptr;
    QLabel* m_bv = nullptr; // the orifice coefficient B_v
    QLabel* m_omega = nullptr;
};

} // namespace hsui
