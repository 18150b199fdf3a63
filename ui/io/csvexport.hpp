// A CSV export (the run's CSV and its scenario, see exporter.hpp) written on a BackgroundJob
// (sim/backgroundjob.hpp), so that a long history (1,000,000 samples make about 200 MB of text) never blocks the GUI.
//
// The samples come from `source`, called on the writing thread: SimController::copyHistory, a
// copy of up to 92 MiB that took 0.5 s on the GUI thread of a loaded machine, so it is not done
// there. The history holds still only while it is copied; then the run goes on while the file
// is written from the copy. progress() reports the rows written in tenths
// of a percent, at most every hs::csvProgressRows rows; cancel() stops at the next such point, and
// a cancelled export leaves no file and no temporary behind and any existing target unchanged
// (the FileSet discards its temporaries). finished() comes exactly once, on the GUI thread.
#pragma once

#include "io/exporter.hpp"
#include "sim/backgroundjob.hpp"

#include <QObject>
#include <QString>

#include <functional>
#include <optional>
#include <vector>

namespace hsui {

class CsvExport : public QObject {
    Q_OBJECT
public:
    // The samples to write; nullopt when they are gone (the run was reset before the copy).
    using Source = std::function<std::optional<std::vector<hs::Sample>>()>;
    CsvExport(QString csvPath, Source source, hs::Scenario scenario, QObject* parent = nullptr);
    // Once: a second start() does nothing. Destroying a running export cancels it and waits for it.
    void start();
    void cancel() { m_job.cancel(); }
    const QString& path() const { return m_path; }

signals:
    void progress(int permille);
    void finished(const hsui::ExportResult& result);

private:
    QString m_path;
    Source m_source;
    hs::Scenario m_scenario;
    bool m_started = false;
    BackgroundJob m_job{ProgressRate{.perMille = true}}; // after what its work reads: it goes first
};

} // namespace hsui
