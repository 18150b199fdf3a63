// The lessons in the main window (see lessonui.hpp).
#include "lesson/lessonui.hpp"

#include "docknames.hpp"
#include "io/exportdialog.hpp"
#include "lesson/lessonpanel.hpp"
#include "lesson/lessonreport.hpp"
#include "presets.hpp"
#include "qtext.hpp"

#include <QAction>
#include <QCoreApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QMainWindow>
#include <QMenu>
#include <QProgressDialog>
#include <QTimer>

#include <algorithm>
#include <memory>
#include <utility>

namespace hsui {

namespace {
std::vector<std::filesystem::path> lessonFolders()
{
    return hs::lessonDirectories(QCoreApplication::applicationDirPath().toStdString());
}
} // namespace

LessonUi::LessonUi(SimController& controller, TimeCursor& cursor, LessonHost host, QMainWindow& window,
                   QDockWidget* makeRoom)
    : QObject(&window), m_window(window), m_makeRoom(makeRoom)
{
    const std::filesystem::path presets = hs::presetDirectory(QCoreApplication::applicationDirPath().toStdString());
    m_session = new LessonSession(controller, cursor, std::move(host), presets, this);
    m_panel = new LessonPanel(*m_session, &window);
    m_dock = new QDockWidget(tr("Lesson"), &window);
    m_dock->setObjectName(docks::lesson);
    m_dock->setWidget(m_panel);
    m_report = new QAction(tr("Export lesson &report..."), this);
    m_report->setToolTip(
        tr("Each step's text, your prediction, the measured result, the check and a figure (HTML or PDF)"));
    m_report->setEnabled(false);
    connect(m_report, &QAction::triggered, this, &LessonUi::exportFromDialog);
    connect(m_panel, &LessonPanel::startWanted, this, [this] {
        const std::vector<hs::LessonInfo> lessons = hs::listLessons(lessonFolders());
        if (lessons.empty())
            emit failed(tr("Lesson"),
                        tr("No lessons found (hydroservo-cli lesson --list shows where they are looked for)."));
        else
            open(qs(lessons.front().name));
    });
    connect(m_session, &LessonSession::opened, this, [this] {
        m_report->setEnabled(true);
        if (m_makeRoom && !m_roomWasShown) {
            m_roomWasShown = m_makeRoom->isVisibleTo(&m_window);
            m_makeRoom->hide();
        }
        showPanel();
    });
    connect(m_session, &LessonSession::closed, this, [this] {
        m_report->setEnabled(false);
        if (m_makeRoom && m_roomWasShown)
            m_makeRoom->show();
        m_roomWasShown = false;
        emit message(tr("Lesson closed: the simulation keeps its setup. Help > Lessons opens one again."));
    });
}

void LessonUi::addMenu(QMenu& help)
{
    // Listed when the menu opens, so that a lesson copied into the user folder shows up at once.
    QMenu* lessons = help.addMenu(tr("&Lessons"));
    lessons->setToolTipsVisible(true);
    connect(lessons, &QMenu::aboutToShow, this, [this, lessons] {
        lessons->clear();
        for (const hs::LessonInfo& info : hs::listLessons(lessonFolders())) {
            const QString name = qs(info.name);
            QAction* entry =
                lessons->addAction(info.title.empty() ? name : QStringLiteral("%1 - %2").arg(name, qs(info.title)),
                                   this, [this, name] { open(name); });
            entry->setToolTip(info.error.empty() ? QString::fromStdString(info.file.string()) : qs(info.error));
        }
        if (lessons->isEmpty())
            lessons->addAction(tr("(no lessons found)"))->setEnabled(false);
        lessons->addSeparator();
        lessons->addAction(tr("&Open lesson file..."), this, &LessonUi::openFromDialog);
    });
}

void LessonUi::showPanel()
{
    m_dock->show();
    m_dock->raise();
    // Room for the step's text: two sevenths of the window's width; after the
    // window's own first layout of its docks (queued at its start), which would undo it.
    QTimer::singleShot(0, m_dock, [this] {
        // A tab is brought to the front by a raise that changes its stacking; one made before the
        // window was shown left it on top without making it the current tab.
        m_dock->lower();
        m_dock->raise();
        m_window.resizeDocks({m_dock}, {std::max(m_dock->width(), m_window.width() * 2 / 7)}, Qt::Horizontal);
    });
}

QString LessonUi::open(const QString& nameOrFile)
{
    // A name of the lesson folders first, else a path.
    std::filesystem::path file = nameOrFile.toStdString();
    QStringList names;
    for (const hs::LessonInfo& info : hs::listLessons(lessonFolders())) {
        names << qs(info.name);
        if (qs(info.name) == nameOrFile)
            file = info.file;
    }
    if (!std::filesystem::is_regular_file(file)) {
        const QString error =
            tr("No lesson '%1': give a lesson file or one of: %2").arg(nameOrFile, names.join(QStringLiteral(", ")));
        emit failed(tr("Lesson"), error);
        return error;
    }
    const QString error = m_session->openFile(file);
    if (!error.isEmpty())
        emit failed(tr("Lesson not opened"),
                    tr("The lesson file does not read; nothing was changed.\n\n%1").arg(error));
    return error;
}

void LessonUi::openFromDialog()
{
    QFileDialog dialog(&m_window, tr("Open lesson"), exportStartFolder(), tr("Lessons (*.json)"));
    makeListingSafe(dialog);
    dialog.setFileMode(QFileDialog::ExistingFile);
    if (dialog.exec() == QDialog::Accepted && !dialog.selectedFiles().isEmpty())
        open(dialog.selectedFiles().front());
}

ExportResult LessonUi::exportReport(const QString& path)
{
    const ExportResult result = exportLessonReport(*m_session, path, reportFormatFor(path));
    finishReport(path, result);
    return result;
}

bool LessonUi::exportReportInBackground(const QString& path)
{
    if (m_reportJob.running() || !m_session->isOpen())
        return false;
    // Taken here, in well under a millisecond: the text and a copy of each run step's samples.
    auto snapshot = std::make_shared<const ReportSnapshot>(reportSnapshot(*m_session));
    auto* busy = new QProgressDialog(tr("Writing the lesson report %1 ...").arg(QFileInfo(path).fileName()),
                                     tr("Cancel"), 0, 0, &m_window);
    busy->setWindowModality(Qt::WindowModal);
    busy->setMinimumDuration(400);
    connect(busy, &QProgressDialog::canceled, this, [this] { m_reportJob.cancel(); });
    const ReportFormat format = reportFormatFor(path);
    return m_reportJob.start(
        [snapshot, path, format](const BackgroundJob::Control& job) {
            return writeReport(*snapshot, path, format, job.cancelFlag());
        },
        [this, path, busy](const JobOutcome<ExportResult>& outcome) {
            busy->reset();
            busy->deleteLater();
            finishReport(path, exportOutcome(outcome));
        });
}

void LessonUi::finishReport(const QString& path, const ExportResult& result)
{
    if (result.ok) {
        rememberExportFolder(path);
        emit message(result.message);
    } else if (result.cancelled) {
        emit message(result.message);
    } else {
        emit failed(tr("Export failed"), result.message);
    }
    emit reportFinished(result);
}

void LessonUi::exportFromDialog()
{
    if (!m_session->isOpen())
        return;
    const QString path =
        askSavePath(&m_window, tr("Export lesson report"), m_session->name() + QStringLiteral("-report.html"),
                    tr("HTML report (*.html);;PDF report (*.pdf)"));
    if (!path.isEmpty())
        exportReportInBackground(path);
}

} // namespace hsui
