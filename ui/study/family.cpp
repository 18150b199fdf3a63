// Labels, curves and exports of a family of runs (see family.hpp).
#include "study/family.hpp"

#include "figurerenderer.hpp"
#include "figurestyle.hpp"
#include "qtext.hpp"
#include "units/displayunits.hpp"
#include "study_io.hpp"

#include <QDir>
#include <QFile>

#include <algorithm>

namespace hsui {

QStringList familyLabels(const hs::SweepResult& sweep, const DisplayUnits* units)
{
    QStringList labels;
    const hs::ParamSpec* spec = hs::findParameter(sweep.key);
    for (const hs::SweepRun& run : sweep.runs) {
        if (!spec)
            labels << qs(sweep.key);
        else if (units)
            labels << qs(hs::memberLegend(*spec, run.value, units->factor(*spec), units->unit(*spec).toStdString()));
        else
            labels << qs(hs::memberLegend(*spec, run.value));
    }
    return labels;
}

QString sweepDescription(const Family& family, const DisplayUnits& units)
{
    const hs::ParamSpec* spec = hs::findParameter(family.sweep.key);
    if (!spec)
        return {};
    const QStringList labels = familyLabels(family.sweep, &units);
    QStringList values;
    for (const QString& label : labels)
        values << label.section(QStringLiteral(" = "), 1);
    const double duration = family.sweep.runs.empty() ? 0.0 : family.sweep.runs.front().duration;
    return QObject::tr("Custom sweep of %1 (%2: %3) over %4 = %5, every other parameter as in the base scenario "
                       "\"%6\"; each run lasts %7 %8. Compare the members in the plots: one curve and one stuck "
                       "lane per value.")
        .arg(qs(spec->symbol), qs(spec->key), qs(spec->description), qs(spec->symbol),
             values.join(QStringLiteral(", ")), qs(family.base.name), formatDisplay(duration * units.timeFactor()),
             units.timeUnit());
}

std::vector<FamilyCurve> familyCurves(const hs::SweepResult& sweep)
{
    const QStringList labels = familyLabels(sweep);
    std::vector<FamilyCurve> curves;
    for (std::size_t k = 0; k < sweep.runs.size(); ++k)
        if (!sweep.runs[k].samples.empty())
            curves.push_back({labels[static_cast<qsizetype>(k)], sweep.runs[k].samples});
    return curves;
}

QString familyFileName(const hs::SweepResult& sweep, std::size_t run)
{
    const hs::ParamSpec* spec = hs::findParameter(sweep.key);
    return spec ? qs(hs::memberFileName(*spec, sweep.runs.at(run).value)) : qs(sweep.key) + QStringLiteral(".csv");
}

ExportResult exportFamilyCsv(const QString& folder, const Family& family, const hs::CsvProgress& progress)
{
    if (family.empty())
        return {false, QStringLiteral("No family to export")};
    const QDir dir(folder);
    if (!dir.exists())
        return {false, QStringLiteral("%1: the folder does not exist").arg(QDir::toNativeSeparators(folder))};
    // The progress over all the members' rows.
    std::size_t total = 0, before = 0;
    for (const hs::SweepRun& run : family.sweep.runs)
        total += run.samples.size();
    bool stopped = false;
    const hs::CsvProgress overall = [&](std::size_t done, std::size_t) {
        stopped = progress && !progress(before + done, total);
        return !stopped;
    };
    // Each member with the scenario that reproduces it (the base with the swept value), all the
    // files replaced together.
    hs::FileSet files;
    for (std::size_t k = 0; k < family.sweep.runs.size(); ++k) {
        const hs::SweepRun& run = family.sweep.runs[k];
        hs::Scenario scenario = family.base;
        scenario.family = {};
        scenario.parameters = run.parameters;
        scenario.duration = run.duration;
        scenario.cycles = 0;
        scenario.outputStep = run.outputStep;
        if (std::string e = writeRunFiles(files, dir.filePath(familyFileName(family.sweep, k)), run.samples, scenario,
                                          progress ? overall : hs::CsvProgress());
            !e.empty()) {
            if (stopped)
                return {false,
                        QStringLiteral("Export cancelled; nothing was written to %1.")
                            .arg(QDir::toNativeSeparators(dir.absolutePath())),
                        true};
            return {false, qs(e)};
        }
        before += run.samples.size();
    }
    // The summary table, the same bytes as `hydroservo-cli sweep` writes for the same runs.
    hs::AtomicFile* summary = nullptr;
    if (std::string e =
            files.add(QFile::encodeName(dir.filePath(QStringLiteral("summary.csv"))).toStdString(), summary);
        !e.empty())
        return {false, qs(e)};
    summary->write(hs::sweepSummaryCsv(family.sweep));
    if (std::string e = files.commit(); !e.empty())
        return {false, qs(e)};
    return {true, QStringLiteral("Wrote %1 CSV files (and their scenarios) and summary.csv to %2")
                      .arg(family.sweep.runs.size())
                      .arg(QDir::toNativeSeparators(dir.absolutePath()))};
}

Figure familyFigure(const Family& family)
{
    Figure figure;
    figure.title = family.title;
    figure.subtitle = family.description;
    double end = 0;
    for (const FamilyCurve& c : familyCurves(family.sweep)) {
        figure.curves.push_back({c.label, c.samples});
        end = std::max(end, c.samples.back().t);
    }
    figure.window = figureWindow(family.base.parameters, 0.0, end);
    return figure;
}

ExportResult exportFamilyFigure(const QString& path, const Family& family)
{
    return exportFamilyFigure(path, familyFigure(family));
}

ExportResult exportFamilyFigure(const QString& path, const Figure& figure)
{
    if (figure.curves.empty())
        return {false, QStringLiteral("No family to export")};
    const FigureFormat format =
        path.endsWith(QStringLiteral(".svg"), Qt::CaseInsensitive) ? FigureFormat::Svg : FigureFormat::Png;
    const std::string error = saveFigure(figure, QSize(1600, 1000), format, path);
    if (!error.empty())
        return {false, qs(error)};
    return {true, QStringLiteral("Wrote %1").arg(QDir::toNativeSeparators(path))};
}

} // namespace hsui
