// The parameter sweep dialog (see sweepdialog.hpp).
#include "study/sweepdialog.hpp"

#include "memory_budget.hpp"
#include "qtext.hpp"
#include "study/studyrunner.hpp"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>

namespace hsui {

SweepDialog::SweepDialog(QWidget* parent) : QDialog(parent)
{
    setWindowTitle(tr("Parameter sweep"));
    m_runner = new StudyRunner(this);
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout();
    layout->addLayout(form);

    // The parameter, from the one table.
    m_parameter = new QComboBox(this);
    for (const hs::ParamSpec& spec : hs::parameterTable())
        m_parameter->addItem(QStringLiteral("%1  (%2, %3)").arg(qs(spec.key), qs(spec.symbol), qs(spec.group)),
                             qs(spec.key));
    form->addRow(tr("Parameter"), m_parameter);
    m_range = new QLabel(this);
    m_range->setWordWrap(true);
    form->addRow(QString(), m_range);

    // The values: a list, or from / to / count.
    m_listMode = new QRadioButton(tr("List"), this);
    m_list = new QLineEdit(this);
    m_list->setPlaceholderText(tr("e.g. 0.5, 1, 2"));
    auto* listRow = new QHBoxLayout();
    listRow->addWidget(m_listMode);
    listRow->addWidget(m_list, 1);
    form->addRow(tr("Values"), listRow);
    m_rangeMode = new QRadioButton(tr("From"), this);
    m_from = new QLineEdit(this);
    m_to = new QLineEdit(this);
    m_count = new QSpinBox(this);
    m_count->setRange(2, maxValues);
    m_count->setValue(4);
    m_spacing = new QComboBox(this);
    m_spacing->addItems({tr("linear"), tr("log")});
    auto* rangeRow = new QHBoxLayout();
    rangeRow->addWidget(m_rangeMode);
    rangeRow->addWidget(m_from, 1);
    rangeRow->addWidget(new QLabel(tr("to"), this));
    rangeRow->addWidget(m_to, 1);
    rangeRow->addWidget(new QLabel(tr("count"), this));
    rangeRow->addWidget(m_count);
    rangeRow->addWidget(m_spacing);
    form->addRow(QString(), rangeRow);
    m_listMode->setChecked(true);

    m_duration = new QDoubleSpinBox(this);
    m_duration->setDecimals(3);
    m_duration->setRange(1e-3, hs::kMaxDuration);
    m_duration->setToolTip(
        tr("Nondimensional time per run. Left at the scenario's own duration, a scenario given in "
           "input cycles keeps its cycles for every value (an omega sweep runs the same number of periods)."));
    form->addRow(tr("Duration"), m_duration);

    // Progress, message, buttons.
    m_bar.progress = new QProgressBar(this);
    m_bar.progress->setValue(0);
    layout->addWidget(m_bar.progress);
    m_bar.message = new QLabel(this);
    m_bar.message->setWordWrap(true);
    layout->addWidget(m_bar.message);
    auto* buttons = new QDialogButtonBox(this);
    m_bar.run = buttons->addButton(tr("Run sweep"), QDialogButtonBox::AcceptRole);
    m_bar.cancel = buttons->addButton(tr("Cancel sweep"), QDialogButtonBox::RejectRole);
    QPushButton* close = buttons->addButton(QDialogButtonBox::Close);
    layout->addWidget(buttons);
    setMinimumWidth(560);

    connect(m_parameter, &QComboBox::currentIndexChanged, this, &SweepDialog::onParameterChanged);
    connect(m_bar.run, &QPushButton::clicked, this, [this] { start(); });
    connect(m_bar.cancel, &QPushButton::clicked, this, &SweepDialog::cancel);
    connect(close, &QPushButton::clicked, this, &QDialog::hide);
    connect(m_runner, &StudyRunner::progress, this, [this](int done, int total) {
        m_bar.showProgress(done, total);
        m_done = done;
        m_total = total;
        showProgress();
    });
    connect(m_runner, &StudyRunner::estimate, this, [this](const QString& text) {
        if (!m_runner->busy())
            return;
        m_estimate = text;
        showProgress();
    });
    connect(m_runner, &StudyRunner::finished, this, &SweepDialog::onFinished);
    setParameter(QStringLiteral("mass"));
    onParameterChanged();
    setRunning(false);
}

void SweepDialog::setBaseScenario(const hs::Scenario& base)
{
    m_base = base;
    m_base.family = {};
    setDuration(m_base.effectiveDuration());
}

bool SweepDialog::setParameter(const QString& key)
{
    const int index = m_parameter->findData(key);
    if (index < 0)
        return false;
    m_parameter->setCurrentIndex(index);
    return true;
}

QString SweepDialog::parameter() const
{
    return m_parameter->currentData().toString();
}

void SweepDialog::onParameterChanged()
{
    const hs::ParamSpec* spec = hs::findParameter(stdString(parameter()));
    if (!spec)
        return;
    // A choice parameter takes a list of its choices only.
    if (spec->isChoice()) {
        QStringList choices;
        for (std::string_view c : spec->choices)
            choices << qs(c);
        m_range->setText(tr("%1: one of %2").arg(qs(spec->description), choices.join(QStringLiteral(", "))));
        m_listMode->setChecked(true);
        m_list->setPlaceholderText(choices.join(QStringLiteral(", ")));
    } else {
        m_range->setText(tr("%1, %2 to %3 [%4]")
                             .arg(qs(spec->description))
                             .arg(spec->minimum)
                             .arg(spec->maximum)
                             .arg(qs(spec->unit)));
        m_list->setPlaceholderText(tr("e.g. 0.5, 1, 2"));
        m_spacing->setCurrentIndex(spec->scale == hs::SliderScale::Log ? 1 : 0);
    }
    m_rangeMode->setEnabled(!spec->isChoice());
}

void SweepDialog::setValuesText(const QString& text)
{
    m_list->setText(text);
    m_listMode->setChecked(true);
}

void SweepDialog::setRange(const QString& from, const QString& to, int count, bool logarithmic)
{
    m_from->setText(from);
    m_to->setText(to);
    m_count->setValue(count);
    m_spacing->setCurrentIndex(logarithmic ? 1 : 0);
    m_rangeMode->setChecked(true);
}

void SweepDialog::setDuration(double duration)
{
    m_duration->setValue(duration);
}

double SweepDialog::duration() const
{
    return m_duration->value();
}

SweepValues SweepDialog::values() const
{
    const hs::ParamSpec* spec = hs::findParameter(stdString(parameter()));
    if (!spec)
        return {{}, tr("No parameter chosen")};
    // A list, or from / to / count; read and checked by the model (as the CLI's --values).
    const hs::ValueList list = m_listMode->isChecked() || spec->isChoice()
                                   ? hs::parseValueList(*spec, stdString(m_list->text()))
                                   : hs::parseValueRange(*spec, stdString(m_from->text()), stdString(m_to->text()),
                                                         m_count->value(), m_spacing->currentIndex() == 1);
    return {list.values, qs(list.error)};
}

QString SweepDialog::start()
{
    if (m_runner->busy())
        return tr("A sweep is running");
    const SweepValues v = values();
    if (!v.error.isEmpty()) {
        showMessage(v.error, true);
        return v.error;
    }
    // Only a changed duration replaces the scenario's own (which may be a number of cycles).
    hs::Scenario base = m_base;
    if (std::abs(m_duration->value() - m_base.effectiveDuration()) > 1e-9 * m_base.effectiveDuration()) {
        base.duration = m_duration->value();
        base.cycles = 0;
    }
    // Every member's samples are held (the plots draw them all): against the memory cap first.
    const hs::ParamSpec& spec = *hs::findParameter(stdString(parameter()));
    const hs::MemoryCap cap = hs::memoryCap();
    const hs::MemoryEstimate need = hs::sweepMemory(base, spec, v.values);
    if (!hs::checkMemory("", need, cap, "").empty()) {
        const hs::SweepLimits limits = hs::sweepLimits(base, spec, v.values, cap, hs::studyWorkers());
        QStringList ways;
        if (limits.values > 0 && limits.values < v.values.size())
            ways << tr("fewer values (at most %1)").arg(limits.values);
        if (limits.duration > 0)
            ways << tr("a shorter duration (at most %1)").arg(qs(hs::formatReadable(limits.duration)));
        if (limits.outputStep > 0)
            ways << tr("a scenario with a coarser output step (at least %1)")
                        .arg(qs(hs::formatReadable(limits.outputStep)));
        ways << tr("hydroservo-cli sweep --summary-only for the summary table alone (about %1)")
                    .arg(qs(hs::formatBytes(limits.summaryOnly.bytes)));
        const QString last = ways.takeLast();
        const QString text =
            qs(hs::checkMemory(tr("The %1 runs").arg(v.values.size()).toStdString(), need, cap, {})) +
            tr(". Nothing was started. Use %1 or %2; or raise the cap with %3 (set before the GUI starts).")
                .arg(ways.join(QStringLiteral(", ")), last, qs(hs::capWaysOut({})));
        showMessage(text, true);
        return text;
    }
    Family shell;
    // A custom sweep has no preset text: the study panel describes it from its values.
    shell.title = tr("Sweep of %1 (%2), from %3").arg(qs(spec.symbol), qs(spec.key), qs(m_base.name));
    shell.base = m_base;
    m_runner->startSweep(base, stdString(parameter()), v.values, std::move(shell));
    m_bar.showProgress(0, static_cast<int>(v.values.size()));
    m_done = 0;
    m_total = static_cast<int>(v.values.size());
    m_estimate.clear();
    showMessage(tr("Running %1 values of %2...").arg(v.values.size()).arg(parameter()), false);
    setRunning(true);
    return {};
}

void SweepDialog::showProgress()
{
    QString text = tr("%1 of %2 runs done").arg(m_done).arg(m_total);
    if (!m_estimate.isEmpty())
        text += QStringLiteral("; ") + m_estimate;
    m_bar.message->setText(text);
}

void SweepDialog::cancel()
{
    m_runner->cancel();
}

void SweepDialog::onFinished()
{
    setRunning(false);
    const std::shared_ptr<const Family> family = m_runner->sweepFamily();
    const hs::SweepResult& result = m_runner->sweepResult();
    if (!result.error.empty()) {
        showMessage(qs(result.error), true);
        return;
    }
    if (result.cancelled) {
        showMessage(tr("Cancelled after %1 of %2 runs; the family on show is unchanged.")
                        .arg(result.runs.size())
                        .arg(result.values.size()),
                    false);
        return;
    }
    showMessage(tr("%1 runs of %2 done and drawn.").arg(result.runs.size()).arg(qs(result.key)), false);
    // The family as the study thread built it: shared, not copied.
    emit familyReady(family);
}

void SweepDialog::showMessage(const QString& text, bool error)
{
    m_bar.showMessage(text, error);
}

QString SweepDialog::message() const
{
    return m_bar.messageText();
}

void SweepDialog::setRunning(bool running)
{
    m_bar.setRunning(running);
    m_parameter->setEnabled(!running);
}

} // namespace hsui
