// The lab report of a lesson (see lessonreport.hpp).
#include "lesson/lessonreport.hpp"

#include "lesson/lessonsession.hpp"
#include "lesson/lessontext.hpp"
#include "qtext.hpp"
#include "render/figurerenderer.hpp"

#include <QBuffer>
#include <QCoreApplication>
#include <QDateTime>
#include <QFileInfo>
#include <QImage>
#include <QPageLayout>
#include <QPageSize>
#include <QPdfWriter>
#include <QTextDocument>
#include <QUrl>

#include <atomic>
#include <functional>

namespace hsui {

namespace {

QString tr(const char* text)
{
    return QCoreApplication::translate("LessonReport", text);
}

constexpr QSize figureSize{1000, 700};
// The figure's size in the document (CSS pixels), in the same ratio.
constexpr QSize figureShown{540, 378};

QString esc(const std::string& text)
{
    return qs(text).toHtmlEscaped();
}

// Where figure n goes in the document, until it is drawn.
QString figureToken(std::size_t n)
{
    return QStringLiteral("hydroservo-figure-%1").arg(n);
}

// A step's run as the four panels v, y, p1, p2.
QImage drawFigure(const ReportSnapshot::StepFigure& f)
{
    Figure figure;
    figure.title = f.title;
    figure.curves.push_back({f.label, f.samples});
    return renderFigure(figure, figureSize);
}

} // namespace

// The document with a placeholder for each figure, and the runs to draw them from.
ReportSnapshot reportSnapshot(const LessonSession& session)
{
    ReportSnapshot snapshot;
    snapshot.title = qs(session.lesson().title);
    const hs::Lesson& lesson = session.lesson();
    QString html = QStringLiteral("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>%1</title>"
                                  "<style>body{font-family:sans-serif;max-width:60em;margin:auto}"
                                  ".held{color:#1a7f37}.failed{color:#c62828}img{max-width:100%;height:auto}</style></head><body>\n")
                       .arg(esc(lesson.title));
    html += QStringLiteral("<h1>%1</h1>\n").arg(esc(lesson.title));
    html += QStringLiteral("<p>%1</p>\n").arg(esc(lesson.summary));
    const auto field = [](const QString& value) {
        return value.trimmed().isEmpty() ? QStringLiteral("____________________") : value.toHtmlEscaped();
    };
    html += QStringLiteral("<p><b>%1</b> %2 &nbsp;&nbsp; <b>%3</b> %4</p>\n")
                .arg(tr("Student:"), field(session.studentName()), tr("Date:"), field(session.studentDate()));
    html += QStringLiteral("<p><i>%1</i></p>\n")
                .arg(tr("Lab report of the lesson %1, HydroServo %2, %3. Values are nondimensional, as the simulation computes them.")
                         .arg(session.name().toHtmlEscaped(), QCoreApplication::applicationVersion(),
                              QDateTime::currentDateTime().toString(Qt::ISODate)));
    for (std::size_t i = 0; i < lesson.steps.size(); ++i) {
        const hs::LessonStep& step = lesson.steps[i];
        // In the PDF every step after the first starts a page, so that a figure never leaves the
        // rest of a page blank by not fitting under the step before.
        html += QStringLiteral("<h2%1>%2</h2>\n")
                    .arg(i > 0 ? QStringLiteral(" style=\"page-break-before: always\"") : QString(),
                         tr("Step %1: %2").arg(i + 1).arg(esc(step.title)));
        html += QStringLiteral("<p>%1</p>\n").arg(esc(step.text));
        // The figure right under the step's text, near the top of its page, where it fits; the
        // words after it flow on (no half page left blank by a figure pushed to the next one).
        if (session.verification(i) && !session.samples(i).empty()) {
            // The figure is drawn later, off the GUI thread: a placeholder and a copy of the run.
            // Width and height both given, in the figure's own ratio: no stretching in either format.
            html += QStringLiteral("<p><img src=\"%1\" width=\"%2\" height=\"%3\" alt=\"%4\"></p>\n")
                        .arg(figureToken(snapshot.figures.size()))
                        .arg(figureShown.width())
                        .arg(figureShown.height())
                        .arg(tr("the run of step %1: v, y, p1 and p2 over t").arg(i + 1));
            snapshot.figures.push_back({tr("Step %1: %2").arg(i + 1).arg(qs(step.title)), qs(step.title), session.samples(i)});
        }

        const hs::StepVerification* v = session.verification(i);
        if (step.predict) {
            html += QStringLiteral("<p><b>%1</b> %2</p>\n").arg(tr("Prediction:"), esc(step.predict->question));
            // The choices as the Lesson tab shows them, and after the run what the lesson says of each.
            html += QStringLiteral("<ul>\n");
            for (const std::size_t c : hs::choiceOrder(lesson, i)) {
                const bool mine = session.prediction(i) == static_cast<int>(c);
                html += QStringLiteral("<li>%1%2%3</li>\n")
                            .arg(mine ? QStringLiteral("<b>%1</b> ").arg(tr("[your choice]")) : QString(),
                                 esc(step.predict->choices[c].text),
                                 v ? QStringLiteral(" &mdash; <span class=\"%1\">%2</span>")
                                         .arg(static_cast<int>(c) == step.predict->answer ? QStringLiteral("held")
                                                                                         : QStringLiteral("failed"),
                                              choiceVerdict(*step.predict, c).toHtmlEscaped())
                                   : QString());
            }
            html += QStringLiteral("</ul>\n");
            html += QStringLiteral("<p>%1</p>\n")
                        .arg(v ? predictionLine(*step.predict, session.prediction(i), v->seekTime.has_value()).toHtmlEscaped()
                               : session.prediction(i) ? tr("You predicted: %1.").arg(esc(step.predict->choices.at(
                                                              static_cast<std::size_t>(*session.prediction(i))).text))
                                                       : tr("No prediction given."));
        }
        const QString own = session.explanation(i).trimmed();
        const QString ownHtml = QStringLiteral("<p><b>%1</b> %2</p>\n")
                                    .arg(tr("Your explanation:"),
                                         own.isEmpty() ? QStringLiteral("<i>%1</i>").arg(tr("none written"))
                                                       : own.toHtmlEscaped().replace(QLatin1Char('\n'), QStringLiteral("<br>")));
        if (!v) {
            html += QStringLiteral("<p><i>%1</i></p>\n").arg(tr("This step was not run."));
            html += ownHtml;
            continue;
        }
        if (!v->error.empty())
            html += QStringLiteral("<p class=\"failed\">%1</p>\n").arg(esc(v->error));
        if (!v->checks.empty()) {
            html += QStringLiteral("<p><b>%1</b></p>\n<ul>\n").arg(tr("Measured in the run:"));
            for (const hs::CheckOutcome& c : v->checks)
                html += QStringLiteral("<li class=\"%1\">%2</li>\n").arg(c.held ? QStringLiteral("held") : QStringLiteral("failed"),
                                                                       checkLine(c).toHtmlEscaped());
            html += QStringLiteral("</ul>\n");
        }
        if (const QString seek = seekLine(step, *v); !seek.isEmpty())
            html += QStringLiteral("<p>%1</p>\n").arg(seek.toHtmlEscaped());
        if (!step.explain.empty())
            html += QStringLiteral("<p><b>%1</b> %2</p>\n").arg(tr("Explanation:"), esc(step.explain));
        html += ownHtml;
    }
    html += QStringLiteral("</body></html>\n");
    snapshot.html = std::move(html);
    return snapshot;
}

QByteArray renderReport(const ReportSnapshot& snapshot, ReportFormat format, const std::atomic<bool>* cancel)
{
    const auto cancelled = [cancel] { return cancel && cancel->load(); };
    if (format == ReportFormat::Html) {
        QString html = snapshot.html;
        for (std::size_t n = 0; n < snapshot.figures.size(); ++n) {
            if (cancelled())
                return {};
            QByteArray png;
            QBuffer buffer(&png);
            buffer.open(QIODevice::WriteOnly);
            drawFigure(snapshot.figures[n]).save(&buffer, "PNG");
            html.replace(figureToken(n), QStringLiteral("data:image/png;base64,") + QString::fromLatin1(png.toBase64()));
        }
        return html.toUtf8();
    }
    QTextDocument document;
    for (std::size_t n = 0; n < snapshot.figures.size(); ++n) {
        if (cancelled())
            return {};
        document.addResource(QTextDocument::ImageResource, QUrl(figureToken(n)), drawFigure(snapshot.figures[n]));
    }
    document.setHtml(snapshot.html);
    QByteArray pdf;
    QBuffer buffer(&pdf);
    buffer.open(QIODevice::WriteOnly);
    {
        QPdfWriter writer(&buffer);
        writer.setTitle(snapshot.title);
        writer.setCreator(QStringLiteral("HydroServo"));
        writer.setPageLayout(QPageLayout(QPageSize(QPageSize::A4), QPageLayout::Portrait, QMarginsF(15, 15, 15, 15), QPageLayout::Millimeter));
        writer.setResolution(150);
        document.print(&writer);
    }
    return pdf;
}

QString lessonReportHtml(const LessonSession& session)
{
    return QString::fromUtf8(renderReport(reportSnapshot(session), ReportFormat::Html));
}

QByteArray lessonReportPdf(const LessonSession& session)
{
    return renderReport(reportSnapshot(session), ReportFormat::Pdf);
}

ReportFormat reportFormatFor(const QString& path)
{
    return path.endsWith(QStringLiteral(".pdf"), Qt::CaseInsensitive) ? ReportFormat::Pdf : ReportFormat::Html;
}

ExportResult exportLessonReport(const LessonSession& session, const QString& path, ReportFormat format)
{
    if (!session.isOpen())
        return {false, tr("No lesson is open: nothing to report.")};
    return writeReport(reportSnapshot(session), path, format);
}

ExportResult writeReport(const ReportSnapshot& snapshot, const QString& path, ReportFormat format, const std::atomic<bool>* cancel)
{
    const QByteArray bytes = renderReport(snapshot, format, cancel);
    if (cancel && cancel->load())
        return {false, tr("The report was not written (cancelled)."), true};
    if (bytes.isEmpty() || (format == ReportFormat::Pdf && !bytes.startsWith("%PDF")))
        return {false, tr("Could not render the report for %1.").arg(path)};
    ExportResult result = writeBytes(path, bytes);
    // The file as it lies on disk must hold every byte rendered.
    if (result.ok && QFileInfo(path).size() != bytes.size())
        return {false, tr("%1 was written short (%2 of %3 bytes).").arg(path).arg(QFileInfo(path).size()).arg(bytes.size())};
    return result;
}

} // namespace hsui
