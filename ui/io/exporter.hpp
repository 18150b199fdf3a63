// Export of the recorded run and of the plots. Every file is written through hs::AtomicFile (a
// CSV and its scenario as one hs::FileSet), so a failure (a folder that cannot be written, a full
// disk) leaves any existing file as it was and comes back as a message; nothing throws out of here.
//
//   CSV       hs::writeCsv, so the columns and number format are exactly the CLI's
//   scenario  hs::serializeScenario beside the CSV (<name>.json): `hydroservo-cli --scenario`
//             with the same duration reproduces the CSV
//   PNG, SVG  a rendering of a widget (the plot panel), SVG through QSvgGenerator
#pragma once

#include "atomic_file.hpp"
#include "csv.hpp"
#include "scenario.hpp"
#include "signals.hpp"
#include "sim/backgroundjob.hpp"

#include <QByteArray>
#include <QString>

#include <span>

class QWidget;

namespace hsui {

struct ExportResult {
    bool ok = false;
    QString message;        // what was written, or why nothing was
    bool cancelled = false; // stopped by the user: nothing was written, any old file is unchanged
};

// An export run on a BackgroundJob: its result, or the exception that ended it as the message.
inline ExportResult exportOutcome(const JobOutcome<ExportResult>& outcome)
{
    return outcome.ok() ? *outcome.value : ExportResult{false, outcome.error};
}

// The scenario file that goes beside a CSV file: same folder and base name, suffix .json.
QString scenarioPathFor(const QString& csvPath);

// The CSV and its scenario added to a set of files (for a family export); empty or the message.
// progress: called between rows (hs::writeCsv); false stops the export, which then writes nothing.
std::string writeRunFiles(hs::FileSet& files, const QString& csvPath, std::span<const hs::Sample> samples,
                          const hs::Scenario& scenario, const hs::CsvProgress& progress = {});
ExportResult exportCsv(const QString& csvPath, std::span<const hs::Sample> samples, const hs::Scenario& scenario,
                       const hs::CsvProgress& progress = {});
// Bytes produced by Qt (an encoded image, an SVG, a report) written atomically.
ExportResult writeBytes(const QString& path, const QByteArray& bytes);
// A widget whose property screenOnlyProperty is true (a hint on the mouse) is left out of the
// images. A PNG has at least twice the widget's pixels (crisp on a slide or a HiDPI screen).
inline constexpr char screenOnlyProperty[] = "hs_screenOnly";

// True while a widget is being rendered into a file (exportPng, exportSvg, the --screenshot of
// the GUI): a view that reuses an image of itself on screen paints the ordinary way then, at the
// file's resolution and, for SVG, as vectors.
bool renderingToFile();
inline constexpr double minimumPngScale = 2.0;
ExportResult exportPng(const QString& path, QWidget& widget, double minimumScale = minimumPngScale);
ExportResult exportSvg(const QString& path, QWidget& widget);

} // namespace hsui
