// The fit dialog's plots in the units shown, its profile intervals (on the fit's thread) and its
// report (fitreport.hpp): see fitdialog.hpp.
#include "study/fitdialog.hpp"
#include "study/fitreport.hpp"

#include "fit_profile.hpp"
#include "parameters.hpp"
#include "qtext.hpp"
#include "signals.hpp"
#include "units.hpp"

#include <QFileDialog>
#include <QLabel>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>

#include <cmath>

namespace hsui {

void FitDialog::showPlots()
{
    if (!m_result)
        return;
    const hs::FitResult& r = *m_result;
    const bool physical = m_fitUnits.physical;
    for (std::size_t k = 0; k < hs::measuredCount; ++k) {
        const auto signal = static_cast<hs::Measured>(k);
        const bool shown = m_measurement && m_measurement->has(signal);
        const bool residuals = shown && r.comparison.residual[k].size() == m_measurement->size();
        m_plots[k]->setVisible(shown);
        m_residualPlots[k]->setVisible(residuals);
        if (!shown)
            continue;
        const hs::SignalSpec* spec = hs::findSignal(hs::measuredKey(signal));
        const hs::PhysicalDim dim = spec ? spec->dim : hs::PhysicalDim::None;
        const double timeFactor = physical ? m_fitUnits.scales.tc : 1.0;
        const double valueFactor = physical ? m_fitUnits.scales.factor(dim) : 1.0;
        const QString timeUnit = physical ? QStringLiteral("s") : QStringLiteral("T_c");
        const QString valueUnit = physical ? qs(hs::physicalUnit(dim)) : QString();
        double noise = 0;
        for (const hs::SignalDiagnostics& d : r.diagnostics)
            if (d.signal == signal)
                noise = d.noise; // of the record's own values, as the residuals
        for (FitPlot* plot : {m_plots[k], m_residualPlots[k]})
            plot->setUnits(timeFactor, valueFactor, timeUnit, valueUnit);
        m_plots[k]->show(m_measurement.get(), signal, &m_result->run, &m_startRun);
        m_residualPlots[k]->show(m_measurement.get(), signal, nullptr, nullptr);
        m_residualPlots[k]->setResiduals(residuals ? &m_result->comparison.residual[k] : nullptr, noise);
    }
}

void FitDialog::runProfiles()
{
    if (running() || !m_result || !m_result->ok() || m_result->run.empty() || !m_problem)
        return;
    m_profiling = true;
    hs::ProfileOptions options;
    options.maxSeconds = m_problem->options.maxSeconds;
    const int most = 2 * static_cast<int>(m_result->parameters.size()) * (options.maxSteps + 2);
    showRunning(most);
    m_status->setText(tr("Profiles: each value held on a grid, the others fitted again ..."));
    using Profiled = std::pair<hs::FitResult, hs::ProfileOutcome>;
    m_job.start(
        [this, problem = *m_problem, result = *m_result, options](const BackgroundJob::Control& job) mutable {
            job.progress(0, 0, [this] { showProgress(0, 0); }); // as the fit's first tick
            const hs::ProfileOutcome outcome = hs::profileFit(problem, result, options, [this, &job](int done, int) {
                job.progress(0, 0, [this, done] { showProgress(done, 0); });
                return !job.cancelled();
            });
            return Profiled(std::move(result), outcome);
        },
        [this](JobOutcome<Profiled> outcome) {
            if (!outcome.ok()) { // then the result stays as it was
                outcome.value.emplace();
                outcome.value->second.error = stdString(outcome.error);
            }
            finishProfiles(std::move(outcome.value->first), outcome.value->second, outcome.cancelled);
        });
}

void FitDialog::finishProfiles(hs::FitResult result, const hs::ProfileOutcome& outcome, bool cancelPressed)
{
    m_profiling = false;
    m_run->setEnabled(true);
    m_cancel->setEnabled(false);
    m_progress->setValue(m_progress->maximum());
    // Cancel pressed before the result came back counts, even when the profiles had just finished.
    const bool cancelled = outcome.cancelled || cancelPressed;
    const bool ok = outcome.ok() && !cancelled;
    if (ok) {
        m_result = std::move(result); // else the result stays as it was, without intervals
        m_restart = outcome.lowestValues;
    }
    m_status->setText(
        !outcome.ok() ? tr("No profiles: %1").arg(qs(outcome.error))
        : cancelled
            ? tr("Profiles cancelled: the intervals are not shown")
            : tr("Profiles: %1 evaluations in %2 s%3")
                  .arg(outcome.evaluations)
                  .arg(QString::number(outcome.seconds, 'f', 1),
                       outcome.timedOut ? tr(" (the time limit ran out: some sides are incomplete)") : QString()));
    showResult();
    emit profilesFinished(ok);
}

void FitDialog::fitAgainFromProfiles()
{
    if (running() || !m_problem || !m_result || m_restart.size() != m_result->parameters.size())
        return;
    hs::FitProblem again = *m_problem;
    again.bounds.clear();
    for (std::size_t j = 0; j < m_restart.size(); ++j) {
        const hs::FitParameter& fp = m_result->parameters[j];
        hs::setValue(again.start.parameters, *hs::findParameter(fp.key), m_restart[j]);
        again.bounds.emplace_back(fp.key, fp.bounds); // as searched, not about the new start
    }
    again.options.global = hs::FitGlobal::None;
    if (again.options.local == hs::FitLocal::None)
        again.options.local = hs::FitLocal::Bobyqa;
    m_restart.clear();
    startFit(std::move(again));
}

QString FitDialog::exportReport(const QString& path)
{
    if (!m_result || !m_result->ok())
        return tr("no fit to report: run the fit first");
    FitReport report;
    report.title = tr("HydroServo fit report");
    report.measurement = m_source->text();
    report.result = &*m_result;
    report.units = m_fitUnits;
    // The plots as they are shown (their zoom included), at a size for a page.
    for (std::size_t k = 0; k < hs::measuredCount; ++k)
        for (FitPlot* plot : {m_plots[k], m_residualPlots[k]}) {
            if (plot->isHidden())
                continue;
            QImage image(QSize(900, plot->kind() == FitPlot::Kind::Overlay ? 280 : 160), QImage::Format_RGB32);
            image.fill(Qt::white);
            QPainter painter(&image);
            plot->paintTo(painter, QRectF(image.rect()));
            painter.end();
            const QString name = QString::fromStdString(std::string(hs::measuredKey(static_cast<hs::Measured>(k))));
            report.images.push_back({plot->kind() == FitPlot::Kind::Overlay ? tr("%1: measured and fitted").arg(name)
                                                                            : tr("%1: residuals").arg(name),
                                     image});
        }
    return writeFitReport(path, report);
}

void FitDialog::exportReportChosen()
{
    QString filter;
    QString path = QFileDialog::getSaveFileName(this, tr("Export fit report"), QStringLiteral("fit-report.html"),
                                                tr("HTML (*.html);;PDF (*.pdf)"), &filter);
    if (path.isEmpty())
        return;
    if (!path.endsWith(QLatin1String(".html"), Qt::CaseInsensitive) &&
        !path.endsWith(QLatin1String(".pdf"), Qt::CaseInsensitive))
        path += filter.contains(QLatin1String("pdf")) ? QStringLiteral(".pdf") : QStringLiteral(".html");
    const QString error = exportReport(path);
    m_status->setText(error.isEmpty() ? tr("Report written to %1").arg(path) : error);
}

} // namespace hsui
