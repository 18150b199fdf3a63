// The lessons in the main window: the session and its panel in the "Lesson" dock tab (shown when a
// lesson opens), the Help > Lessons menu (one entry per lesson found by hs::listLessons, and
// "Open lesson file..."), and File > Export lesson report (HTML or PDF). The main window only
// composes it; it reaches the simulation through the LessonHost.
#pragma once

#include "io/exporter.hpp"
#include "lesson/lessonsession.hpp"
#include "sim/backgroundjob.hpp"

#include <QObject>
#include <QString>

class QAction;
class QDockWidget;
class QMainWindow;
class QMenu;

namespace hsui {

class LessonPanel;

class LessonUi : public QObject {
    Q_OBJECT
public:
    // `makeRoom`: a dock in the same column that is hidden while a lesson is open (and shown again
    // after, if it was shown), so that the step and its results fit at 1280x720.
    LessonUi(SimController& controller, TimeCursor& cursor, LessonHost host, QMainWindow& window,
             QDockWidget* makeRoom = nullptr);

    LessonSession& session() const { return *m_session; }
    LessonPanel& panel() const { return *m_panel; }
    QDockWidget& dock() const { return *m_dock; }
    QAction* reportAction() const { return m_report; }
    // The Lesson tab in front, with room for its text (done when a lesson opens; again once the
    // window is shown, when it opened before that).
    void showPanel();
    // Help > Lessons, added to `help`.
    void addMenu(QMenu& help);

    // Open a lesson by name (a file stem of the lesson folders) or by file path, at its first step,
    // and show the panel. The reader's message (step, key, reason) when it cannot be read: the
    // lesson open before, if any, stays open.
    QString open(const QString& nameOrFile);
    // Export the report of the open lesson to `path` (.pdf: PDF, else HTML), on this thread (the
    // scripted --lesson-report, which quits after it).
    ExportResult exportReport(const QString& path);
    // The same as File > Export lesson report does it: the text and the runs taken here, the
    // figures, the layout and the write on a thread of their own, with a busy dialog and Cancel;
    // message() or failed() when it is done (reportFinished() in any case). False when one is
    // already being written or no lesson is open.
    bool exportReportInBackground(const QString& path);
    bool reportBusy() const { return m_reportJob.running(); }

signals:
    void failed(const QString& title, const QString& message);
    void message(const QString& text);
    void reportFinished(const hsui::ExportResult& result);

private:
    void openFromDialog();
    void exportFromDialog();

    QMainWindow& m_window;
    LessonSession* m_session = nullptr;
    LessonPanel* m_panel = nullptr;
    QDockWidget* m_dock = nullptr;
    QDockWidget* m_makeRoom = nullptr;
    bool m_roomWasShown = false;
    QAction* m_report = nullptr;
    void finishReport(const QString& path, const ExportResult& result);
    // A report being written is abandoned (nothing is written) by the job before this object goes.
    BackgroundJob m_reportJob;
};

} // namespace hsui
