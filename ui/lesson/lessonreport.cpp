// The lab report of a lesson (see lessonreport.hpp).
#include "lesson/lessonreport.hpp"

#include "figurerenderer.hpp"
#include "lesson/lessonsession.hpp"
#include "lesson/lessontext.hpp"
#include "qtext.hpp"

#include <QBuffer>
#include <QCoreApplication>
#include <QDateTime>
#include <QFileInfo>
#include <QImage>
#include <QPageLayout>
#include <QPageSize>
#include <QPdfWriter>
#include <QAbstractTextDocumentLayout>
#include <QTextBlock>
#include <QTextCursor>
#include <QTextDocument>
#include <QUrl>

#include <atomic>
#include <cmath>
#include <functional>

// Qt Gui's default DPI (exported by Qt Gui, declared in its private qfont_p.h), which its rich
// text scales images by.
Q_GUI_EXPORT int qt_defaultDpiY();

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

// A step (from its heading to the next) that fits on one page but would be split over two starts a
// new page when less than half a page is left under the step before: no step split that need not
// be, and no more than half a page left blank for it. A longer step starts where it is.
void paginateSteps(QTextDocument& document, double pageHeight)
{
    QAbstractTextDocumentLayout* layout = document.documentLayout();
    std::vector<QTextBlock> headings;
    for (QTextBlock b = document.begin(); b.isValid(); b = b.next())
        if (b.blockFormat().headingLevel() == 2)
            headings.push_back(b);
    for (std::size_t k = 0; k < headings.size(); ++k) {
        const double top = layout->blockBoundingRect(headings[k]).top();
        const double end = k + 1 < headings.size() ? layout->blockBoundingRect(headings[k + 1]).top()
                                                   : layout->documentSize().height();
        const double onPage = std::fmod(top, pageHeight);
        const bool split = std::floor(top / pageHeight) != std::floor((end - 1) / pageHeight);
        if (onPage > 0 && split && end - top <= pageHeight && pageHeight - onPage < 0.5 * pageHeight) {
            QTextCursor cursor(headings[k]);
            QTextBlockFormat f = headings[k].blockFormat();
            f.setPageBreakPolicy(QTextFormat::PageBreak_AlwaysBefore);
            cursor.setBlockFormat(f);
        }
    }
}

} // namespace

// The document with a placeholder for each figure, and the runs to draw them from.
ReportSnapshot reportSnapshot(const LessonSession& session)
{
    ReportSnapshot snapshot;
    snapshot.title = qs(session.lesson().title);
    const hs::Lesson& lesson = session.lesson();
    QString html =
        QStringLiteral(
            "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>%1</title>"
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
                .arg(tr("Lab report of the lesson %1, HydroServo %2, %3. Values are nondimensional, as the simulation "
                        "computes them.")
                         .arg(session.name().toHtmlEscaped(), QCoreApplication::applicationVersion(),
                              QDateTime::currentDateTime().toString(Qt::ISODate)));
    for (std::size_t i = 0; i < lesson.steps.size(); ++i) {
        const hs::LessonStep& step = lesson.steps[i];
        html += QStringLiteral("<h2>%1</h2>\n").arg(tr("Step %1: %2").arg(i + 1).arg(esc(step.title)));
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
            snapshot.figures.push_back(
                {tr("Step %1: %2").arg(i + 1).arg(qs(step.title)), qs(step.title), session.samples(i)});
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
            html +=
                QStringLiteral("<p>%1</p>\n")
                    .arg(v ? predictionLine(*step.predict, session.prediction(i), v->seekTime.has_value())
                                 .toHtmlEscaped()
                         : session.prediction(i)
                             ? tr("You predicted: %1.")
                                   .arg(esc(
                                       step.predict->choices.at(static_cast<std::size_t>(*session.prediction(i))).text))
                             : tr("No prediction given."));
        }
        const QString own = session.explanation(i).trimmed();
        const QString ownHtml =
            QStringLiteral("<p><b>%1</b> %2</p>\n")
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
                html +=
                    QStringLiteral("<li class=\"%1\">%2</li>\n")
                        .arg(c.held ? QStringLiteral("held") : QStringLiteral("failed"), checkLine(c).toHtmlEscaped());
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
            html.replace(figureToken(n),
                         QStringLiteral("data:image/png;base64,") + QString::fromLatin1(png.toBase64()));
        }
        return html.toUtf8();
    }
    QByteArray pdf;
    QBuffer buffer(&pdf);
    buffer.open(QIODevice::WriteOnly);
    {
        QPdfWriter writer(&buffer);
        writer.setTitle(snapshot.title);
        writer.setCreator(QStringLiteral("HydroServo"));
        writer.setPageLayout(QPageLayout(QPageSize(QPageSize::A4), QPageLayout::Portrait, QMarginsF(15, 15, 15, 15),
                                         QPageLayout::Millimeter));
        writer.setResolution(150);
        // The document is laid out on the page itself (the writer's paint rectangle, in its pixels),
        // so that its pages are known before it prints.
        QTextDocument document;
        document.documentLayout()->setPaintDevice(&writer);
        const QSizeF page = writer.pageLayout().paintRectPixels(writer.resolution()).size();
        document.setPageSize(page);
        document.setDocumentMargin(0);
        for (std::size_t n = 0; n < snapshot.figures.size(); ++n) {
            if (cancelled())
                return {};
            document.addResource(QTextDocument::ImageResource, QUrl(figureToken(n)), drawFigure(snapshot.figures[n]));
        }
        // The figures across the text width, in their own ratio. Qt's rich text scales an image's
        // width and height by the device's DPI over its default DPI (QTextImageHandler): the sizes
        // are given in those default pixels.
        const double perDevicePixel = double(qt_defaultDpiY()) / writer.logicalDpiY();
        const int width = static_cast<int>(page.width() * 0.92 * perDevicePixel);
        QString html = snapshot.html;
        html.replace(QStringLiteral("width=\"%1\" height=\"%2\"").arg(figureShown.width()).arg(figureShown.height()),
                     QStringLiteral("width=\"%1\" height=\"%2\"")
                         .arg(width)
                         .arg(width * figureSize.height() / figureSize.width()));
        document.setHtml(html);
        paginateSteps(document, page.height());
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

ExportResult writeReport(const ReportSnapshot& snapshot, const QString& path, ReportFormat format,
                         const std::atomic<bool>* cancel)
{
    const QByteArray bytes = renderReport(snapshot, format, cancel);
    if (cancel && cancel->load())
        return {false, tr("The report was not written (cancelled)."), true};
    if (bytes.isEmpty() || (format == ReportFormat::Pdf && !bytes.startsWith("%PDF")))
        return {false, tr("Could not render the report for %1.").arg(path)};
    ExportResult result = writeBytes(path, bytes);
    // The file as it lies on disk must hold every byte rendered.
    if (result.ok && QFileInfo(path).size() != bytes.size())
        return {false,
                tr("%1 was written short (%2 of %3 bytes).").arg(path).arg(QFileInfo(path).size()).arg(bytes.size())};
    return result;
}

} // namespace hsui
