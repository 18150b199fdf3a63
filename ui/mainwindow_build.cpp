// MainWindow, second part: the docks and the menus it builds (the first part, mainwindow.cpp, has
// the construction, the frames, the cursor and the exports).
#include "mainwindow.hpp"

#include "controls/controlbar.hpp"
#include "controls/marksreadout.hpp"
#include "controls/readoutpanel.hpp"
#include "docknames.hpp"
#include "friction/frictionviews.hpp"
#include "io/slideexport.hpp"
#include "lesson/lessonui.hpp"
#include "measured/measureddata.hpp"
#include "params/parameterdock.hpp"
#include "plot/plotpanel.hpp"
#include "present/presentmode.hpp"
#include "scenarioloader.hpp"
#include "reference/referencerun.hpp"
#include "servo/servoview.hpp"
#include "sim/simcontroller.hpp"
#include "study/studypanel.hpp"
#include "timeline/timecursor.hpp"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QMenuBar>
#include <QStatusBar>

namespace hsui {

QDockWidget* MainWindow::makeDock(const QString& title, const QString& name, QWidget* widget)
{
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(name);
    dock->setWidget(widget);
    return dock;
}

void MainWindow::buildDocks()
{
    m_parameterDock = new ParameterDock(*m_controller, *m_units, m_undo, *this);

    // What to look for and the family on show, beside the plots, above the cursor read-out.
    // (The panel scrolls its texts and keeps its buttons in sight.)
    m_study = new StudyPanel(*m_family, *m_units, this);
    QDockWidget* studyDock = makeDock(tr("What to look for"), docks::study, m_study);
    addDockWidget(Qt::RightDockWidgetArea, studyDock);

    m_readout = new ReadoutPanel(*m_units, this);
    m_readout->setMinimumWidth(200);
    QDockWidget* readoutDock = makeDock(tr("Cursor"), docks::cursor, m_readout);
    addDockWidget(Qt::RightDockWidgetArea, readoutDock);

    // The friction views, under the plots (the side docks keep their full height).
    m_friction = new FrictionViews(*m_controller, *m_units, this);
    QDockWidget* frictionDock = makeDock(tr("Friction views"), docks::friction, m_friction);
    setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    addDockWidget(Qt::BottomDockWidgetArea, frictionDock);

    // The animated servo shows the instant the read-out shows: a tab beside it, in front at the
    // start (there is no room for a readable picture of its own at 1280x720).
    m_servo = new ServoView(*m_units, this);
    // (A short title: five tabs share the right column at 1280x720.)
    QDockWidget* servoDock = makeDock(tr("Servo"), docks::servo, m_servo);
    servoDock->setToolTip(tr("The animated servo at the instant on show"));
    tabifyDockWidget(readoutDock, servoDock);
    // The comparison with a measurement: a third tab, in front when one is imported.
    QDockWidget* measuredDock = makeDock(tr("Measured"), docks::measured, m_measured->tableWidget());
    tabifyDockWidget(servoDock, measuredDock);
    connect(m_measured, &MeasuredData::measurementChanged, measuredDock, [this, measuredDock] {
        if (measurement())
            measuredDock->raise();
    });
    // The instruments between the marks, a tab beside them.
    m_marks = new MarksReadout(*m_units, this);
    QDockWidget* marksDock = makeDock(tr("Marks"), docks::marks, m_marks);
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
    file->addAction(tr("&Open scenario..."), this,
                    [this] {
                        const QString path = QFileDialog::getOpenFileName(this, tr("Open scenario"), QString(),
                                                                          tr("Scenarios (*.json);;All files (*)"));
                        if (!path.isEmpty())
                            openScenarioFile(path);
                    })
        ->setShortcut(QKeySequence::Open);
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
    file->addAction(tr("Export plots as &PNG..."), this,
                    [this] { exportImage(false, *m_plots, QStringLiteral("hydroservo")); });
    file->addAction(tr("Export plots as &SVG..."), this,
                    [this] { exportImage(true, *m_plots, QStringLiteral("hydroservo")); });
    file->addAction(tr("Export animated servo as P&NG..."), this,
                    [this] { exportImage(false, *m_servo, QStringLiteral("servo")); });
    file->addAction(tr("Export animated servo as S&VG..."), this,
                    [this] { exportImage(true, *m_servo, QStringLiteral("servo")); });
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
    m_scenarios->fillPresetMenu(*presets);

    m_studyWindows = new StudyWindows({*m_controller, *m_units, *m_study, *m_family, *m_controls, *m_timeCursor,
                                       *m_measured, m_parameterDock->editor()},
                                      *this);
    connect(m_studyWindows, &StudyWindows::message, statusBar(), &QStatusBar::showMessage);
    connect(m_studyWindows, &StudyWindows::frameWanted, this, &MainWindow::onFrame);
    connect(m_study, &StudyPanel::exported, this, [this](const ExportResult& result) { showExport(result, 8000); });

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
    m_present = new PresentMode(*this, *m_plots, *m_friction, *findChild<QDockWidget*>(docks::servo),
                                *findChild<QDockWidget*>(docks::friction));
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

} // namespace hsui
