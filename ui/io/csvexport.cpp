// The CSV export on its own thread (see csvexport.hpp).
#include "io/csvexport.hpp"

#include <QMetaObject>
#include <QThread>

namespace hsui {

CsvExport::CsvExport(QString csvPath, Source source, hs::Scenario scenario, QObject* parent)
    : QObject(parent), m_path(std::move(csvPath)), m_source(std::move(source)), m_scenario(std::move(scenario))
{
}

CsvExport::~CsvExport()
{
    if (m_thread) {
        cancel();
        m_thread->wait();
        delete m_thread;
    }
}

void CsvExport::start()
{
    if (m_thread)
        return;
    // The writing thread reads only members that the GUI thread leaves alone, and talks back through queued calls on this object (dropped if it is deleted first).
    m_thread = QThread::create([this] {
        int reported = -1;
        const auto onProgress = [this, &reported](std::size_t done, std::size_t total) {
            const int permille = total ? static_cast<int>(1000 * done / total) : 1000;
            if (permille != reported) {
                reported = permille;
                QMetaObject::invokeMethod(this, [this, permille] { emit progress(permille); }, Qt::QueuedConnection);
            }
            return !m_cancel.load();
        };
        const std::optional<std::vector<hs::Sample>> samples = m_source();
        const ExportResult result =
            samples ? exportCsv(m_path, *samples, m_scenario, onProgress)
                    : ExportResult{false, QStringLiteral("The run was reset before its history was copied; %1 was not written.").arg(m_path)};
        QMetaObject::invokeMethod(this, [this, result] { emit finished(result); }, Qt::QueuedConnection);
    });
    m_thread->setObjectName(QStringLiteral("csv export"));
    m_thread->start();
}

} // namespace hsui
