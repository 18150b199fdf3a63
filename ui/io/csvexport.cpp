// The CSV export on its own thread (see csvexport.hpp).
#include "io/csvexport.hpp"

namespace hsui {

CsvExport::CsvExport(QString csvPath, Source source, hs::Scenario scenario, QObject* parent)
    : QObject(parent), m_path(std::move(csvPath)), m_source(std::move(source)), m_scenario(std::move(scenario))
{
}

void CsvExport::start()
{
    if (m_started)
        return;
    m_started = true;
    // The work reads only members that the GUI thread leaves alone; its calls back are dropped if
    // this is deleted first.
    m_job.start(
        [this](const BackgroundJob::Control& job) {
            const std::optional<std::vector<hs::Sample>> samples = m_source();
            if (!samples)
                return ExportResult{
                    false,
                    QStringLiteral("The run was reset before its history was copied; %1 was not written.").arg(m_path)};
            return exportCsv(m_path, *samples, m_scenario, [this, &job](std::size_t done, std::size_t total) {
                job.progress(done, total,
                             [this, permille = BackgroundJob::permille(done, total)] { emit progress(permille); });
                return !job.cancelled();
            });
        },
        [this](const JobOutcome<ExportResult>& outcome) { emit finished(exportOutcome(outcome)); });
}

} // namespace hsui
