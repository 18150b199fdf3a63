// The GUI's slide-ready exports (ui/io/slideexport.hpp, slidedialog.hpp): Export figure writes a
// page of the asked size from the recorded run, with the caption of the parameters changed since
// the preset; Export animation renders the asked number of frames on its own thread while the GUI
// goes on, and a cancelled one leaves nothing; the dialog refuses a bad size or DPI with a message
// naming it, and its range can be prefilled (the cursor marks' hook).
#include "gui_support.hpp"

#include "io/slidedialog.hpp"
#include "io/slideexport.hpp"
#include "mainwindow.hpp"
#include "sim/simcontroller.hpp"
#include "units/displayunits.hpp"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QSettings>
#include <QDir>
#include <QDoubleSpinBox>
#include <QImage>
#include <QLabel>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

class TestGuiSlides : public QObject {
    Q_OBJECT
private slots:
    void figureOfRecordedRun();
    void animationOnItsThread();
    void dialogRefusesBadInput();
    void dialogRemembersItsChoices();
};

namespace {

hsui::SlideChoice choiceOf(const QString& views, QSize size)
{
    hsui::SlideChoice c;
    std::string error;
    c.views = *hsui::parseViews(views, error);
    c.size = size;
    c.title = QStringLiteral("A title");
    return c;
}

void recordSome(hsui::MainWindow& w, double until)
{
    w.controller().setMaxSpeed(true);
    w.controller().setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(!w.controller().history().empty() && w.controller().history().back().t > until, 30000);
    w.controller().setRunning(false);
}

} // namespace

void TestGuiSlides::figureOfRecordedRun()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.show();
    hs::Parameters p = w.controller().parameters();
    p.mass = 2;
    w.controller().setParameters(p);
    recordSome(w, 60);
    hsui::SlideExporter& slides = w.slideExporter();
    QCOMPARE(slides.defaultCaption(), QStringLiteral("Differs from preset default: M = 2"));
    QTemporaryDir dir;
    hsui::SlideChoice c = choiceOf(QStringLiteral("servo,v,p1"), QSize(1200, 700));
    c.caption = slides.defaultCaption();
    c.range.kind = hsui::RangeKind::Between;
    c.range.from = 10;
    c.range.to = 50;
    const QString path = dir.filePath(QStringLiteral("slide.png"));
    const hsui::ExportResult r = slides.writeFigure(c, path);
    QVERIFY2(r.ok, qPrintable(r.message));
    QCOMPARE(QImage(path).size(), QSize(1200, 700));
    // A range outside the run is refused, naming it; nothing is written.
    c.range.from = 1e6;
    c.range.to = 2e6;
    const hsui::ExportResult outside = slides.writeFigure(c, dir.filePath(QStringLiteral("no.png")));
    QVERIFY(!outside.ok);
    QVERIFY2(outside.message.contains(QStringLiteral("outside the run")), qPrintable(outside.message));
    QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("no.png"))));
}

void TestGuiSlides::animationOnItsThread()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.show();
    recordSome(w, 40);
    hsui::SlideExporter& slides = w.slideExporter();
    QTemporaryDir dir;
    hsui::SlideChoice c = choiceOf(QStringLiteral("servo,v"), QSize(400, 240));
    c.range.kind = hsui::RangeKind::Between;
    c.range.from = 0;
    c.range.to = 30;
    c.fps = 10;
    c.speed = 10; // 30 frames
    const QString target = dir.filePath(QStringLiteral("frames"));
    QVERIFY(slides.startAnimation(c, target).ok);
    QVERIFY(slides.running());
    QSignalSpy done(&slides, &hsui::SlideExporter::exported);
    QVERIFY(done.wait(120000));
    const auto result = done.front().front().value<hsui::ExportResult>();
    QVERIFY2(result.ok, qPrintable(result.message));
    QCOMPARE(QDir(target).entryList(QDir::Files).size(), 30);
    QVERIFY(!slides.running());

    // Cancelled at once: no folder, no temporary.
    const QString other = dir.filePath(QStringLiteral("cancelled"));
    c.speed = 0.1; // 3000 frames
    QVERIFY(slides.startAnimation(c, other).ok);
    slides.running()->cancel();
    QSignalSpy cancelled(&slides, &hsui::SlideExporter::exported);
    QVERIFY(cancelled.wait(60000));
    QVERIFY(cancelled.front().front().value<hsui::ExportResult>().cancelled);
    QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
             QStringList{QStringLiteral("frames")});
}

void TestGuiSlides::dialogRefusesBadInput()
{
    hsui::DisplayUnits units;
    for (auto kind : {hsui::SlideDialog::Kind::Figure, hsui::SlideDialog::Kind::Animation}) {
        hsui::SlideDialog dialog(kind, units);
        QVERIFY(dialog.problem().isEmpty());
        dialog.setRange(20, 80);
        QCOMPARE(dialog.choice().range.kind, hsui::RangeKind::Between);
        QCOMPARE(dialog.choice().range.from, 20.0);
        QCOMPARE(dialog.choice().range.to, 80.0);
        // Width 0: the message names the size and the valid range; the dialog stays open.
        QList<QDoubleSpinBox*> spins = dialog.findChildren<QDoubleSpinBox*>();
        for (QDoubleSpinBox* s : spins)
            if (s->value() == (kind == hsui::SlideDialog::Kind::Figure ? 1600 : 1280))
                s->setValue(0);
        QVERIFY2(dialog.problem().contains(QStringLiteral("each side must be 64 to 8000 pixels")),
                 qPrintable(dialog.problem()));
        dialog.accept();
        QVERIFY(dialog.result() != QDialog::Accepted);
        // The dialog as a user sees it (for the record: docs/ screenshots are taken from these).
        const QString shot = qEnvironmentVariable("HS_DIALOG_SHOTS");
        if (!shot.isEmpty()) {
            dialog.adjustSize();
            dialog.grab().save(QStringLiteral("%1/dialog-%2.png")
                                   .arg(shot, kind == hsui::SlideDialog::Kind::Figure ? "figure" : "animation"));
        }
    }
}

void TestGuiSlides::dialogRemembersItsChoices()
{
    // Settings of the test's own, in a temporary folder.
    QTemporaryDir dir;
    QSettings::setDefaultFormat(QSettings::IniFormat);
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, dir.path());
    hsui::DisplayUnits units;
    {
        hsui::SlideDialog first(hsui::SlideDialog::Kind::Figure, units);
        first.setRemember(true); // nothing stored yet: the defaults
        QCOMPARE(first.choice().size, QSize(1600, 1000));
        auto* width = first.findChildren<QDoubleSpinBox*>().value(0);
        for (QCheckBox* box : first.findChildren<QCheckBox*>())
            box->setChecked(box->text().contains(QStringLiteral("servo"), Qt::CaseInsensitive));
        for (QDoubleSpinBox* spin : first.findChildren<QDoubleSpinBox*>())
            if (spin->value() == 1600)
                width = spin;
        width->setValue(1280);
        for (QComboBox* combo : first.findChildren<QComboBox*>())
            if (combo->itemText(0) == QLatin1String("PNG"))
                combo->setCurrentIndex(1); // SVG
        first.accept();
        QCOMPARE(first.result(), int(QDialog::Accepted));
    }
    hsui::SlideDialog second(hsui::SlideDialog::Kind::Figure, units);
    second.setRemember(true);
    const hsui::SlideChoice c = second.choice();
    QCOMPARE(c.size, QSize(1280, 1000));
    QCOMPARE(c.format, hsui::FigureFormat::Svg);
    QVERIFY(c.views.servo);
    QVERIFY(c.views.panels.empty());
    // Not asked to remember (tests, scripted use): the defaults; the animation dialog its own.
    hsui::SlideDialog plain(hsui::SlideDialog::Kind::Figure, units);
    QCOMPARE(plain.choice().size, QSize(1600, 1000));
    hsui::SlideDialog animation(hsui::SlideDialog::Kind::Animation, units);
    animation.setRemember(true);
    QCOMPARE(animation.choice().size, QSize(1280, 720));
}

QTEST_MAIN(TestGuiSlides)
#include "tst_gui_slides.moc"
