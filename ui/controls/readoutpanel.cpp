// Cursor read-out of every output signal (see readoutpanel.hpp).
#include "controls/readoutpanel.hpp"

#include "units/displayunits.hpp"
#include "qtext.hpp"

#include <QGridLayout>
#include <QLabel>

namespace hsui {

ReadoutPanel::ReadoutPanel(const DisplayUnits& units, QWidget* parent) : QWidget(parent), m_units(units)
{
    auto* grid = new QGridLayout(this);
    grid->setContentsMargins(6, 4, 6, 4);
    grid->setVerticalSpacing(1);
    // A clear gap between a value and its unit, however narrow the dock ("1 0/1", not "10/1").
    grid->setHorizontalSpacing(10);
    m_heading = new QLabel(this);
    grid->addWidget(m_heading, 0, 0, 1, 3);
    int row = 1;
    for (const hs::SignalSpec& spec : hs::signalTable()) {
        auto* name = new QLabel(qs(spec.key), this);
        name->setToolTip(qs(spec.name));
        auto* value = new QLabel(this);
        value->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
        value->setTextInteractionFlags(Qt::TextSelectableByMouse);
        value->setMinimumWidth(90);
        auto* unit = new QLabel(this);
        grid->addWidget(name, row, 0);
        grid->addWidget(value, row, 1);
        grid->addWidget(unit, row, 2);
        m_values.push_back(value);
        m_unitLabels.push_back(unit);
        ++row;
    }
    grid->setRowStretch(row, 1);
    clear();
}

void ReadoutPanel::show(const hs::Sample& sample, bool atCursor)
{
    m_heading->setText(atCursor ? tr("<b>At the cursor</b>") : tr("<b>Newest sample</b>"));
    const auto table = hs::signalTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
        const double v = table[i].read(sample);
        m_values[i]->setText(table[i].isFlag ? QString::number(v, 'f', 0)
                                             : formatDisplay(v * m_units.factor(table[i])));
        m_unitLabels[i]->setText(m_units.unit(table[i]));
    }
}

void ReadoutPanel::clear()
{
    m_heading->setText(tr("<b>No samples yet</b>"));
    for (QLabel* v : m_values)
        v->clear();
}

QString ReadoutPanel::valueText(std::size_t signalIndex) const
{
    return m_values.at(signalIndex)->text();
}

} // namespace hsui
