// The lab report of a lesson (File > Export lesson report): for every step its title and text, the
// student's prediction beside the answer, the explanation, each check with the measured value and
// whether it held, where the cursor was put, and a figure of the step's run (render/figurerenderer's four
// panels v, y, p1, p2). Steps not run yet are listed as such.
//
//   HTML  one self-contained file: the figures are embedded as base64 PNG (data: URLs)
//   PDF   the same document laid out by QTextDocument and printed on a QPdfWriter (Qt Gui)
// Both are rendered to bytes first and then written through hs::AtomicFile, so a failed write
// leaves no short file and an existing report as it was.
#pragma once

#include "io/exporter.hpp"

#include "signals.hpp"

#include <QByteArray>
#include <QString>

#include <atomic>
#include <vector>

namespace hsui {

class LessonSession;

enum class ReportFormat { Html, Pdf };

// What a report needs, taken on the GUI thread in well under a millisecond (the text, and a copy of
// each run step's samples), so that the figures, the PNG encoding, the PDF layout and the write can
// run on another thread while the session goes on.
struct ReportSnapshot {
    struct StepFigure {
        QString title, label;
        std::vector<hs::Sample> samples;
    };
    QString title;
    QString html; // with a placeholder where each figure goes
    std::vector<StepFigure> figures;
};
ReportSnapshot reportSnapshot(const LessonSession& session);
// Any thread. Empty when `cancel` was set.
QByteArray renderReport(const ReportSnapshot& snapshot, ReportFormat format, const std::atomic<bool>* cancel = nullptr);
// Render and write atomically (any thread); a set `cancel` writes nothing.
ExportResult writeReport(const ReportSnapshot& snapshot, const QString& path, ReportFormat format,
                         const std::atomic<bool>* cancel = nullptr);

// The report as self-contained HTML, and as PDF bytes (QTextDocument printed on a QPdfWriter).
QString lessonReportHtml(const LessonSession& session);
QByteArray lessonReportPdf(const LessonSession& session);
// Render and write atomically; the message names the file (and what went wrong).
ExportResult exportLessonReport(const LessonSession& session, const QString& path, ReportFormat format);
// The format a path asks for: .pdf gives PDF, anything else HTML.
ReportFormat reportFormatFor(const QString& path);

} // namespace hsui
