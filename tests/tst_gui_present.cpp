// View > Present (F5), the classroom layout, at 1280x720 and 1600x1000: the animated servo takes
// about half the window, F_d against +-f_s and one time plot share the rest, every other dock is
// hidden, the fonts are PresentMode::fontScale times the normal ones (window and plot ticks), and
// the texts fit their widgets; Esc gives back the layout, the fonts and the docks (shown or closed, area, tabs).
#include "friction/frictionviews.hpp"
#include "gui_support.hpp"
#include "mainwindow.hpp"
#include "plot/plotpanel.hpp"
#include "plot/signalchart.hpp"
#include "present/presentmode.hpp"
#include "servo/servoview.hpp"

#include <QAction>
#include <QDockWidget>
#include <QLabel>
#include <QStatusBar>
#include <QTest>

class TestGuiPresent : public QObject {
    Q_OBJECT
private slots:
    void presentAndBack_data();
    void presentAndBack();
};

void TestGuiPresent::presentAndBack_data()
{
    QTest::addColumn<QSize>("size");
    QTest::newRow("1280x720") << QSize(1280, 720);
    QTest::newRow("1600x1000") << QSize(1600, 1000);
}

void TestGuiPresent::presentAndBack()
{
    QFETCH(QSize, size);
    hsui::MainWindow w(hstest::testOptions());
    w.resize(size);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTRY_COMPARE(w.size(), size);
    QTRY_VERIFY(w.controller().samplesReceived() > 100);
    const double normalPoint = w.font().pointSizeF();
    // Each dock: shown or closed, its area, the docks tabbed with it.
    const auto docks = [&w] {
        QStringList out;
        for (QDockWidget* dock : w.findChildren<QDockWidget*>()) {
            QStringList tabs;
            for (QDockWidget* other : w.tabifiedDockWidgets(dock))
                tabs << other->objectName();
            tabs.sort();
            out << QStringLiteral("%1 %2 %3 %4")
                       .arg(dock->objectName())
                       .arg(dock->isHidden())
                       .arg(w.dockWidgetArea(dock))
                       .arg(tabs.join(QLatin1Char(',')));
        }
        out.sort();
        return out;
    };
    const QStringList docksBefore = docks();
    // The servo's label size on screen: canvas pixels max(11, 8 / scale) (servopainter.cpp) times
    // the text scale, times the canvas's scale into the widget.
    const auto servoTextPixels = [](const hsui::ServoView& view) {
        const double scale = view.canvasToWidget().m11();
        return std::max(11.0, 8.0 / scale) * view.textScale() * scale;
    };
    auto* normalServo = w.findChild<hsui::ServoView*>();
    QVERIFY(normalServo);
    const double normalServoText = servoTextPixels(*normalServo);

    hsui::PresentMode& present = w.presentMode();
    present.action()->trigger();
    QVERIFY(present.active());
    auto* servo = w.findChild<hsui::ServoView*>();
    QVERIFY(servo);
    // The servo large (a third of the width or more), the other docks gone, one plot, large fonts.
    QTRY_VERIFY2(servo->width() >= size.width() / 3, qPrintable(QString::number(servo->width())));
    // Its labels at least 1.5 times their size in the tab.
    QCOMPARE(servo->textScale(), hsui::PresentMode::servoTextScale);
    QTRY_VERIFY2(
        servoTextPixels(*servo) >= 1.5 * normalServoText,
        qPrintable(QStringLiteral("%1 px against %2 px in the tab").arg(servoTextPixels(*servo)).arg(normalServoText)));
    for (QDockWidget* dock : w.findChildren<QDockWidget*>()) {
        const bool kept =
            dock->objectName() == QLatin1String("servo") || dock->objectName() == QLatin1String("friction");
        QCOMPARE(dock->isVisible(), kept);
        if (kept)
            QVERIFY(QRect(QPoint(0, 0), w.size()).contains(dock->geometry()));
    }
    QVERIFY(!w.statusBar()->isVisible());
    QCOMPARE(w.font().pointSizeF(), normalPoint * hsui::PresentMode::fontScale);
    hsui::PlotPanel& plots = w.plotPanel();
    for (int i = 0; i < hsui::PlotPanel::plotCount; ++i)
        QCOMPARE(plots.chart(i)->isVisible(), i == 0);
    QCOMPARE(plots.chart(0)->fontScale(), hsui::PresentMode::fontScale);
    // The plot and the driving force have room for their curves.
    QTRY_VERIFY2(plots.chart(0)->plotAreaRect().height() >= size.height() / 5,
                 qPrintable(QStringLiteral("%1 in %2, friction %3")
                                .arg(plots.chart(0)->plotAreaRect().height())
                                .arg(plots.height())
                                .arg(w.frictionViews().height())));
    // (waited for: the docks take their sizes in a later pass of the event loop)
    QTRY_VERIFY2(w.frictionViews().drivingPlotArea().height() >= size.height() / 8,
                 qPrintable(QStringLiteral("F_d plot %1 px high").arg(w.frictionViews().drivingPlotArea().height())));
    // Every text of the friction views fits its label (one line, or wrapped within its width).
    for (QLabel* label : w.frictionViews().findChildren<QLabel*>())
        if (label->isVisible() && !label->text().isEmpty()) {
            const bool fits = label->wordWrap() ? label->heightForWidth(label->width()) <= label->height() + 1
                                                : label->sizeHint().width() <= label->width() + 1;
            QVERIFY2(fits, qPrintable(label->text()));
        }
    // Another plot on request.
    present.setPlot(2);
    QVERIFY(plots.chart(2)->isVisible() && !plots.chart(0)->isVisible());

    // Esc: everything as it was.
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QTest::keyClick(&w, Qt::Key_Escape);
    QVERIFY(!present.active());
    QVERIFY(!present.action()->isChecked());
    QCOMPARE(w.font().pointSizeF(), normalPoint);
    QCOMPARE(docks(), docksBefore);
    QVERIFY(w.statusBar()->isVisible());
    for (int i = 0; i < hsui::PlotPanel::plotCount; ++i)
        QCOMPARE(plots.chart(i)->isVisible(), true);
    QCOMPARE(plots.chart(0)->fontScale(), 1.0);
    QCOMPARE(servo->textScale(), 1.0);
}

QTEST_MAIN(TestGuiPresent)
#include "tst_gui_present.moc"
