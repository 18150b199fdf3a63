// The CSV export behind its progress dialog (see csvexportprogress.hpp).
#include "io/csvexportprogress.hpp"

#include "io/csvexport.hpp"
#include "sim/simcontroller.hpp"
#include "units/displayunits.hpp"

#include <QLocale>
#include <QProgressDialog>

namespace hsui {

CsvExport* prepareCsvExport(SimController& controller, const QString& path, QWidget& window, QString& note)
{
    // The history at this moment is what the file will hold (copied on the writing thread).
    note.clear();
    if (!controller.historyReproducible())
        note = QObject::tr(
                   ". Note: parameters changed during the recording (last at t = %1) or its start was dropped by "
                   "the history cap; the scenario holds the current parameters, so the CLI reproduces this CSV only "
                   "after a Reset.")
                   .arg(formatDisplay(controller.lastParameterChangeTime()));
    const std::size_t count = controller.history().size();
    const hs::Scenario scenario = controller.recordedScenario();
    auto* job = new CsvExport(
        path,
        [c = &controller, g = controller.generation(), until = scenario.duration] { return c->copyHistory(g, until); },
        scenario, &window);

    auto* progress = new QProgressDialog(
        QObject::tr("Writing %1 samples to %2 ...").arg(QLocale().toString(static_cast<qulonglong>(count)), path),
        QObject::tr("Cancel"), 0, 1000, &window);
    progress->setWindowTitle(QObject::tr("Export CSV"));
    progress->setWindowModality(Qt::WindowModal);
    progress->setMinimumDuration(400);
    progress->setAutoClose(false);
    progress->setAutoReset(false);
    progress->setValue(0);
    QObject::connect(job, &CsvExport::progress, progress, &QProgressDialog::setValue);
    QObject::connect(progress, &QProgressDialog::canceled, job, &CsvExport::cancel);
    QObject::connect(job, &CsvExport::finished, progress, &QObject::deleteLater);
    return job;
}

} // namespace hsui
