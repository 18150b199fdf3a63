// MainWindow, second part: the docks, the menus and the study windows it builds (the first part,
// mainwindow.cpp, has the construction, the frames, the cursor and the scenario loading).
#include "mainwindow.hpp"
#include "appsettings.hpp"
#include "controls/controlbar.hpp"
#include "units/displayunits.hpp"
#include "io/csvexport.hpp"
#include "io/exportdialog.hpp"
#include "io/exporter.hpp"
#include "io/slideexport.hpp"
#include "plot/familyoverlay.hpp"
#include "study/fitdialog.hpp"
#include "study/mapdialog.hpp"
#include "study/maprunner.hpp"
#include "study/frequencywindow.hpp"
#include "friction/frictionviews.hpp"
#include "measured/measureddata.hpp"
#include "params/physicalbasepanel.hpp"
#include "params/parametereditor.hpp"
#include "params/parameterpanel.hpp"
#include "plot/plotpanel.hpp"
#include "presets.hpp"
#include "qtext.hpp"
#include "controls/marksreadout.hpp"
#include "present/presentmode.hpp"
#include "controls/readoutpanel.hpp"
#include "lesson/lessonui.hpp"
#include "reference/referencerun.hpp"
#include "servo/servoview.hpp"
#include "sim/simcontroller.hpp"
#include "controls/statusview.hpp"
#include "study/studypanel.hpp"
#include "study/studyrunner.hpp"
#include "study/sweepdialog.hpp"
#include "timeline/statestrip.hpp"
#include "timeline/timecursor.hpp"
#include "timeline/timelinewidget.hpp"

#include <QAction>

#include <limits>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QGuiApplication>
#include <QProgressDialog>
#include <QScreen>
#include <QScrollArea>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>

namespace hsui {

void MainWindow::buildDocks()
{
    m_parameters = new ParameterPanel(*m_units, this);
    m_basePanel = new PhysicalBasePanel(this);
    auto* parameterColumn = new QWidget(this);
    auto* column = new QVBoxLayout(parameterColumn);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    column->addWidget(m_basePanel);
    column->addWidget(m_parameters);
    auto* scroll = new QScrollArea(this);
    scroll->setWidget(parameterColumn);
    scroll->setWidgetResizable(true);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setMinimumWidth(m_parameters->sizeHint().width() + 24);
    auto* paramDock = new QDockWidget(tr("Parameters"), this);
    paramDock->setObjectName(QStringLiteral("parameters"));
    paramDock->setWidget(scroll);
    addDockWidget(Qt::LeftDockWidgetArea, paramDock);

    // What to look for and the family on show, beside the plots, above the cursor read-out.
    // (The panel scrolls its texts and keeps its buttons in sight.)
    m_study = new StudyPanel(*m_family, *m_units, this);
    auto* studyDock = new QDockWidget(tr("What to look for"), this);
    studyDock->setObjectName(QStringLiteral("study"));
    studyDock->setWidget(m_study);
    addDockWidget(Qt::RightDockWidgetArea, studyDock);

    m_readout = new ReadoutPanel(*m_units, this);
    m_readout->setMinimumWidth(200);
    auto* readoutDock = new QDockWidget(tr("Cursor"), this);
    readoutDock->setObjectName(QStringLiteral("cursor"));
    readoutDock->setWidget(m_readout);
    addDockWidget(Qt::RightDockWidgetArea, readoutDock);

    // The friction views, under the plots (the side docks keep their full height).
    m_friction = new FrictionViews(*m_controller, *m_units, this);
    auto* frictionDock = new QDockWidget(tr("Friction views"), this);
    frictionDock->setObjectName(QStringLiteral("friction"));
    frictionDock->setWidget(m_friction);
    setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    addDockWidget(Qt::BottomDockWidgetArea, frictionDock);

    // The animated servo shows the instant the read-out shows: a tab beside it, in front at the
    // start (there is no room for a readable picture of its own at 1280x720).
    m_servo = new ServoView(*m_units, this);
    // (A short title: five tabs share the right column at 1280x720.)
    auto* servoDock = new QDockWidget(tr("Servo"), this);
    servoDock->setToolTip(tr("The animated servo at the instant on show"));
    servoDock->setObjectName(QStringLiteral("servo"));
    servoDock->setWidget(m_servo);
    tabifyDockWidget(readoutDock, servoDock);
    // The comparison with a measurement: a third tab, in front when one is imported.
    auto* measuredDock = new QDockWidget(tr("Measured"), this);
    measuredDock->setObjectName(QStringLiteral("measured"));
    measuredDock->setWidget(m_measured->tableWidget());
    tabifyDockWidget(servoDock, measuredDock);
    connect(m_measured, &MeasuredData::measurementChanged, measuredDock, [this, measuredDock] {
        if (measurement())
            measuredDock->raise();
    });
    // The instruments between the marks, a tab beside them.
    m_marks = new MarksReadout(*m_units, this);
    auto* marksDock = new QDockWidget(tr("Marks"), this);
    marksDock->setObjectName(QStringLiteral("marks"));
    marksDock->setWidget(m_marks);
    // A tab beside What to look for: five tabs under one another would not fit 1280x720 uncut.
    tabifyDockWidget(studyDock, marksDock);
    studyDock->raise();
    buildLessons(*readoutDock);
    servoDock->raise();
    connect(servoDock, &QDockWidget::visibilityChanged, this, [this](bool visible) {
        if (visible)
            showReadout();
    });
}

void MainWindow::buildMenus()
{
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("&Open scenario..."), this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Open scenario"), QString(),
                                                          tr("Scenarios (*.json);;All files (*)"));
        if (!path.isEmpty())
            openScenarioFile(path);
    })->setShortcut(QKeySequence::Open);
    file->addAction(m_measured->importAction());
    connect(m_measured->importAction(), &QAction::triggered, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Import measurement"), QString(),
                                                          tr("CSV files (*.csv *.txt);;All files (*)"));
        if (!path.isEmpty())
            importMeasurementFrom(path);
    });
    file->addAction(m_measured->clearAction());
    file->addSeparator();
    QAction* csv = file->addAction(tr("Export &CSV and scenario..."), this, &MainWindow::exportCsv);
    csv->setShortcut(QKeySequence::Save);
    file->addAction(tr("Export plots as &PNG..."), this, [this] { exportImage(false, *m_plots, QStringLiteral("hydroservo")); });
    file->addAction(tr("Export plots as &SVG..."), this, [this] { exportImage(true, *m_plots, QStringLiteral("hydroservo")); });
    file->addAction(tr("Export animated servo as P&NG..."), this, [this] { exportImage(false, *m_servo, QStringLiteral("servo")); });
    file->addAction(tr("Export animated servo as S&VG..."), this, [this] { exportImage(true, *m_servo, QStringLiteral("servo")); });
    file->addSeparator();
    file->addAction(tr("Export &figure (slide)..."), m_slides, &SlideExporter::exportFigure);
    file->addAction(tr("Export &animation (PNG, MP4, GIF)..."), m_slides, &SlideExporter::exportAnimation);
    file->addAction(m_lessons->reportAction());
    file->addSeparator();
    file->addAction(tr("&Quit"), this, &QWidget::close)->setShortcut(QKeySequence::Quit);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = m_undo.createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = m_undo.createRedoAction(this, tr("&Redo"));
    redo->setShortcut(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);

    QMenu* sim = menuBar()->addMenu(tr("&Simulation"));
    sim->addAction(m_controls->runAction());
    sim->addAction(m_controls->stepAction());
    sim->addAction(m_controls->resetAction());
    sim->addAction(m_controls->maxSpeedAction());
    sim->addSeparator();
    sim->addActions(m_timeCursor->menuActions());
    sim->addSeparator();
    sim->addAction(m_reference->pinAction());
    sim->addAction(m_reference->clearAction());

    // One entry per preset file; the tooltip says what to look for.
    QMenu* presets = menuBar()->addMenu(tr("&Presets"));
    presets->setToolTipsVisible(true);
    std::vector<hs::PresetInfo> infos;
    try {
        infos = hs::listPresets(presetFolder());
    } catch (const std::exception& e) {
        statusBar()->showMessage(tr("No presets: %1").arg(QString::fromUtf8(e.what())), 10000);
    }
    for (const hs::PresetInfo& info : infos) {
        const QString name = QString::fromStdString(info.name);
        QAction* action = presets->addAction(QStringLiteral("%1 - %2").arg(name, QString::fromStdString(info.title)),
                                             this, [this, name] { loadPreset(name); });
        action->setToolTip(QString::fromStdString(info.description));
    }

    buildStudyMenu();

    QMenu* view = menuBar()->addMenu(tr("&View"));
    view->addAction(m_controls->physicalUnitsAction());
    view->addAction(m_measured->residualsAction());
    connect(m_measured->residualsAction(), &QAction::toggled, this, &MainWindow::onFrame);
    m_overlay = view->addAction(tr("&Overlay P1 and P2"));
    m_overlay->setCheckable(true);
    connect(m_overlay, &QAction::toggled, this, [this](bool on) {
        m_plots->setOverlayPressures(on);
        m_plots->refresh(m_controller->history());
    });
    QAction* autoscale = view->addAction(tr("&Autoscale value axes"));
    autoscale->setCheckable(true);
    autoscale->setChecked(true);
    autoscale->setToolTip(tr("Off: every plot keeps its current range (the mouse wheel zooms it)"));
    connect(autoscale, &QAction::toggled, m_plots, &PlotPanel::setAutoscale);
    connect(m_plots, &PlotPanel::autoscaleChanged, autoscale, [autoscale, this] {
        const QSignalBlocker block(autoscale);
        autoscale->setChecked(m_plots->autoscale());
    });
    view->addSeparator();
    m_present = new PresentMode(*this, *m_plots, *m_friction, *findChild<QDockWidget*>(QStringLiteral("servo")),
                                *findChild<QDockWidget*>(QStringLiteral("friction")));
    view->addAction(m_present->action());
    view->addMenu(m_present->plotMenu());
    view->addSeparator();
    for (QDockWidget* dock : findChildren<QDockWidget*>())
        view->addAction(dock->toggleViewAction());

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    m_lessons->addMenu(*help);
    help->addSeparator();
    help->addAction(tr("&About HydroServo"), this, &MainWindow::about);
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
}

void MainWindow::buildStudyMenu()
{
    // Sweeps and frequency responses start from the current parameters.
    QMenu* study = menuBar()->addMenu(tr("S&tudy"));
    study->addAction(tr("Parameter &sweep..."), this, [this] {
        SweepDialog& dialog = sweepDialog();
        if (!dialog.runner().busy())
            dialog.setBaseScenario(m_controller->studyScenario());
        dialog.show();
        dialog.raise();
    });
    study->addAction(tr("Fit to &measurement..."), this, [this] {
        FitDialog& dialog = fitDialog();
        if (!dialog.running())
            dialog.refresh();
        dialog.show();
        dialog.raise();
    });
    study->addAction(tr("Regime &map..."), this, [this] {
        MapDialog& dialog = mapDialog();
        if (!dialog.runner().busy())
            dialog.setBaseScenario(m_controller->studyScenario());
        dialog.show();
        dialog.raise();
    });
    study->addAction(tr("&Frequency response..."), this, [this] {
        FrequencyWindow& window = frequencyWindow();
        window.setBaseParameters(m_controller->parameters());
        window.show();
        window.raise();
    });
    m_clearFamily = study->addAction(tr("&Clear family"), m_study, &StudyPanel::clearFamily);
    m_clearFamily->setEnabled(false);

    // A family on show: the live run goes back to t = 0 and waits there; the window (its end held
    // at the family's end by the plots) takes the length the family asks for: the CLI figure's
    // last periods, or the whole run. Run draws the current parameters over it.
    connect(m_study, &StudyPanel::familyShown, this, [this] {
        m_clearFamily->setEnabled(true);
        // A scripted seek (--seek) waiting meanwhile goes on from t = 0 with the family on show.
        const bool seeking = m_timeCursor->seekPending();
        m_controller->setRunning(false);
        m_controller->reset();
        // The model thread itself stops at the family's end (the frame's check alone let a run at
        // max speed overshoot by a batch).
        if (m_family->duration() > 0)
            m_controller->setStopTime(m_family->duration());
        if (seeking)
            m_controller->setRunning(true);
    });
    connect(m_study, &StudyPanel::familyWindowWanted, this, [this](double length) {
        if (length > 0)
            m_controls->setWindowLength(length);
        onFrame();
    });
    // Export figure takes the live run's samples in the window it shows.
    m_study->setLiveSource([this](TimeWindow window) { return samplesBetween(m_controller->history(), window); });
    connect(m_study, &StudyPanel::familyCleared, this, [this] {
        m_clearFamily->setEnabled(false);
        m_controller->setStopTime(std::numeric_limits<double>::infinity());
        onFrame();
    });
    connect(m_study, &StudyPanel::exported, this, [this](const ExportResult& result) {
        if (result.cancelled)
            statusBar()->showMessage(result.message, 8000);
        else if (!result.ok)
            showError(tr("Export failed"), result.message);
        else
            statusBar()->showMessage(result.message, 8000);
    });
}

SweepDialog& MainWindow::sweepDialog()
{
    if (!m_sweep) {
        m_sweep = new SweepDialog(this);
        m_sweep->setBaseScenario(m_controller->studyScenario());
        connect(m_sweep, &SweepDialog::familyReady, m_study, &StudyPanel::showFamily);
    }
    return *m_sweep;
}

FitDialog& MainWindow::fitDialog()
{
    if (!m_fit) {
        // The imported measurement and the current scenario; Apply sets the fitted values (one undo
        // step) and runs again from t = 0, so that the plots compare the fitted run with the record.
        m_fit = new FitDialog([this] { return m_measured->shared(); }, [this] { return m_controller->studyScenario(); },
                              [this](const hs::Parameters& p, const QString& what) {
                                  if (!m_editor->applySet(p, what))
                                      return false;
                                  m_controls->resetAction()->trigger();
                                  m_controller->setRunning(true);
                                  statusBar()->showMessage(tr("%1 applied; the run starts again from t = 0.").arg(what), 10000);
                                  return true;
                              },
                              this);
    }
    return *m_fit;
}

MapDialog& MainWindow::mapDialog()
{
    if (!m_map) {
        m_map = new MapDialog(*m_units, this);
        m_map->setBaseScenario(m_controller->studyScenario());
        // A clicked point: its parameters as one undo step, run again from t = 0.
        connect(m_map, &MapDialog::pointChosen, this, [this](const hs::Scenario& scenario, const QString& what) {
            if (!m_editor->applySet(scenario.parameters, what))
                return;
            m_controls->resetAction()->trigger();
            m_controller->setRunning(true);
            statusBar()->showMessage(tr("%1 applied; the run starts again from t = 0.").arg(what), 10000);
        });
    }
    return *m_map;
}

FrequencyWindow& MainWindow::frequencyWindow()
{
    if (!m_frequency) {
        m_frequency = new FrequencyWindow(this);
        m_frequency->setBaseParameters(m_controller->parameters());
        m_frequency->setUnits(m_units);
    }
    return *m_frequency;
}

} // namespace hsui
