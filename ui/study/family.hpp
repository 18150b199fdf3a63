// A family of runs as the GUI shows and exports it: the result of a sweep (hs::SweepResult) with a
// legend label per member ("mass = 2", "input = step"), the curves handed to the plots, and the
// exports: one CSV per member into a folder (hsui::exportCsv, so each CSV is the CLI's bytes and
// carries its scenario file beside it) with the sweep's summary.csv (hs::sweepSummaryCsv, the
// CLI's bytes), and the figure through the headless renderer (the one `hydroservo-cli figures`
// draws with), cut to the window the plots show, in the units they show, with the live run. Legend
// labels are the model's (study_io.hpp memberLegend: the panel's symbol, "M = 2"), file names too
// (memberFileName: the key, "mass=2.csv").
#pragma once

#include "io/exporter.hpp"
#include "plot/familyoverlay.hpp"
#include "figurerenderer.hpp"
#include "units/figureunits.hpp"
#include "study.hpp"

#include <QString>
#include <QStringList>

#include <vector>

namespace hsui {

class DisplayUnits;

struct Family {
    QString title;         // e.g. the preset's name, or "Sweep of mass"
    hs::Scenario base;     // the scenario the members vary
    hs::SweepResult sweep; // the runs, in the order of the values
    QString description;   // a preset's "what to look for"; empty for a custom sweep
    bool empty() const { return sweep.runs.empty(); }
};

// "symbol = value" for each run (memberLegend), nondimensional or in the display units.
QStringList familyLabels(const hs::SweepResult& sweep, const DisplayUnits* units = nullptr);
// What a custom sweep is: the parameter (symbol, key, meaning), its values and the base scenario,
// the values in the display units.
QString sweepDescription(const Family& family, const DisplayUnits& units);
// The curves of the runs that produced samples (spans into sweep).
std::vector<FamilyCurve> familyCurves(const hs::SweepResult& sweep);
// The CSV file name of a member: "<key>=<value>.csv", as `hydroservo-cli sweep` names it.
QString familyFileName(const hs::SweepResult& sweep, std::size_t run);

// One CSV (and its scenario file) per member and the sweep's summary.csv (the same bytes as
// `hydroservo-cli sweep` writes) into folder, all replaced together. progress: the rows written
// of all the members' (every hs::csvProgressRows rows); false stops the export, which then
// writes nothing (ExportResult::cancelled). Any thread (the study panel writes on one of its own).
ExportResult exportFamilyCsv(const QString& folder, const Family& family, const hs::CsvProgress& progress = {});
// The figure `hydroservo-cli figures` draws of a family: its window (figureWindow of the base),
// one curve per member under its symbol label, nondimensional, no live run.
Figure familyFigure(const Family& family);
// The four-panel figure with one curve per member and a legend, PNG or SVG by the suffix.
ExportResult exportFamilyFigure(const QString& path, const Figure& figure);
ExportResult exportFamilyFigure(const QString& path, const Family& family);

} // namespace hsui
