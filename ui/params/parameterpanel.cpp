// Parameter panel generated from the model's parameter table (see parameterpanel.hpp).
#include "params/parameterpanel.hpp"

#include "units/displayunits.hpp"
#include "qtext.hpp"
#include "params/valuespinbox.hpp"

#include <QComboBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QToolTip>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <map>

namespace hsui {

namespace {
// Lower end of a logarithmic slider whose table minimum is not positive.
double logFloor(const hs::ParamSpec& spec)
{
    return spec.minimum > 0 ? spec.minimum : spec.maximum * 1e-4;
}

QString tooltipFor(const hs::ParamSpec& spec, const DisplayUnits& units)
{
    const double f = units.factor(spec);
    QString range;
    if (spec.isChoice()) {
        QStringList choices;
        for (auto c : spec.choices)
            choices << qs(c);
        range = choices.join(QStringLiteral(" | "));
    } else {
        range = QStringLiteral("%1 ... %2 %3")
                    .arg(formatDisplay(spec.minimum * f), formatDisplay(spec.maximum * f), units.unit(spec));
    }
    return QStringLiteral("<b>%1</b> (%2)<br>%3<br>Range: %4%5")
        .arg(qs(spec.symbol).toHtmlEscaped(), qs(spec.key), qs(spec.description).toHtmlEscaped(), range,
             spec.scale == hs::SliderScale::Log ? QStringLiteral(", logarithmic slider") : QString());
}
} // namespace

double ParameterPanel::sliderToValue(const hs::ParamSpec& spec, int position)
{
    const double x = std::clamp(position, 0, sliderSteps) / static_cast<double>(sliderSteps);
    if (spec.scale == hs::SliderScale::Log) {
        if (position <= 0)
            return spec.minimum;
        const double lo = logFloor(spec);
        return lo * std::pow(spec.maximum / lo, x);
    }
    return spec.minimum + x * (spec.maximum - spec.minimum);
}

int ParameterPanel::valueToSlider(const hs::ParamSpec& spec, double value)
{
    double x = 0;
    if (spec.scale == hs::SliderScale::Log) {
        const double lo = logFloor(spec);
        x = value <= lo ? 0.0 : std::log(value / lo) / std::log(spec.maximum / lo);
    } else if (spec.maximum > spec.minimum) {
        x = (value - spec.minimum) / (spec.maximum - spec.minimum);
    }
    return static_cast<int>(std::lround(std::clamp(x, 0.0, 1.0) * sliderSteps));
}

ParameterPanel::ParameterPanel(const DisplayUnits& units, QWidget* parent) : QWidget(parent), m_units(units)
{
    const auto table = hs::parameterTable();
    m_rows.resize(table.size());
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);

    // One group box per group, in the order the table first mentions them.
    std::map<std::string_view, QGridLayout*> grids;
    std::map<std::string_view, int> gridRows;
    for (std::size_t i = 0; i < table.size(); ++i) {
        const hs::ParamSpec& spec = table[i];
        QGridLayout*& grid = grids[spec.group];
        if (!grid) {
            auto* box = new QGroupBox(qs(spec.group), this);
            grid = new QGridLayout(box);
            grid->setContentsMargins(6, 4, 6, 4);
            grid->setVerticalSpacing(2);
            grid->setColumnStretch(1, 1);
            layout->addWidget(box);
        }
        buildRow(static_cast<int>(i), spec, grid, gridRows[spec.group]++);
    }
    layout->addStretch(1);
    connect(&m_units, &DisplayUnits::changed, this, &ParameterPanel::refreshUnits);
    refreshUnits();
}

void ParameterPanel::buildRow(int index, const hs::ParamSpec& spec, QGridLayout* grid, int gridRow)
{
    Row& row = m_rows[static_cast<std::size_t>(index)];
    row.symbol = new QLabel(qs(spec.symbol), this);
    row.symbol->setFixedWidth(64);
    grid->addWidget(row.symbol, gridRow, 0);

    // A choice parameter: a combo box across the slider and spin box columns.
    if (spec.isChoice()) {
        row.choice = new QComboBox(this);
        for (auto c : spec.choices)
            row.choice->addItem(qs(c));
        grid->addWidget(row.choice, gridRow, 1, 1, 3);
        connect(row.choice, &QComboBox::currentIndexChanged, this,
                [this, index](int choice) { emit edited(index, choice, m_nextDragId++); });
        return;
    }

    row.slider = new QSlider(Qt::Horizontal, this);
    row.slider->setRange(0, sliderSteps);
    row.slider->setMinimumWidth(110);
    row.spin = new ValueSpinBox(this);
    row.spin->setMinimumWidth(92);
    row.unit = new QLabel(this);
    row.unit->setMinimumWidth(64);
    grid->addWidget(row.slider, gridRow, 1);
    grid->addWidget(row.spin, gridRow, 2);
    grid->addWidget(row.unit, gridRow, 3);

    // A slider drag is one edit id from press to release.
    connect(row.slider, &QSlider::sliderPressed, this, [this, index] {
        m_rows[static_cast<std::size_t>(index)].dragging = true;
        m_currentDragId = m_nextDragId++;
    });
    connect(row.slider, &QSlider::sliderReleased, this,
            [this, index] { m_rows[static_cast<std::size_t>(index)].dragging = false; });
    connect(row.slider, &QSlider::valueChanged, this, [this, index](int position) {
        const hs::ParamSpec& s = hs::parameterTable()[static_cast<std::size_t>(index)];
        Row& r = m_rows[static_cast<std::size_t>(index)];
        const double value = sliderToValue(s, position);
        {
            const QSignalBlocker block(r.spin);
            r.spin->setValue(value * m_units.factor(s));
        }
        emit edited(index, value, r.dragging ? m_currentDragId : m_nextDragId++);
    });
    // A typed value: checked at the field before it is committed, then sent as typed (no other
    // parameter moves with it).
    row.spin->setCheck([this, index](const QString& text) { return problemWith(index, text); });
    connect(row.spin, &ValueSpinBox::refused, this, &ParameterPanel::refused);
    connect(row.spin, &QDoubleSpinBox::valueChanged, this, [this, index](double display) {
        const hs::ParamSpec& s = hs::parameterTable()[static_cast<std::size_t>(index)];
        Row& r = m_rows[static_cast<std::size_t>(index)];
        const double value = std::clamp(display / m_units.factor(s), s.minimum, s.maximum);
        {
            const QSignalBlocker block(r.slider);
            r.slider->setValue(valueToSlider(s, value));
        }
        emit typed(index, value, m_nextDragId++);
    });
}

QString ParameterPanel::problemWith(int index, const QString& text) const
{
    // The CLI's wording and rules: the table's range (in the units shown) and hs::validate.
    const hs::ParamSpec& spec = hs::parameterTable()[static_cast<std::size_t>(index)];
    const double factor = m_units.factor(spec);
    const QString unit = m_units.unit(spec);
    const std::string unitText = unit.toStdString();
    const hs::ParseResult parsed = hs::parseShown(spec, text.toStdString(), hs::ShownUnits{factor, unitText});
    const bool withUnit = unit != QLatin1String("-") && !unit.isEmpty();
    const QString what =
        QStringLiteral("%1 = %2%3").arg(qs(spec.symbol), text, withUnit ? QLatin1Char(' ') + unit : QString());
    if (!parsed.error.empty())
        return tr("%1 not changed: %2").arg(what, qs(parsed.error));
    hs::Parameters candidate = m_shown;
    hs::setValue(candidate, spec, parsed.value / factor);
    // The rules' values as the panel shows them (in physical units "1260 N", else as numbers).
    const hs::ValueFormat shownValue = [this](const hs::ParamSpec& s, double value) -> std::string {
        if (!m_units.physical())
            return hs::formatNumber(value);
        return (formatDisplay(value * m_units.factor(s)) + QLatin1Char(' ') + m_units.unit(s)).toStdString();
    };
    const std::vector<std::string> problems = hs::validate(candidate, shownValue);
    if (problems.empty())
        return {};
    QStringList lines;
    for (const auto& problem : problems)
        lines << qs(problem);
    return tr("%1 not changed: %2").arg(what, lines.join(QLatin1Char('\n')));
}

void ParameterPanel::showProblem(int index, const QString& message)
{
    if (ValueSpinBox* spin = m_rows.at(static_cast<std::size_t>(index)).spin)
        spin->showProblem(message);
    else
        emit refused(message);
}

void ParameterPanel::announce(int index, const QString& message)
{
    const hs::ParamSpec& spec = hs::parameterTable()[static_cast<std::size_t>(index)];
    const Row& row = m_rows.at(static_cast<std::size_t>(index));
    QString text = message;
    if (row.spin) {
        const QString unit = m_units.unit(spec);
        text += tr(": now %1 = %2%3")
                    .arg(qs(spec.symbol), row.spin->text(),
                         unit == QLatin1String("-") ? QString() : QLatin1Char(' ') + unit);
        QToolTip::showText(row.spin->mapToGlobal(QPoint(0, row.spin->height())), text, row.spin);
    }
    emit announced(text);
}

void ParameterPanel::showValue(int index, double value)
{
    const hs::ParamSpec& spec = hs::parameterTable()[static_cast<std::size_t>(index)];
    Row& row = m_rows[static_cast<std::size_t>(index)];
    if (row.choice) {
        const QSignalBlocker block(row.choice);
        row.choice->setCurrentIndex(static_cast<int>(value));
        return;
    }
    const QSignalBlocker blockSlider(row.slider);
    const QSignalBlocker blockSpin(row.spin);
    // While the user drags this slider, its position is the truth.
    if (!row.dragging)
        row.slider->setValue(valueToSlider(spec, value));
    row.spin->setValue(value * m_units.factor(spec));
    // A value shown anew ends a refusal's mark (unless the user is still typing in the field).
    if (!row.spin->editing())
        row.spin->clearProblem();
}

void ParameterPanel::setValues(const hs::Parameters& p)
{
    m_shown = p;
    const auto table = hs::parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i)
        showValue(static_cast<int>(i), hs::getValue(p, table[i]));
}

void ParameterPanel::refreshUnits()
{
    const auto table = hs::parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
        const hs::ParamSpec& spec = table[i];
        Row& row = m_rows[i];
        const QString tip = tooltipFor(spec, m_units);
        row.symbol->setToolTip(tip);
        if (row.choice) {
            row.choice->setToolTip(tip);
            continue;
        }
        row.slider->setToolTip(tip);
        row.spin->setToolTip(tip);
        row.unit->setText(m_units.unit(spec));
        const QSignalBlocker block(row.spin);
        const double f = m_units.factor(spec);
        row.spin->setRange(spec.minimum * f, spec.maximum * f);
    }
    setValues(m_shown);
}

QSlider* ParameterPanel::slider(int specIndex) const
{
    return m_rows.at(static_cast<std::size_t>(specIndex)).slider;
}
ValueSpinBox* ParameterPanel::spinBox(int specIndex) const
{
    return m_rows.at(static_cast<std::size_t>(specIndex)).spin;
}
QLabel* ParameterPanel::unitLabel(int specIndex) const
{
    return m_rows.at(static_cast<std::size_t>(specIndex)).unit;
}

} // namespace hsui
