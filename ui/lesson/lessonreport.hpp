// The lab report of a lesson (File > Export lesson report): for every step its title and text, the
// student's prediction beside the answer, the explanation, each check with the measured value and
// whether it held, where the cursor was put, and a figure of the step's run (ui/render's four
// panels v, y, p1, p2). Steps not run yet are listed as such.
//
//   HTML  one self-contained file: the figures are embedded as base64 PNG (data: URLs)
//   PDF   the same document laid out by QTextDocument and printed by QPrinter (PdfFormat)
// Both are rendered to bytes first and then written through hs::AtomicFile, so a failed write
// leaves no short file and an existing report as it was.
#pragma once

#include "io/exporter.hpp"

#include <QByteArray>
#include <QString>

namespace hsui {

class LessonSession;

enum class ReportFormat { Html, Pdf };

// The report as self-contained HTML, and as PDF bytes (QTextDocument printed on a QPdfWriter).
QString lessonReportHtml(const LessonSession& session);
QByteArray lessonReportPdf(const LessonSession& session);
// Render and write atomically; the message names the file (and what went wrong).
ExportResult exportLessonReport(const LessonSession& session, const QString& path, ReportFormat format);
// The format a path asks for: .pdf gives PDF, anything else HTML.
ReportFormat reportFormatFor(const QString& path);

} // namespace hsui
