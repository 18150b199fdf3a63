// The fit report: see fitreport.hpp.
#include "study/fitreport.hpp"

#include "parameters.hpp"
#include "qtext.hpp"
#include "signals.hpp"

#include <QBuffer>
#include <QPageSize>
#include <QPdfWriter>
#include <QSaveFile>
#include <QTextDocument>
#include <QUrl>

#include <cmath>

namespace hsui {

namespace {

QString number(double v)
{
    return std::isfinite(v) ? QString::number(v, 'g', 6) : QStringLiteral("-");
}

QString esc(const std::string& s)
{
    return QString::fromStdString(s).toHtmlEscaped();
}

QString side(double v, bool unbounded, bool done)
{
    return !done ? QStringLiteral("-") : unbounded ? QObject::tr("unbounded") : number(v);
}

} // namespace

QString fitReportHtml(const FitReport& report, const std::function<QString(std::size_t)>& imageSource, int imageWidth)
{
    const hs::FitResult& r = *report.result;
    QString h;
    h += QStringLiteral(
             "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>%1</title>\n"
             "<style>body{font-family:sans-serif;font-size:10pt;margin:2em;} "
             "table{border-collapse:collapse;font-size:8pt;}"
             " td,th{border:1px solid #bbb;padding:2px 5px;text-align:right;white-space:nowrap;} th{background:#eef;}"
             " td.k{text-align:left;} td.m{text-align:left;white-space:normal;} .warn{background:#fff0dc;} "
             "h2{margin-top:1.2em;}</style></head><body>\n")
             .arg(report.title.toHtmlEscaped());
    h += QStringLiteral("<h1>%1</h1>\n<p>%2</p>\n")
             .arg(report.title.toHtmlEscaped(), report.measurement.toHtmlEscaped());
    h += QObject::tr("<p>Units: %1.</p>\n").arg(esc(report.units.name()));

    // The values.
    const std::vector<hs::FitParameter> shown = hs::parametersInUnits(r, report.units);
    const bool profiled = !shown.empty() && shown.front().profile.done;
    h += QObject::tr(
        "<h2>Fitted values</h2>\n<table><tr><th>parameter [unit]</th><th>value</th><th>std error</th>"
        "<th>corrected</th><th>profile lower</th><th>profile upper</th><th>start</th><th>bounds</th></tr>\n");
    for (const hs::FitParameter& p : shown) {
        const hs::ParamSpec* spec = hs::findParameter(p.key);
        h += QStringLiteral(
                 "<tr><td class=\"k\">%1 [%2]</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td><td>%8</td>"
                 "<td>[%9, %10]%11</td></tr>\n")
                 .arg(esc(p.key), spec ? esc(report.units.unit(*spec)) : QString(), number(p.value), number(p.stdError),
                      number(p.stdErrorCorrected), side(p.profile.lower, p.profile.lowerUnbounded, p.profile.done),
                      side(p.profile.upper, p.profile.upperUnbounded, p.profile.done), number(p.initial),
                      number(p.bounds.lo))
                 .arg(number(p.bounds.hi), p.atBound ? QObject::tr(" on a bound") : QString());
    }
    h += QStringLiteral("</table>\n");
    h += profiled ? QObject::tr("<p>Profile intervals at %1 %: each parameter held on a grid about its value while the "
                                "others were fitted again, up to a rise of the chi-square threshold %2 (1 degree of "
                                "freedom) with the residuals' AR(1) effective sample size.</p>\n")
                        .arg(QString::number(100 * shown.front().profile.level, 'g', 4),
                             number(shown.front().profile.threshold))
                  : QObject::tr("<p>No profile intervals (Profile intervals in the dialog computes them).</p>\n");

    // The search and the signals.
    h += QObject::tr("<h2>Search</h2>\n<p>Cost %1 (start %2), %3 evaluations, %4 s, %5: %6</p>\n")
             .arg(number(r.cost), number(r.initialCost))
             .arg(r.evaluations)
             .arg(QString::number(r.seconds, 'f', 2),
                  r.cancelled   ? QObject::tr("cancelled")
                  : r.converged ? QObject::tr("converged")
                                : QObject::tr("not converged"),
                  esc(r.message));
    h += QObject::tr("<table><tr><th>signal [unit]</th><th>points</th><th>RMS</th><th>R<sup>2</sup></th><th>noise</th>"
                     "<th>RMS / noise</th><th>lag-1</th></tr>\n");
    for (std::size_t k = 0; k < hs::measuredCount; ++k) {
        const hs::SignalComparison& c = r.comparison.channels[k];
        if (r.weights[k] <= 0 || !c.present)
            continue;
        const hs::SignalDiagnostics* d = nullptr;
        for (const hs::SignalDiagnostics& x : r.diagnostics)
            if (static_cast<std::size_t>(x.signal) == k)
                d = &x;
        // The RMS and the record's noise in the report's units (mm, mm/s, bar with physical ones).
        const std::string key(hs::measuredKey(static_cast<hs::Measured>(k)));
        const hs::SignalSpec* spec = hs::findSignal(key);
        const hs::PhysicalDim dim = spec ? spec->dim : hs::PhysicalDim::None;
        const double f = report.units.physical ? report.units.scales.factor(dim) : 1.0;
        const std::string unit = report.units.physical && dim != hs::PhysicalDim::None
                                     ? std::string(hs::physicalUnit(dim))
                                 : spec ? std::string(spec->unit)
                                        : std::string("-");
        h += QStringLiteral("<tr><td class=\"k\">%1 "
                            "[%8]</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td></tr>\n")
                 .arg(esc(key))
                 .arg(c.points)
                 .arg(number(c.rms * f), number(c.r2), d ? number(d->noise * f) : QStringLiteral("-"),
                      d ? number(d->ratio) : QStringLiteral("-"), d ? number(d->lag1) : QStringLiteral("-"), esc(unit));
    }
    h += QObject::tr("</table>\n<p>(RMS and noise in the units above; the fit compares them nondimensional, "
                     "weighted per signal.)</p>\n");

    // The warnings.
    h += QObject::tr("<h2>Warnings</h2>\n");
    if (r.warnings.empty())
        h += QObject::tr("<p>None: the residuals are at the record's noise level and uncorrelated.</p>\n");
    else {
        h += QStringLiteral("<table width=\"100%\">\n");
        for (const hs::FitWarning& w : r.warnings) {
            QStringList figures;
            for (const auto& [name, value] : w.figures)
                figures << QStringLiteral("%1 = %2").arg(esc(name), number(value));
            h += QStringLiteral(
                     "<tr class=\"warn\"><td class=\"k\">%1</td><td class=\"m\">%2</td><td class=\"m\">%3</td></tr>\n")
                     .arg(esc(w.kind), esc(w.message), figures.join(QStringLiteral(", ")));
        }
        h += QStringLiteral("</table>\n");
    }

    // The correlations.
    if (r.parameters.size() > 1) {
        h += QObject::tr("<h2>Correlations</h2>\n<table><tr><th></th>");
        for (const hs::FitParameter& p : r.parameters)
            h += QStringLiteral("<th>%1</th>").arg(esc(p.key));
        h += QStringLiteral("</tr>\n");
        for (std::size_t i = 0; i < r.parameters.size(); ++i) {
            h += QStringLiteral("<tr><td class=\"k\">%1</td>").arg(esc(r.parameters[i].key));
            for (double c : r.correlation[i])
                h += QStringLiteral("<td>%1</td>")
                         .arg(std::isfinite(c) ? QString::number(c, 'f', 3) : QStringLiteral("-"));
            h += QStringLiteral("</tr>\n");
        }
        h += QStringLiteral("</table>\n");
    }

    // The plots.
    if (!report.images.empty()) {
        h += QObject::tr("<h2>Plots</h2>\n");
        for (std::size_t i = 0; i < report.images.size(); ++i)
            h += QStringLiteral("<p><img src=\"%1\" width=\"%2\"><br>%3</p>\n")
                     .arg(imageSource(i))
                     .arg(imageWidth > 0 ? imageWidth : report.images[i].image.width())
                     .arg(report.images[i].caption.toHtmlEscaped());
    }
    h += QStringLiteral("</body></html>\n");
    return h;
}

QString writeFitReport(const QString& path, const FitReport& report)
{
    if (!report.result || !report.result->ok())
        return QObject::tr("no fit to report: run the fit first");
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return QObject::tr("cannot write %1: %2").arg(path, file.errorString());
    if (path.endsWith(QLatin1String(".pdf"), Qt::CaseInsensitive)) {
        QTextDocument doc;
        for (std::size_t i = 0; i < report.images.size(); ++i)
            doc.addResource(QTextDocument::ImageResource, QUrl(QStringLiteral("plot%1.png").arg(i)),
                            report.images[i].image);
        // The plots to the text width of A4 at 96 dpi (with the margins), drawn at a finer 900 px.
        doc.setHtml(fitReportHtml(
            report, [](std::size_t i) { return QStringLiteral("plot%1.png").arg(i); }, 620));
        QPdfWriter writer(&file);
        writer.setPageSize(QPageSize(QPageSize::A4));
        writer.setResolution(96);
        writer.setTitle(report.title);
        writer.setCreator(QStringLiteral("HydroServo"));
        doc.print(&writer);
    } else {
        const QString html = fitReportHtml(
            report,
            [&](std::size_t i) {
                QByteArray png;
                QBuffer buffer(&png);
                buffer.open(QIODevice::WriteOnly);
                report.images[i].image.save(&buffer, "PNG");
                return QStringLiteral("data:image/png;base64,") + QString::fromLatin1(png.toBase64());
            },
            0);
        file.write(html.toUtf8());
    }
    if (!file.commit())
        return QObject::tr("cannot write %1: %2").arg(path, file.errorString());
    return {};
}

} // namespace hsui
