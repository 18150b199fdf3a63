// Study > Fit to measurement...: see fitdialog.hpp.
#include "study/fitdialog.hpp"

#include "units/displayunits.hpp"

#include "parameters.hpp"
#include "qtext.hpp"
#include "signals.hpp"
#include "study.hpp"
#include "units.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSpinBox>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hsui {

namespace {

QString number(double v)
{
    return std::isfinite(v) ? QString::number(v, 'g', 5) : QStringLiteral("-");
}

// The numeric parameters a fit may identify, in table order.
std::vector<const hs::ParamSpec*> fittableParameters()
{
    std::vector<const hs::ParamSpec*> out;
    for (const hs::ParamSpec& spec : hs::parameterTable())
        if (!spec.isChoice())
            out.push_back(&spec);
    return out;
}

} // namespace

FitDialog::FitDialog(MeasurementSource measurement, ScenarioSource scenario, Apply apply, QWidget* parent)
    : QDialog(parent), m_measurementSource(std::move(measurement)), m_scenarioSource(std::move(scenario)),
      m_apply(std::move(apply))
{
    setWindowTitle(tr("Fit to measurement"));
    auto* top = new QVBoxLayout(this);
    m_source = new QLabel(this);
    m_source->setWordWrap(true);
    top->addWidget(m_source);

    auto* columns = new QHBoxLayout;
    top->addLayout(columns, 1);
    // Left: what to fit and how.
    auto* left = new QVBoxLayout;
    columns->addLayout(left, 2);
    auto* paramBox = new QGroupBox(tr("Parameters to identify (start: the current scenario)"), this);
    auto* paramLayout = new QVBoxLayout(paramBox);
    m_parameters = new QTableWidget(this);
    paramLayout->addWidget(m_parameters);
    left->addWidget(paramBox, 1);
    buildParameterTable();

    auto* signalBox = new QGroupBox(tr("Signals to match and their weights (empty: 1 / range)"), this);
    auto* signalLayout = new QGridLayout(signalBox);
    for (std::size_t k = 0; k < hs::measuredCount; ++k) {
        m_match[k] = new QCheckBox(qs(hs::measuredKey(hs::Measured(k))), this);
        m_weight[k] = new QLineEdit(this);
        m_weight[k]->setPlaceholderText(tr("1 / range"));
        signalLayout->addWidget(m_match[k], 0, static_cast<int>(2 * k));
        signalLayout->addWidget(m_weight[k], 0, static_cast<int>(2 * k + 1));
    }
    left->addWidget(signalBox);

    auto* optionBox = new QGroupBox(tr("Search (NLopt)"), this);
    auto* options = new QFormLayout(optionBox);
    m_global = new QComboBox(this);
    m_global->addItems(qsList(hs::fitGlobalNames()));
    m_local = new QComboBox(this);
    m_local->addItems(qsList(hs::fitLocalNames()));
    m_evaluations = new QSpinBox(this);
    m_evaluations->setRange(10, hs::kMaxFitEvaluations);
    m_evaluations->setValue(hs::FitOptions{}.maxEvaluations);
    m_seconds = new QSpinBox(this);
    m_seconds->setRange(1, 86400);
    m_seconds->setValue(static_cast<int>(hs::FitOptions{}.maxSeconds));
    m_seconds->setSuffix(tr(" s"));
    options->addRow(tr("Global stage"), m_global);
    options->addRow(tr("Local stage"), m_local);
    options->addRow(tr("Most evaluations"), m_evaluations);
    options->addRow(tr("Most wall time"), m_seconds);
    left->addWidget(optionBox);

    auto* buttons = new QHBoxLayout;
    m_run = new QPushButton(tr("Run fit"), this);
    m_cancel = new QPushButton(tr("Cancel"), this);
    m_cancel->setEnabled(false);
    m_progress = new QProgressBar(this);
    m_status = new QLabel(this);
    buttons->addWidget(m_run);
    buttons->addWidget(m_cancel);
    buttons->addWidget(m_progress, 1);
    left->addLayout(buttons);
    left->addWidget(m_status);

    // Right: the result (values, correlations, warnings) over the plots (each signal's overlay and
    // its residuals, one time window for all).
    auto* right = new QSplitter(Qt::Vertical, this);
    columns->addWidget(right, 3);
    m_tabs = new QTabWidget(right);
    auto* values = new QWidget(m_tabs);
    auto* valuesLayout = new QVBoxLayout(values);
    m_results = new QTableWidget(0, 7, values);
    m_results->setHorizontalHeaderLabels(
        {tr("Parameter"), tr("Fitted"), tr("Std error"), tr("Profile 95 %"), tr("Start"), tr("Bounds"), tr("Note")});
    m_results->verticalHeader()->hide();
    m_results->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_results->setEditTriggers(QAbstractItemView::NoEditTriggers);
    valuesLayout->addWidget(m_results, 1);
    m_tabs->addTab(values, tr("Values"));
    auto* search = new QScrollArea(m_tabs);
    m_message = new QLabel(search);
    m_message->setWordWrap(true);
    m_message->setAlignment(Qt::AlignLeft | Qt::AlignTop);
    m_message->setTextInteractionFlags(Qt::TextSelectableByMouse);
    search->setWidget(m_message);
    search->setWidgetResizable(true);
    m_tabs->addTab(search, tr("Search and signals"));
    auto* correlations = new QWidget(m_tabs);
    auto* correlationLayout = new QVBoxLayout(correlations);
    m_correlation = new QTableWidget(correlations);
    m_correlation->setEditTriggers(QAbstractItemView::NoEditTriggers);
    correlationLayout->addWidget(new QLabel(tr("Correlations (|r| > 0.95: not identifiable apart)"), correlations));
    correlationLayout->addWidget(m_correlation, 1);
    m_tabs->addTab(correlations, tr("Correlations"));
    m_warnings = new QListWidget(m_tabs);
    m_warnings->setWordWrap(true);
    m_tabs->addTab(m_warnings, tr("Warnings"));
    auto* plotPane = new QWidget(right);
    auto* plotPaneLayout = new QVBoxLayout(plotPane);
    plotPaneLayout->setContentsMargins(0, 0, 0, 0);
    auto* zoomRow = new QHBoxLayout;
    zoomRow->addWidget(new QLabel(tr("Drag to zoom, wheel: time, Shift+wheel: values, double click: all"), plotPane),
                       1);
    m_resetZoom = new QPushButton(tr("Reset zoom"), plotPane);
    zoomRow->addWidget(m_resetZoom);
    plotPaneLayout->addLayout(zoomRow);
    auto* plots = new QWidget(plotPane);
    auto* plotLayout = new QVBoxLayout(plots);
    plotLayout->setContentsMargins(0, 0, 0, 0);
    for (std::size_t k = 0; k < hs::measuredCount; ++k) {
        m_plots[k] = new FitPlot(plots, FitPlot::Kind::Overlay);
        m_residualPlots[k] = new FitPlot(plots, FitPlot::Kind::Residual);
        plotLayout->addWidget(m_plots[k]);
        plotLayout->addWidget(m_residualPlots[k]);
        m_plots[k]->hide(); // until a result
        m_residualPlots[k]->hide();
    }
    for (std::size_t k = 0; k < 2 * hs::measuredCount; ++k) {
        FitPlot* from = k < hs::measuredCount ? m_plots[k] : m_residualPlots[k - hs::measuredCount];
        connect(from, &FitPlot::timeWindowChanged, this, [this, from](std::optional<std::pair<double, double>> window) {
            for (std::size_t j = 0; j < hs::measuredCount; ++j)
                for (FitPlot* to : {m_plots[j], m_residualPlots[j]})
                    if (to != from)
                        to->setTimeWindow(window);
        });
    }
    connect(m_resetZoom, &QPushButton::clicked, this, [this] {
        for (std::size_t j = 0; j < hs::measuredCount; ++j)
            for (FitPlot* plot : {m_plots[j], m_residualPlots[j]})
                plot->setTimeWindow(std::nullopt);
    });
    auto* scroll = new QScrollArea(plotPane);
    scroll->setWidget(plots);
    scroll->setWidgetResizable(true);
    plotPaneLayout->addWidget(scroll, 1);
    right->addWidget(m_tabs);
    right->addWidget(plotPane);
    right->setStretchFactor(0, 2);
    right->setStretchFactor(1, 3);
    auto* close = new QHBoxLayout;
    m_applyButton = new QPushButton(tr("Apply fitted values"), this);
    m_applyButton->setEnabled(false);
    m_applyButton->setToolTip(
        tr("Set the fitted values (one undo step) and run again from t = 0 over the measurement"));
    m_profileButton = new QPushButton(tr("Profile intervals"), this);
    m_profileButton->setEnabled(false);
    m_profileButton->setToolTip(tr("95 % profile-likelihood interval of each fitted value: each held on a grid about "
                                   "it while the others are fitted again (in the background; Cancel stops it)"));
    m_reportButton = new QPushButton(tr("Export report..."), this);
    m_reportButton->setEnabled(false);
    m_reportButton->setToolTip(tr("The values, intervals, warnings and plots as HTML or PDF"));
    auto* closeButton = new QPushButton(tr("Close"), this);
    m_fitAgain = new QPushButton(tr("Fit again from the profiles' best"), this);
    m_fitAgain->setEnabled(false);
    m_fitAgain->setToolTip(tr("The profiles found a lower cost than the fit (a local minimum): fit again from there"));
    close->addWidget(m_profileButton);
    close->addWidget(m_fitAgain);
    close->addWidget(m_reportButton);
    close->addStretch(1);
    close->addWidget(m_applyButton);
    close->addWidget(closeButton);
    top->addLayout(close);

    connect(m_run, &QPushButton::clicked, this, &FitDialog::run);
    connect(m_cancel, &QPushButton::clicked, this, &FitDialog::cancel);
    connect(m_applyButton, &QPushButton::clicked, this, &FitDialog::applyResult);
    connect(m_profileButton, &QPushButton::clicked, this, &FitDialog::runProfiles);
    connect(m_fitAgain, &QPushButton::clicked, this, &FitDialog::fitAgainFromProfiles);
    connect(m_reportButton, &QPushButton::clicked, this, &FitDialog::exportReportChosen);
    connect(closeButton, &QPushButton::clicked, this, &QDialog::close);
    setFitted("coulomb", true);
    setFitted("stiction", true);
    // Large, for the plots, but never past the screen.
    const QSize available = screen() ? screen()->availableGeometry().size() : QSize(1280, 720);
    resize(std::min(1400, available.width() - 40), std::min(900, available.height() - 60));
    right->setSizes({std::max(190, height() / 3), std::max(300, 2 * height() / 3)}); // the plots get the most
}

FitDialog::~FitDialog() = default; // the job cancels the fit and waits for it

void FitDialog::showProgress(int evaluations, double bestCost)
{
    m_progress->setValue(std::min(evaluations, m_progress->maximum()));
    m_status->setText(m_profiling ? tr("%1 profile points").arg(evaluations)
                                  : tr("%1 evaluations, best cost %2").arg(evaluations).arg(number(bestCost)));
}

void FitDialog::buildParameterTable()
{
    const std::vector<const hs::ParamSpec*> specs = fittableParameters();
    m_parameters->setColumnCount(5);
    m_parameters->setHorizontalHeaderLabels({tr("Parameter"), tr("Start"), tr("Low"), tr("High"), tr("Unit")});
    m_parameters->verticalHeader()->hide();
    m_parameters->setRowCount(static_cast<int>(specs.size()));
    for (int row = 0; row < static_cast<int>(specs.size()); ++row) {
        const hs::ParamSpec& spec = *specs[static_cast<std::size_t>(row)];
        auto* name = new QTableWidgetItem(QStringLiteral("%1  %2").arg(qs(spec.key), qs(spec.symbol)));
        name->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
        name->setCheckState(Qt::Unchecked);
        name->setData(Qt::UserRole, qs(spec.key));
        name->setToolTip(qs(spec.description));
        m_parameters->setItem(row, 0, name);
        auto* start = new QTableWidgetItem;
        start->setFlags(Qt::ItemIsEnabled);
        m_parameters->setItem(row, 1, start);
        m_parameters->setItem(row, 2, new QTableWidgetItem(number(spec.minimum)));
        m_parameters->setItem(row, 3, new QTableWidgetItem(number(spec.maximum)));
        auto* unit = new QTableWidgetItem;
        unit->setFlags(Qt::ItemIsEnabled);
        m_parameters->setItem(row, 4, unit);
    }
    m_parameters->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
}

void FitDialog::setFitted(std::string_view key, bool on)
{
    for (int row = 0; row < m_parameters->rowCount(); ++row)
        if (m_parameters->item(row, 0)->data(Qt::UserRole).toString() == qs(key))
            m_parameters->item(row, 0)->setCheckState(on ? Qt::Checked : Qt::Unchecked);
}

void FitDialog::setUnits(const DisplayUnits* units)
{
    if (m_units)
        disconnect(m_units, nullptr, this, nullptr);
    m_units = units;
    if (m_units)
        connect(m_units, &DisplayUnits::changed, this, [this] {
            refresh();
            if (m_result)
                showResult();
        });
}

void FitDialog::refresh()
{
    if (!m_units && parentWidget())
        if (const auto* units = parentWidget()->findChild<DisplayUnits*>(QString(), Qt::FindDirectChildrenOnly))
            setUnits(units);
    m_measurement = m_measurementSource();
    m_start = m_scenarioSource();
    m_fitUnits = hs::fitUnits(m_start, m_units && m_units->physical());
    if (m_units) {
        m_fitUnits.base = m_units->base();
        m_fitUnits.scales = m_units->scales();
    }
    if (!m_measurement) {
        m_source->setText(tr("No measurement: import one first (File > Import measurement...), a CSV with t and any of "
                             "y, v, p1, p2, units in brackets such as t[s], y[mm], p1[bar]."));
    } else {
        QStringList signalsFound;
        for (std::size_t k = 0; k < hs::measuredCount; ++k)
            if (m_measurement->has(static_cast<hs::Measured>(k)))
                signalsFound << qs(hs::measuredKey(hs::Measured(k)));
        const double tf = m_fitUnits.physical ? m_fitUnits.scales.tc : 1.0;
        m_source->setText(
            tr("Measurement %1: %2 rows of %3, t = %4 .. %5 %6. The start is the current scenario; each run "
               "goes from t = 0 to the last measured time.")
                .arg(QString::fromStdString(m_measurement->source))
                .arg(m_measurement->size())
                .arg(signalsFound.join(QStringLiteral(", ")), number(m_measurement->t.front() * tf),
                     number(m_measurement->t.back() * tf),
                     m_fitUnits.physical ? QStringLiteral("s") : QStringLiteral("T_c")));
    }
    for (std::size_t k = 0; k < hs::measuredCount; ++k) {
        const bool has = m_measurement && m_measurement->has(static_cast<hs::Measured>(k));
        m_match[k]->setEnabled(has);
        m_match[k]->setChecked(has);
        m_weight[k]->setEnabled(has);
    }
    const std::vector<const hs::ParamSpec*> specs = fittableParameters();
    // The starts and the default bounds (start / 10 to start x 10, clipped) in the units shown; an
    // edited bound differs from the text kept in its item's data and is then given to the fit.
    for (int row = 0; row < m_parameters->rowCount(); ++row) {
        const hs::ParamSpec& spec = *specs[static_cast<std::size_t>(row)];
        const double u = hs::getValue(m_start.parameters, spec), f = m_fitUnits.factor(spec);
        const hs::FitBounds b = hs::defaultFitBounds(spec, u);
        m_parameters->item(row, 1)->setText(number(u * f));
        for (const auto& [column, value] : {std::pair{2, b.lo}, std::pair{3, b.hi}}) {
            QTableWidgetItem* item = m_parameters->item(row, column);
            item->setText(number(value * f));
            item->setData(Qt::UserRole, item->text());
        }
        m_parameters->item(row, 4)->setText(qs(m_fitUnits.unit(spec)));
    }
    m_run->setEnabled(m_measurement != nullptr && !running());
}

std::optional<hs::FitProblem> FitDialog::problem(QString& error) const
{
    if (!m_measurement) {
        error = tr("No measurement to fit: import one first (File > Import measurement...).");
        return std::nullopt;
    }
    hs::FitProblem problem;
    problem.start = m_start;
    problem.measurement = *m_measurement;
    const std::vector<const hs::ParamSpec*> specs = fittableParameters();
    for (int row = 0; row < m_parameters->rowCount(); ++row) {
        if (m_parameters->item(row, 0)->checkState() != Qt::Checked)
            continue;
        const hs::ParamSpec& spec = *specs[static_cast<std::size_t>(row)];
        problem.keys.emplace_back(spec.key);
        bool okLo = false, okHi = false;
        const double lo = m_parameters->item(row, 2)->text().toDouble(&okLo);
        const double hi = m_parameters->item(row, 3)->text().toDouble(&okHi);
        if (!okLo || !okHi) {
            error = tr("%1: the bounds must be numbers, got \"%2\" and \"%3\"")
                        .arg(qs(spec.key), m_parameters->item(row, 2)->text(), m_parameters->item(row, 3)->text());
            return std::nullopt;
        }
        const auto edited = [&](int column) {
            return m_parameters->item(row, column)->text() !=
                   m_parameters->item(row, column)->data(Qt::UserRole).toString();
        };
        if (!edited(2) && !edited(3))
            continue; // the default bounds
        hs::FitBounds nondimensional;
        if (const std::string e = hs::boundsFromUnits(spec, hs::FitBounds{lo, hi}, m_fitUnits, nondimensional);
            !e.empty()) {
            error = QString::fromStdString(e);
            return std::nullopt;
        }
        problem.bounds.push_back({std::string(spec.key), nondimensional});
    }
    for (std::size_t k = 0; k < hs::measuredCount; ++k) {
        if (!m_match[k]->isEnabled())
            continue;
        if (!m_match[k]->isChecked()) {
            problem.weights[k] = 0.0;
            continue;
        }
        const QString text = m_weight[k]->text().trimmed();
        if (text.isEmpty())
            continue;
        bool ok = false;
        const double w = text.toDouble(&ok);
        if (!ok || !(w > 0)) {
            error = tr("weight of %1: \"%2\" is not a number > 0 (leave it empty for 1 / range)")
                        .arg(qs(hs::measuredKey(hs::Measured(k))), text);
            return std::nullopt;
        }
        problem.weights[k] = w;
    }
    problem.options.global = *hs::findFitGlobal(m_global->currentText().toStdString());
    problem.options.local = *hs::findFitLocal(m_local->currentText().toStdString());
    problem.options.maxEvaluations = m_evaluations->value();
    problem.options.maxSeconds = m_seconds->value();
    if (const std::string e = hs::checkFitProblem(problem); !e.empty()) {
        error = QString::fromStdString(e);
        return std::nullopt;
    }
    return problem;
}

void FitDialog::run()
{
    if (running())
        return;
    refresh();
    QString error;
    std::optional<hs::FitProblem> p = problem(error);
    if (!p) {
        m_message->setText(error);
        m_tabs->setCurrentIndex(1); // where the message is
        return;
    }
    m_restart.clear(); // of the last fit's profiles
    startFit(std::move(*p));
}

void FitDialog::startFit(hs::FitProblem fit)
{
    const std::optional<hs::FitProblem> p(std::move(fit));
    m_result.reset();
    m_applyButton->setEnabled(false);
    m_message->setText(tr("Fitting %1 ...").arg(QString::fromStdString([&] {
        std::string keys;
        for (const auto& k : p->keys)
            keys += (keys.empty() ? "" : ", ") + k;
        return keys;
    }())));
    m_problem = *p;
    m_profiling = false;
    showRunning(p->options.maxEvaluations);
    struct Fitted {
        hs::FitResult result;
        std::vector<hs::Sample> startRun;
    };
    m_job.start(
        [this, problem = std::move(*p)](const BackgroundJob::Control& job) {
            // As the progress bar's first tick; then the fit's own reports, every 100 ms at most.
            job.progress(0, 0, [this] { showProgress(0, 0); });
            // The start's run over the record, for the plots (dashed), then the fit.
            hs::Scenario start = problem.start;
            start.duration = problem.measurement.t.back();
            start.cycles = 0;
            start.family = {};
            hs::RunOptions options;
            options.cancel = job.cancelFlag();
            if (start.parameters.input == hs::InputKind::Measured)
                options.command = problem.measurement.command;
            Fitted fitted;
            fitted.startRun = hs::runScenario(start, options).samples;
            fitted.result = hs::fitToMeasurement(problem, [this, &job](int evaluations, double best) {
                job.progress(0, 0, [this, evaluations, best] { showProgress(evaluations, best); });
                return !job.cancelled();
            });
            return fitted;
        },
        [this](JobOutcome<Fitted> outcome) {
            if (!outcome.ok()) {
                outcome.value.emplace();
                outcome.value->result.error = stdString(outcome.error);
            }
            m_startRun = std::move(outcome.value->startRun);
            finish(std::move(outcome.value->result));
        });
}

void FitDialog::showRunning(int maximum)
{
    m_progress->setRange(0, maximum);
    m_progress->setValue(0);
    m_run->setEnabled(false);
    m_profileButton->setEnabled(false);
    m_reportButton->setEnabled(false);
    m_fitAgain->setEnabled(false);
    m_cancel->setEnabled(true);
}

void FitDialog::cancel()
{
    m_job.cancel();
    m_status->setText(tr("Cancelling: the best point so far is kept ..."));
}

void FitDialog::finish(hs::FitResult result)
{
    m_run->setEnabled(true);
    m_cancel->setEnabled(false);
    m_result = std::move(result);
    m_progress->setValue(m_progress->maximum());
    m_status->setText(tr("%1 evaluations in all (the Jacobian's included)").arg(m_result->evaluations));
    showResult();
    emit finished(m_result->ok() && !m_result->cancelled);
}

void FitDialog::showResult()
{
    const hs::FitResult& r = *m_result;
    if (!r.ok()) {
        m_message->setText(QString::fromStdString(r.error));
        m_tabs->setCurrentIndex(1);
        return;
    }
    // In the units shown (physical: N, kg, mm, ...), each named in the first column.
    const std::vector<hs::FitParameter> inUnits = hs::parametersInUnits(r, m_fitUnits);
    m_results->setRowCount(static_cast<int>(inUnits.size()));
    for (int row = 0; row < static_cast<int>(inUnits.size()); ++row) {
        const hs::FitParameter& fp = inUnits[static_cast<std::size_t>(row)];
        const hs::ParamSpec* spec = hs::findParameter(fp.key);
        const QString unit = spec ? qs(m_fitUnits.unit(*spec)) : QString();
        const QStringList cells{
            QStringLiteral("%1  %2 [%3]").arg(qs(fp.key), spec ? qs(spec->symbol) : QString(), unit),
            number(fp.value),
            tr("%1 (corr. %2)").arg(number(fp.stdError), number(fp.stdErrorCorrected)),
            !fp.profile.done ? QString()
                             : QStringLiteral("[%1, %2]")
                                   .arg(fp.profile.lowerUnbounded ? tr("unbounded") : number(fp.profile.lower),
                                        fp.profile.upperUnbounded ? tr("unbounded") : number(fp.profile.upper)),
            number(fp.initial),
            QStringLiteral("[%1, %2]%3")
                .arg(number(fp.bounds.lo), number(fp.bounds.hi), fp.logScale ? tr(" log") : QString()),
            fp.atBound ? tr("on a bound") : QString()};
        for (int c = 0; c < cells.size(); ++c)
            m_results->setItem(row, c, new QTableWidgetItem(cells[c]));
    }
    const int n = static_cast<int>(r.correlation.size());
    m_correlation->setRowCount(n);
    m_correlation->setColumnCount(n);
    QStringList names;
    for (const hs::FitParameter& fp : r.parameters)
        names << qs(fp.key);
    m_correlation->setHorizontalHeaderLabels(names);
    m_correlation->setVerticalHeaderLabels(names);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double c = r.correlation[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
            auto* item = new QTableWidgetItem(number(c));
            if (i != j && std::abs(c) > hs::kIdentifiableCorrelation)
                item->setBackground(QColor(255, 220, 200));
            m_correlation->setItem(i, j, item);
        }
    QStringList lines;
    lines << tr("Cost %1 -> %2 in %3 evaluations (%4 global), %5 s; %6%7.")
                 .arg(number(r.initialCost), number(r.cost))
                 .arg(r.evaluations)
                 .arg(r.globalEvaluations)
                 .arg(QString::number(r.seconds, 'f', 1), QString::fromStdString(r.message),
                      r.cancelled   ? tr(" (cancelled: the best point so far)")
                      : r.converged ? tr(", converged")
                                    : tr(", not converged"));
    for (std::size_t k = 0; k < hs::measuredCount; ++k) {
        const hs::SignalComparison& c = r.comparison.channels[k];
        if (!c.present || c.points == 0)
            continue;
        // The RMS in the units shown (mm, bar, ... with Physical units).
        const hs::SignalSpec* spec = hs::findSignal(hs::measuredKey(static_cast<hs::Measured>(k)));
        const hs::PhysicalDim dim = spec ? spec->dim : hs::PhysicalDim::None;
        const QString unit = m_fitUnits.physical && dim != hs::PhysicalDim::None
                                 ? QLatin1Char(' ') + qs(hs::physicalUnit(dim))
                                 : QString();
        lines << tr("%1: RMS %2%3, R^2 %4 over %5 points")
                     .arg(qs(hs::measuredKey(hs::Measured(k))),
                          number(c.rms * (m_fitUnits.physical ? m_fitUnits.scales.factor(dim) : 1.0)), unit,
                          number(c.r2))
                     .arg(c.points);
    }
    m_warnings->clear();
    for (const hs::FitWarning& w : r.warnings) {
        lines << tr("Warning (%1): %2").arg(QString::fromStdString(w.kind), QString::fromStdString(w.message));
        auto* item = new QListWidgetItem(
            QStringLiteral("%1: %2").arg(QString::fromStdString(w.kind), QString::fromStdString(w.message)),
            m_warnings);
        item->setBackground(QColor(255, 236, 210));
    }
    if (r.warnings.empty())
        new QListWidgetItem(tr("No warnings: the residuals are at the record's noise level and uncorrelated."),
                            m_warnings);
    m_tabs->setTabText(3, r.warnings.empty() ? tr("Warnings") : tr("Warnings (%1)").arg(r.warnings.size()));
    m_message->setText(lines.join(QLatin1Char('\n')));
    showPlots();
    m_applyButton->setEnabled(!r.parameters.empty());
    m_profileButton->setEnabled(!r.parameters.empty() && !r.run.empty() && !running());
    m_fitAgain->setEnabled(!m_restart.empty() && !running());
    m_reportButton->setEnabled(!running());
}

bool FitDialog::applyResult()
{
    if (!m_result || !m_result->ok() || m_result->parameters.empty())
        return false;
    QStringList keys;
    for (const hs::FitParameter& fp : m_result->parameters)
        keys << qs(fp.key);
    const bool ok = m_apply(m_result->fitted.parameters, tr("fit: %1").arg(keys.join(QStringLiteral(", "))));
    if (!ok)
        m_message->setText(m_message->text() + tr("\nThe fitted values were refused (see the status bar)."));
    return ok;
}

} // namespace hsui
