// The main window: composition and wiring only (see mainwindow.hpp).
#include "mainwindow.hpp"

#include "appsettings.hpp"
#include "controls/controlbar.hpp"
#include "controls/marksreadout.hpp"
#include "controls/readoutpanel.hpp"
#include "controls/statusview.hpp"
#include "docknames.hpp"
#include "friction/frictionviews.hpp"
#include "io/csvexport.hpp"
#include "io/csvexportprogress.hpp"
#include "io/exportdialog.hpp"
#include "io/slideexport.hpp"
#include "lesson/lessonui.hpp"
#include "measured/measureddata.hpp"
#include "params/parameterdock.hpp"
#include "params/parameterpanel.hpp"
#include "plot/familyoverlay.hpp"
#include "plot/plotpanel.hpp"
#include "qtext.hpp"
#include "reference/referencerun.hpp"
#include "scenarioloader.hpp"
#include "servo/servoview.hpp"
#include "sim/simcontroller.hpp"
#include "study/studypanel.hpp"
#include "timeline/timecursor.hpp"
#include "timeline/timelinewidget.hpp"
#include "units/displayunits.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileInfo>
#include <QMessageBox>
#include <QStatusBar>
#include <QVBoxLayout>

// The icon lives in the resources of the hs_ui static library; Q_INIT_RESOURCE must be called
// outside any namespace.
static void initResources()
{
    Q_INIT_RESOURCE(hydroservo);
}

namespace hsui {

MainWindow::MainWindow(MainWindowOptions options, QWidget* parent) : QMainWindow(parent), m_options(options)
{
    initResources();
    setWindowTitle(tr("HydroServo"));
    setWindowIcon(QIcon(QStringLiteral(":/icons/hydroservo.svg")));
    QApplication::setWindowIcon(windowIcon());
    m_units = new DisplayUnits(this);
    m_controller = new SimController(options.historyCapacity, {}, this);
    m_plots = new PlotPanel(*m_units, this);
    m_plots->setEventLog(&m_controller->events());
    m_timeCursor = new TimeCursor(*m_controller, this);
    m_timeCursor->setTimeFormat([this](double t) {
        return QStringLiteral("%1 %2").arg(formatDisplay(t * m_units->timeFactor()), m_units->timeUnit());
    });
    buildTimeline();
    m_family = new FamilyOverlay(*m_plots, *m_units, this);
    m_controls = new ControlBar(*m_units, this);
    addToolBar(m_controls);
    // The pinned reference run: drawn in the plots, pinned and cleared from the toolbar.
    m_reference = new ReferenceRun(*m_controller, *m_plots, *m_units, this);
    m_controls->addSeparator();
    m_controls->addAction(m_reference->pinAction());
    m_controls->addAction(m_reference->clearAction());
    connect(m_reference, &ReferenceRun::changed, this, &MainWindow::onFrame);
    m_controls->addSeparator();
    m_controls->addActions(m_timeCursor->toolbarActions());
    m_status = new StatusView(*statusBar(), this);
    m_measured = new MeasuredData(*m_controller, *m_plots, *m_units, this);
    buildDocks();
    // The exports read the plots' window and the family on show as values (io/ sits below the panels).
    const auto familyOnShow = [this]() -> std::optional<Figure> {
        std::vector<hs::Sample> live; // not kept: the exporter puts in its own live run
        return m_family->curveCount() == 0 ? std::nullopt : std::optional(m_study->figureOnShow(live));
    };
    const auto shownWindow = [this] { return m_plots->shownWindow(); };
    m_slides = new SlideExporter(*m_controller, {shownWindow, familyOnShow}, *m_units, this);
    m_slides->setRememberSettings(options.useSettings);
    m_scenarios = new ScenarioLoader({*m_controller, *m_study, *m_controls, m_undo, *m_slides}, this);
    connect(m_scenarios, &ScenarioLoader::failed, this, &MainWindow::showError);
    connect(m_scenarios, &ScenarioLoader::message, statusBar(), &QStatusBar::showMessage);
    connect(m_slides, &SlideExporter::exported, this,
            [this](const ExportResult& result) { showExport(result, 10000); });
    // The two marks of the timeline are the export's "from t0 to t1" range when both are set.
    connect(m_timeCursor, &TimeCursor::changed, m_slides, [this] {
        m_slides->setMarkedRange(m_timeCursor->markedRange());
        m_slides->setInstant(m_timeCursor->sample());
        m_slides->setMarks(m_timeCursor->markTimes());
    });
    buildMenus();

    // Refusals and notes of the parameter dock and the control bar in the status bar.
    connect(m_parameterDock, &ParameterDock::message, statusBar(), &QStatusBar::showMessage);
    connect(m_controls, &ControlBar::refused, this,
            [this](const QString& message) { statusBar()->showMessage(message, 10000); });
    // The scenario's physical base is the one the units show (the parameter dock shows and edits it).
    connect(m_controller, &SimController::baseChanged, m_units, &DisplayUnits::setBase);

    // Measured data: failures keep the previous measurement and say why.
    connect(m_measured, &MeasuredData::measurementChanged, this, [this] {
        if (const hs::Measurement* m = measurement())
            statusBar()->showMessage(tr("Measurement %1: %2 rows read in %3 s")
                                         .arg(QFileInfo(QString::fromStdString(m->source)).fileName())
                                         .arg(m->size())
                                         .arg(m_measured->lastReadSeconds(), 0, 'f', 2),
                                     10000);
        onFrame();
        emit measurementChanged();
    });
    connect(m_measured, &MeasuredData::importFailed, this, [this](const QString& message) {
        showError(tr("Measurement not imported"),
                  tr("The file was not imported; the previous measurement (if any) is kept.\n\n%1").arg(message));
    });
    connect(m_controller, &SimController::parametersChanged, m_servo, [this](const hs::Parameters& p) {
        m_servo->setParameters(p);
        showReadout();
    });

    // Controls.
    connect(m_controls->runAction(), &QAction::toggled, m_controller, &SimController::setRunning);
    for (QWidget* view : {static_cast<QWidget*>(m_friction), static_cast<QWidget*>(m_servo)})
        view->addActions({m_timeCursor->sampleBackAction(), m_timeCursor->sampleForwardAction()});
    // Step ("."): with the time cursor set, it steps the cursor by a sample; live, the run by one.
    connect(m_controls->stepAction(), &QAction::triggered, this, [this] {
        if (m_timeCursor->live())
            m_controller->step();
        else
            statusBar()->showMessage(m_timeCursor->stepSample(+1), 10000);
    });
    connect(m_controls->resetAction(), &QAction::triggered, m_controller, &SimController::reset);
    connect(m_controls->maxSpeedAction(), &QAction::toggled, m_controller, &SimController::setMaxSpeed);
    connect(m_controls, &ControlBar::speedChanged, m_controller, &SimController::setSpeed);
    connect(m_controls, &ControlBar::windowLengthChanged, this, [this](double length) {
        m_plots->setWindowLength(length);
        m_plots->refresh(m_controller->history());
    });
    connect(m_controller, &SimController::runningChanged, m_controls, &ControlBar::setRunning);

    // Frames, cursor, unit switch and failures.
    connect(m_controller, &SimController::frameReady, this, &MainWindow::onFrame);
    connect(m_controller, &SimController::historyCleared, this, &MainWindow::onFrame);
    connect(m_plots, &PlotPanel::cursorMoved, this, [this](double t) {
        m_cursorTime = t;
        m_plots->setCursorTime(t);
        showReadout();
    });
    connect(m_plots, &PlotPanel::cursorLeft, this, [this] {
        m_cursorTime = std::nan("");
        m_plots->setCursorTime(m_timeCursor->time());
        showReadout();
    });
    connect(m_units, &DisplayUnits::changed, this, &MainWindow::onFrame);
    connect(m_controller, &SimController::failed, this, [this](const QString& message) {
        showError(tr("Simulation stopped"),
                  tr("The simulation failed and was paused; the data so far are kept.\n\n%1").arg(message));
    });

    // Start: the last session's scenario and view, or the default preset and view.
    const auto last = options.useSettings ? AppSettings::lastScenario() : std::nullopt;
    if (last) {
        m_controller->loadScenario(*last);
        m_study->showScenario(*last);
    } else {
        m_scenarios->openPreset(QStringLiteral("default"), options.startRunning);
        // A first start: the guided lessons are the way in (the Lesson tab says how to open one).
        if (options.useSettings)
            m_lessons->showPanel();
    }
    if (options.useSettings) {
        if (!restoreGeometry(AppSettings::geometry()))
            m_screenFit.fit();
        restoreState(AppSettings::windowState());
        m_screenFit.keepOnScreen();
        const ViewSettings view = AppSettings::view();
        m_controls->setSpeed(view.speed);
        m_controls->setWindowLength(view.windowLength);
        m_controls->physicalUnitsAction()->setChecked(view.physicalUnits);
    } else {
        m_screenFit.fit();
    }
    m_controller->setSpeed(m_controls->speed());
    m_plots->setWindowLength(m_controls->windowLength());
    m_friction->setWindowLength(m_controls->windowLength());
    connect(m_controls, &ControlBar::windowLengthChanged, m_friction, &FrictionViews::setWindowLength);
    m_parameterDock->panel().setValues(m_controller->parameters());
    m_servo->setParameters(m_controller->parameters());
    m_controller->setRunning(options.startRunning);
}

MainWindow::~MainWindow()
{
    // A running export reads the controller's history: cancel and wait for it first.
    delete m_csvExport;
}

ParameterPanel& MainWindow::parameterPanel() const
{
    return m_parameterDock->panel();
}

PhysicalBasePanel& MainWindow::basePanel() const
{
    return m_parameterDock->basePanel();
}

void MainWindow::showEvent(QShowEvent* event)
{
    QMainWindow::showEvent(event);
    m_screenFit.shown();
}

bool MainWindow::loadPreset(const QString& name)
{
    return m_scenarios->openPreset(name, true);
}

bool MainWindow::openScenarioFile(const QString& path)
{
    return m_scenarios->openFile(path);
}

void MainWindow::buildLessons(QDockWidget& besideDock)
{
    // A lesson step is set up as a preset is, with the window over its whole run (the run its
    // checks measure), and runs at the control bar's max speed.
    LessonHost host;
    host.setUp = [this](const hs::Scenario& scenario) {
        m_scenarios->setUp(scenario, false);
        m_controls->setWindowLength(std::clamp(scenario.effectiveDuration(), 1.0, 1e6));
    };
    host.setMaxSpeed = [this](bool on) { m_controls->maxSpeedAction()->setChecked(on); };
    m_lessons =
        new LessonUi(*m_controller, *m_timeCursor, std::move(host), *this, findChild<QDockWidget*>(docks::study));
    tabifyDockWidget(&besideDock, &m_lessons->dock());
    m_lessons->dock().hide();
    connect(m_lessons, &LessonUi::failed, this, &MainWindow::showError);
    connect(m_lessons, &LessonUi::message, this,
            [this](const QString& text) { statusBar()->showMessage(text, 10000); });
    connect(m_timeCursor, &TimeCursor::changed, this, &MainWindow::showMarks);
    connect(m_units, &DisplayUnits::changed, this, &MainWindow::showMarks);
}

void MainWindow::showMarks()
{
    m_marks->show(
        readMarks(m_controller->history(), m_controller->events(), m_timeCursor->mark(1), m_timeCursor->mark(2)));
}

void MainWindow::onFrame()
{
    // Over a family the live run stops where the family ends, so that they compare over the same
    // time and the window holds still.
    const History& history = m_controller->history();
    if (m_family->curveCount() > 0 && m_controller->isRunning() && !history.empty() &&
        history.back().t >= m_family->duration()) {
        m_controller->setRunning(false);
        statusBar()->showMessage(tr("The live run reached the end of the family and was paused."), 8000);
        // A scripted seek past the family's end cannot arrive: say so now, not after a wait.
        m_timeCursor->abandonPendingSeek(
            tr("the live run stops where the family ends, at t = %1 %2 (seek within it, or clear the family)")
                .arg(formatDisplay(m_family->duration() * m_units->timeFactor()), m_units->timeUnit()));
    }
    m_measured->update();
    m_plots->refresh(m_controller->history());
    const TimeWindow shown = m_plots->shownWindow();
    m_timeline->refresh(shown.t0, shown.t1);
    m_plots->setMarkers(m_timeline->markersIn(shown.t0, shown.t1, std::max(1, m_plots->plotArea(0).width())));
    // The time cursor's marks on every time plot.
    m_plots->setMarkTimes(m_timeCursor->markTimes());
    m_friction->setMarkTimes(m_timeCursor->markTimes());
    m_status->update(m_controller->modelStatus(), m_controller->history(), m_units->scales().tc,
                     m_plots->windowLength());
    showReadout();
}

void MainWindow::buildTimeline()
{
    // The plots and, under them, the timeline over the whole history.
    m_timeline = new TimelineWidget(*m_controller, *m_timeCursor, *m_units, this);
    auto* centre = new QWidget(this);
    auto* column = new QVBoxLayout(centre);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    column->addWidget(m_plots, 1);
    column->addWidget(m_timeline);
    // The keyboard goes to the plots, as before (an edited field hands it to the central widget).
    centre->setFocusProxy(m_plots);
    setCentralWidget(centre);
    // The arrow keys step the cursor where the time is on show (timecursor.hpp).
    centre->addActions({m_timeCursor->sampleBackAction(), m_timeCursor->sampleForwardAction()});
    connect(m_timeCursor, &TimeCursor::changed, this, &MainWindow::showCursor);
    connect(m_timeCursor, &TimeCursor::message, this,
            [this](const QString& text) { statusBar()->showMessage(text, 10000); });
}

void MainWindow::showCursor()
{
    // The plots hold their window while the cursor is on, and follow it when it leaves the window.
    const History& history = m_controller->history();
    if (m_timeCursor->live()) {
        m_plots->setWindowEnd(std::nan(""));
    } else {
        const TimeWindow shown = m_plots->shownWindow();
        const double newestEnd = history.empty() ? 0.0 : history.back().t;
        m_plots->setWindowEnd(followWindowEnd(shown.t0, shown.t1, m_timeCursor->time(), newestEnd));
    }
    // The friction views' driving force over the same window as the plots.
    m_friction->setWindowEnd(m_plots->windowEnd());
    if (!std::isfinite(m_cursorTime))
        m_plots->setCursorTime(m_timeCursor->time());
    onFrame();
}

std::optional<std::pair<double, double>> MainWindow::markedRange() const
{
    return m_timeCursor->markedRange();
}

const hs::Measurement* MainWindow::measurement() const
{
    return m_measured->measurement();
}

void MainWindow::importMeasurementFrom(const QString& path)
{
    statusBar()->showMessage(tr("Reading the measurement %1...").arg(path));
    m_measured->importFile(path);
}

void MainWindow::showReadout()
{
    const History& history = m_controller->history();
    if (history.empty()) {
        m_readout->clear();
        return;
    }
    // The mouse on the plots, else the time cursor (an event's exact state), else the newest sample.
    const bool hovering = std::isfinite(m_cursorTime);
    const std::optional<hs::Sample> cursor = m_timeCursor->sample();
    const hs::Sample& sample = hovering ? history.at(history.nearest(m_cursorTime)) : cursor ? *cursor : history.back();
    m_readout->show(sample, hovering || cursor);
    if (m_servo->isVisible())
        m_servo->showSample(sample);
    m_friction->setCursorSample(hovering || cursor ? std::optional<hs::Sample>(sample) : std::nullopt);
}

void MainWindow::showError(const QString& title, const QString& message)
{
    // Not modal-blocking: the event loop (and the tests) go on.
    auto* box = new QMessageBox(QMessageBox::Warning, title, message, QMessageBox::Ok, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
    statusBar()->showMessage(message.section(QLatin1Char('\n'), -1), 10000);
}

void MainWindow::exportCsv()
{
    if (m_csvExport)
        return;
    const QString path = askSavePath(this, tr("Export CSV"), QStringLiteral("hydroservo.csv"), tr("CSV files (*.csv)"));
    if (!path.isEmpty())
        exportCsvTo(path);
}

void MainWindow::exportCsvTo(const QString& path)
{
    if (m_csvExport)
        return;
    QString note;
    m_csvExport = prepareCsvExport(*m_controller, path, *this, note);
    connect(m_csvExport, &CsvExport::finished, this, [this, note, path](const ExportResult& result) {
        m_csvExport->deleteLater();
        m_csvExport = nullptr;
        if (result.ok) {
            rememberExportFolder(path);
            statusBar()->showMessage(result.message + note, 15000);
        } else if (result.cancelled) {
            statusBar()->showMessage(result.message, 8000);
        } else {
            showError(tr("Export failed"), result.message);
        }
        emit csvExportFinished(result);
    });
    m_csvExport->start();
}

void MainWindow::exportImage(bool svg, QWidget& what, const QString& name)
{
    const QString filter = svg ? tr("SVG images (*.svg)") : tr("PNG images (*.png)");
    const QString path =
        askSavePath(this, tr("Export image"), name + (svg ? QStringLiteral(".svg") : QStringLiteral(".png")), filter);
    if (path.isEmpty())
        return;
    // Written here, at once: rendering and encoding take 10-30 ms of the GUI thread; the fsync of
    // the write can add a few hundred ms on a busy disk (docs/performance.md).
    const ExportResult result = svg ? exportSvg(path, what) : exportPng(path, what);
    if (result.ok)
        rememberExportFolder(path);
    showExport(result, 8000);
}

void MainWindow::showExport(const ExportResult& result, int timeout)
{
    if (result.ok || result.cancelled)
        statusBar()->showMessage(result.message, timeout);
    else
        showError(tr("Export failed"), result.message);
}

void MainWindow::about()
{
    QMessageBox::about(this, tr("About HydroServo"),
                       tr("<h3>HydroServo %1</h3><p>Simulator of a hydraulic servo: servovalve, double-acting "
                          "cylinder and a load with Coulomb friction and stiction, after \"Computer Simulation of "
                          "a Hydraulic Control System\".</p><p>The model runs on its own thread; stuck intervals "
                          "are shaded on the plots. The history keeps the newest %2 samples.</p>")
                           .arg(QCoreApplication::applicationVersion())
                           .arg(m_controller->history().capacity()));
}

void MainWindow::saveSettings()
{
    if (!m_options.useSettings)
        return;
    AppSettings::setWindowLayout(saveGeometry(), saveState());
    // The scenario with its own duration (or cycles), not the time run so far.
    AppSettings::setLastScenario(m_controller->studyScenario());
    AppSettings::setView({m_controls->speed(), m_controls->windowLength(), m_units->physical()});
}

void MainWindow::closeEvent(QCloseEvent* event)
{
    saveSettings();
    event->accept();
}

} // namespace hsui
