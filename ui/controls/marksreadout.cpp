// The instruments between the two marks (see marksreadout.hpp).
#include "controls/marksreadout.hpp"

#include "qtext.hpp"
#include "figurerenderer.hpp"
#include "sim/eventlog.hpp"
#include "sim/history.hpp"
#include "units/displayunits.hpp"

#include <QGridLayout>
#include <QLabel>

#include <cmath>

namespace hsui {

const std::vector<const hs::SignalSpec*>& markSignals()
{
    static const std::vector<const hs::SignalSpec*> specs = [] {
        std::vector<const hs::SignalSpec*> list;
        // The signals a figure plots against time: the four plots and the friction views' two forces.
        for (const std::string& key : allPanelKeys)
            list.push_back(hs::findSignal(key));
        return list;
    }();
    return specs;
}

std::optional<double> MarkReadings::dt() const
{
    if (!t1 || !t2)
        return std::nullopt;
    return *t2 - *t1;
}

std::optional<double> MarkReadings::difference(std::size_t signal) const
{
    if (!t1 || !t2 || signal >= values.size())
        return std::nullopt;
    return values[signal][1] - values[signal][0];
}

MarkReadings readMarks(const History& history, const EventLog& events, std::optional<double> mark1,
                       std::optional<double> mark2)
{
    MarkReadings r;
    r.t1 = mark1;
    r.t2 = mark2;
    // The sample each mark reads: an event's at its exact time, else the nearest recorded one.
    std::optional<hs::Sample> at[2];
    const std::optional<double> marks[2] = {mark1, mark2};
    for (int m = 0; m < 2; ++m) {
        if (!marks[m] || history.empty())
            continue;
        const std::size_t e = events.firstAtOrAfter(*marks[m]);
        at[m] = e < events.size() && events.at(e).event.t == *marks[m] ? events.at(e).sample
                                                                       : history.at(history.nearest(*marks[m]));
    }
    for (const hs::SignalSpec* spec : markSignals())
        r.values.push_back({at[0] ? spec->read(*at[0]) : std::nan(""), at[1] ? spec->read(*at[1]) : std::nan("")});
    return r;
}

MarksReadout::MarksReadout(const DisplayUnits& units, QWidget* parent) : QWidget(parent), m_units(units)
{
    auto* grid = new QGridLayout(this);
    grid->setContentsMargins(6, 4, 6, 4);
    grid->setVerticalSpacing(2);
    grid->setHorizontalSpacing(8);
    m_stopwatch = new QLabel(this);
    m_stopwatch->setWordWrap(true);
    m_stopwatch->setTextInteractionFlags(Qt::TextSelectableByMouse);
    grid->addWidget(m_stopwatch, 0, 0, 1, 4);
    const QStringList heads{tr("mark 1"), tr("mark 2"), tr("2 - 1")};
    for (int c = 0; c < 3; ++c) {
        auto* head = new QLabel(QStringLiteral("<b>%1</b>").arg(heads[c]), this);
        head->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
        grid->addWidget(head, 1, c + 1);
    }
    auto* tName = new QLabel(QStringLiteral("t"), this);
    grid->addWidget(tName, 2, 0);
    for (int m = 0; m < 2; ++m) {
        m_times[m] = new QLabel(this);
        m_times[m]->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
        grid->addWidget(m_times[m], 2, m + 1);
    }
    int row = 3;
    for (const hs::SignalSpec* spec : markSignals()) {
        auto* name = new QLabel(this);
        name->setToolTip(qs(spec->name));
        grid->addWidget(name, row, 0);
        m_names.push_back(name);
        std::array<QLabel*, 3> cells{};
        for (int c = 0; c < 3; ++c) {
            cells[c] = new QLabel(this);
            cells[c]->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
            cells[c]->setTextInteractionFlags(Qt::TextSelectableByMouse);
            grid->addWidget(cells[c], row, c + 1);
        }
        m_cells.push_back(cells);
        ++row;
    }
    auto* hint =
        new QLabel(tr("Set the marks at the cursor with Ctrl+1 and Ctrl+2 (or the timeline's right button)."), this);
    hint->setWordWrap(true);
    hint->setEnabled(false);
    grid->addWidget(hint, row, 0, 1, 4);
    grid->setRowStretch(row + 1, 1);
    grid->setColumnStretch(1, 1);
    grid->setColumnStretch(2, 1);
    grid->setColumnStretch(3, 1);
    show(MarkReadings{});
}

void MarksReadout::show(const MarkReadings& readings)
{
    // Four significant digits keep three columns readable in a narrow dock; the tooltip has six.
    const auto cell = [](QLabel* label, std::optional<double> value, double factor) {
        const bool shown = value && std::isfinite(*value);
        label->setText(shown ? QString::number(*value * factor, 'g', 4) : QStringLiteral("-"));
        label->setToolTip(shown ? formatDisplay(*value * factor) : QString());
    };
    const double tf = m_units.timeFactor();
    if (const std::optional<double> dt = readings.dt()) {
        QString text = tr("<b>Stopwatch</b> &Delta;t = t2 - t1 = %1 T_c").arg(formatDisplay(*dt));
        if (m_units.physical())
            text += tr(" = %1 s").arg(formatDisplay(*dt * tf));
        m_stopwatch->setText(text);
    } else {
        m_stopwatch->setText(tr("<b>Stopwatch</b> needs both marks."));
    }
    cell(m_times[0], readings.t1, tf);
    cell(m_times[1], readings.t2, tf);
    const auto& specs = markSignals();
    for (std::size_t s = 0; s < specs.size(); ++s) {
        const double f = m_units.factor(*specs[s]);
        m_names[s]->setText(QStringLiteral("%1 [%2]").arg(qs(specs[s]->key), m_units.unit(*specs[s])));
        const bool has = s < readings.values.size();
        cell(m_cells[s][0], has ? std::optional<double>(readings.values[s][0]) : std::nullopt, f);
        cell(m_cells[s][1], has ? std::optional<double>(readings.values[s][1]) : std::nullopt, f);
        cell(m_cells[s][2], readings.difference(s), f);
    }
}

QString MarksReadout::stopwatchText() const
{
    return m_stopwatch->text();
}

QString MarksReadout::cellText(std::size_t signal, int column) const
{
    return m_cells.at(signal).at(static_cast<std::size_t>(column))->text();
}

} // namespace hsui
