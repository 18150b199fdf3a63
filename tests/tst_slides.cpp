// Slide-ready exports (render/slide.hpp, animation.hpp): a slide has the asked size in pixels
// (or cm at a DPI), shows the views asked for and not the others (the servo's supply colour only
// where the servo is drawn; one plot panel per signal, two for friction), the caption lists the
// parameters that differ from the preset and only those, in the units asked for; PNG, SVG and PDF
// encode; bad sizes, DPIs, views and ranges are refused with a message naming the value. An
// animation gives the asked number of frames (PNG files that decode, of the asked size, the cursor
// moving from frame to frame), writes nothing when cancelled, and through ffmpeg an MP4 whose frame
// count ffprobe confirms (skipped only when ffmpeg is not installed).
#include "animation.hpp"
#include "figurestyle.hpp"
#include "image_support.hpp"
#include "servomaps.hpp"
#include "slide.hpp"
#include "simulator.hpp"
#include "units.hpp"

#include <QDir>
#include <QFileInfo>
#include <QGuiApplication>
#include <QImage>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
#include <atomic>
#include <vector>

namespace {

std::vector<hs::Sample> defaultRun(double duration = 60)
{
    hs::Simulator sim(hs::Parameters{});
    std::vector<hs::Sample> samples;
    const hs::AdvanceResult r = sim.runTo(duration, samples);
    return r.status == hs::AdvanceStatus::Ok ? samples : std::vector<hs::Sample>{};
}

hsui::Slide slideOf(const std::vector<hs::Sample>& run, const hsui::SlideViews& views)
{
    hsui::Slide slide;
    slide.title = QStringLiteral("Title");
    slide.caption = QStringLiteral("Caption");
    hsui::setViews(slide, views);
    slide.figure.curves.push_back({QString(), run});
    slide.figure.window = hsui::TimeWindow{run.front().t, run.back().t};
    slide.servoRun = run;
    slide.servoTime = run.back().t;
    return slide;
}

// A small animation of the four plots of `run` to `target` at `speed`.
hsui::AnimationRequest smallRequest(const std::vector<hs::Sample>& run, const QString& target, double speed)
{
    hsui::AnimationRequest request;
    request.slide = slideOf(run, {});
    request.size = QSize(320, 180);
    request.speed = speed;
    request.target = target;
    request.format = hsui::animationFormatOf(target);
    return request;
}

// Pixels of exactly this colour inside rect.
int countColour(const QImage& image, const QRect& rect, QColor colour)
{
    int n = 0;
    const QRect r = rect & image.rect();
    for (int y = r.top(); y <= r.bottom(); ++y)
        for (int x = r.left(); x <= r.right(); ++x)
            n += QColor(image.pixel(x, y)) == colour;
    return n;
}

using hstest::countNear;

// The servo's supply pressure colour (its supply lines and the spool's outer chambers).
QColor supplyColour()
{
    const hsui::servo::Rgb c = hsui::servo::pressureColour(1.0, false).rgb;
    return QColor(c.r, c.g, c.b);
}

} // namespace

class TestSlides : public QObject {
    Q_OBJECT
private slots:
    void viewsShown_data();
    void viewsShown();
    void sizesInCentimetres();
    void badInputRefused();
    void captionListsDifferences();
    void encodings();
    void longTitleWraps();
    void rangeKinds();
    void animationFrames();
    void animationCancelled();
    void animationMp4();
    void ffmpegMissingMessage();
    void frameStateAcrossAnEvent();
};

void TestSlides::viewsShown_data()
{
    QTest::addColumn<QString>("views");
    QTest::addColumn<bool>("servo");
    QTest::addColumn<int>("panels");
    QTest::addColumn<QSize>("size");
    QTest::newRow("servo and four plots") << "servo,v,y,p1,p2" << true << 4 << QSize(1280, 720);
    QTest::newRow("plots only") << "v,y,p1,p2" << false << 4 << QSize(1600, 1000);
    QTest::newRow("servo only") << "servo" << true << 0 << QSize(800, 800);
    QTest::newRow("friction adds F_f and F_d") << "servo,v,friction" << true << 3 << QSize(1280, 720);
    QTest::newRow("one plot, small") << "p1" << false << 1 << QSize(320, 200);
}

void TestSlides::viewsShown()
{
    QFETCH(QString, views);
    QFETCH(bool, servo);
    QFETCH(int, panels);
    QFETCH(QSize, size);
    const std::vector<hs::Sample> run = defaultRun();
    QVERIFY(!run.empty());
    std::string error;
    const std::optional<hsui::SlideViews> chosen = hsui::parseViews(views, error);
    QVERIFY2(chosen, error.c_str());
    QCOMPARE(chosen->servo, servo);
    QCOMPARE(static_cast<int>(chosen->panels.size()), panels);
    const hsui::Slide slide = slideOf(run, *chosen);
    const QImage image = hsui::renderSlide(slide, size);
    QCOMPARE(image.size(), size);
    const hsui::SlideLayout layout = hsui::layoutSlide(slide, size);
    QCOMPARE(static_cast<int>(layout.figure.panels.size()), panels);
    // The servo's supply colour where the servo is, and nowhere when it is not asked for.
    const int supply = countColour(image, image.rect(), supplyColour());
    if (servo) {
        QVERIFY(supply > 50);
        QCOMPARE(countColour(image, layout.servo.toAlignedRect(), supplyColour()), supply);
    } else {
        QCOMPARE(supply, 0);
        QVERIFY(layout.servo.isEmpty());
    }
    // Each plot panel inside the page, to the right of the servo, and with its curve's colour.
    for (std::size_t p = 0; p < layout.figure.panels.size(); ++p) {
        const QRectF panel = layout.figure.panels[p];
        QVERIFY(QRectF(QPointF(0, 0), QSizeF(size)).contains(panel));
        if (servo)
            QVERIFY(panel.left() >= layout.servo.right());
        QVERIFY(countNear(image, panel.toAlignedRect(), hsui::style::signalColor(chosen->panels[p])) > 10);
    }
    // The title at the top and the caption at the bottom of the page.
    QVERIFY(layout.title.top() < 40 * layout.scale + 1);
    QVERIFY(layout.caption.bottom() <= size.height());
    QVERIFY(layout.caption.top() > size.height() * 0.8);
}

void TestSlides::sizesInCentimetres()
{
    std::string error;
    // 25.4 cm at 100 DPI is 1000 pixels; 10 x 5 cm at 300 DPI is 1181 x 591.
    QCOMPARE(*hsui::pixelsOf(25.4, 12.7, true, 100, error), QSize(1000, 500));
    QCOMPARE(*hsui::pixelsOf(10, 5, true, 300, error), QSize(1181, 591));
    QCOMPARE(*hsui::pixelsOf(1280, 720, false, 0, error), QSize(1280, 720)); // the DPI plays no part in pixels
    // An exported PDF page of 10 x 5 cm at 300 DPI: the PDF's page box in points (72 per inch).
    const std::vector<hs::Sample> run = defaultRun(20);
    const QByteArray pdf = hsui::encodeSlide(slideOf(run, {}), QSize(1181, 591), hsui::FigureFormat::Pdf, 300);
    QVERIFY(pdf.startsWith("%PDF"));
    const qsizetype box = pdf.indexOf("/MediaBox [0 0 ");
    QVERIFY(box >= 0);
    const QList<QByteArray> sides = pdf.mid(box + 15, 40).split(']').front().split(' ');
    QVERIFY(sides.size() == 2);
    QVERIFY2(std::abs(sides[0].toDouble() - 1181 * 72.0 / 300) < 1,
             sides[0].constData()); // 10 cm = 283.5 pt (Qt writes whole points)
    QVERIFY2(std::abs(sides[1].toDouble() - 591 * 72.0 / 300) < 1, sides[1].constData());
}

void TestSlides::badInputRefused()
{
    std::string error;
    QVERIFY(!hsui::pixelsOf(0, 720, false, 96, error));
    QVERIFY2(QString::fromStdString(error).contains(QStringLiteral("64 to 8000 pixels")), error.c_str());
    error.clear();
    QVERIFY(!hsui::pixelsOf(10, 5, true, 0, error));
    QVERIFY2(QString::fromStdString(error).startsWith(QStringLiteral("DPI 0 is out of range")), error.c_str());
    error.clear();
    QVERIFY(!hsui::parseViews(QStringLiteral("servo,torque"), error));
    QVERIFY2(QString::fromStdString(error).contains(QStringLiteral("unknown view 'torque'")), error.c_str());
    QVERIFY(QString::fromStdString(error).contains(QStringLiteral("servo, v, y, p1, p2, friction")));
    error.clear();
    QVERIFY(!hsui::parseViews(QStringLiteral(""), error));
    QVERIFY2(QString::fromStdString(error).startsWith(QStringLiteral("no view")), error.c_str());
}

void TestSlides::captionListsDifferences()
{
    hs::Parameters preset;
    hs::Parameters p = preset;
    p.mass = 2;
    p.coulomb = 0.1;
    const QString caption = hsui::parameterCaption(p, preset, QStringLiteral("default"), {});
    QCOMPARE(caption, QStringLiteral("Differs from preset default: M = 2, f_c = 0.1"));
    QCOMPARE(hsui::parameterCaption(preset, preset, QStringLiteral("fig05"), {}),
             QStringLiteral("Parameters of preset fig05"));
    QVERIFY(hsui::parameterCaption(p, hs::Parameters{}, QString(), {})
                .startsWith(QStringLiteral("No preset; differs from the defaults: M = 2")));
    // In physical units: the mass in kg.
    const hs::Scales scales = hs::computeScales(hs::PhysicalBase{});
    hsui::FigureUnits physical;
    physical.factorOf = [scales](hs::PhysicalDim d) { return scales.factor(d); };
    physical.unitOf = [](hs::PhysicalDim d) {
        return d == hs::PhysicalDim::None ? QString() : QString::fromUtf8(hs::physicalUnit(d).data());
    };
    const QString shown = hsui::parameterCaption(p, preset, QStringLiteral("default"), physical);
    QVERIFY2(shown.contains(QStringLiteral(" kg")) && shown.contains(QStringLiteral(" N")), qPrintable(shown));
    // A choice is named.
    p = preset;
    p.input = hs::InputKind::Step;
    QVERIFY(hsui::parameterCaption(p, preset, QStringLiteral("default"), {}).contains(QStringLiteral("= step")));
}

void TestSlides::encodings()
{
    const std::vector<hs::Sample> run = defaultRun(20);
    hsui::Slide slide = slideOf(
        run, *[] {
            std::string e;
            return hsui::parseViews(QStringLiteral("servo,v"), e);
        }());
    slide.caption = QStringLiteral("Differs from preset default: M = 2");
    const QByteArray png = hsui::encodeSlide(slide, QSize(640, 360), hsui::FigureFormat::Png);
    QImage image;
    QVERIFY(image.loadFromData(png, "PNG"));
    QCOMPARE(image.size(), QSize(640, 360));
    const QByteArray svg = hsui::encodeSlide(slide, QSize(640, 360), hsui::FigureFormat::Svg);
    QVERIFY(svg.contains("<svg"));
    QVERIFY(svg.contains("Differs from preset default: M = 2")); // text as text
    QVERIFY(svg.contains("SLIPPING") || svg.contains("STUCK"));  // the servo's state, as vectors and text
    QVERIFY(hsui::encodeSlide(slide, QSize(640, 360), hsui::FigureFormat::Pdf).startsWith("%PDF"));
    QCOMPARE(hsui::formatOfSuffix(QStringLiteral("a/b.PDF")), std::optional(hsui::FigureFormat::Pdf));
    QVERIFY(!hsui::formatOfSuffix(QStringLiteral("b.jpg")));
}

void TestSlides::longTitleWraps()
{
    // A title longer than the page is wide wraps onto a second line (every word in the SVG, no
    // ellipsis), the panels move down to make room; a far longer one ends in an ellipsis on the
    // second line, and nothing is drawn over the plots.
    const std::vector<hs::Sample> run = defaultRun(20);
    hsui::Slide slide = slideOf(
        run, *[] {
            std::string e;
            return hsui::parseViews(QStringLiteral("v"), e);
        }());
    const QSize size(640, 360);
    const hsui::SlideLayout one = hsui::layoutSlide(slide, size);
    const QStringList words = {"Stick-slip", "under",   "a",         "slow",  "sine:",    "the",
                               "piston",     "sticks",  "at",        "every", "reversal", "while",
                               "both",       "chamber", "pressures", "keep",  "building", "up"};
    slide.title = words.join(QLatin1Char(' '));
    const hsui::SlideLayout two = hsui::layoutSlide(slide, size);
    QVERIFY2(two.title.height() > 1.8 * one.title.height(),
             qPrintable(QStringLiteral("%1 vs %2").arg(two.title.height()).arg(one.title.height())));
    QVERIFY(two.title.height() < 2.6 * one.title.height());
    QVERIFY(two.figure.panels.front().top() >= two.title.bottom());
    const QByteArray svg = hsui::encodeSlide(slide, size, hsui::FigureFormat::Svg);
    for (const QString& word : words)
        QVERIFY2(svg.contains(word.toUtf8()), qPrintable(word));
    QVERIFY(!svg.contains("\u2026"));
    QStringList many;
    for (int i = 0; i < 8; ++i)
        many += words;
    slide.title = many.join(QLatin1Char(' '));
    const hsui::SlideLayout cut = hsui::layoutSlide(slide, size);
    QCOMPARE(cut.title.height(), two.title.height());
    QVERIFY(hsui::encodeSlide(slide, size, hsui::FigureFormat::Svg).contains("\u2026"));
}

void TestSlides::rangeKinds()
{
    hs::Parameters sine;
    std::string error;
    const hsui::TimeWindow shown{10, 20};
    hsui::SlideRange range;
    QCOMPARE(*hsui::slideRange(range, sine, 0, 100, shown, error), shown);
    range.kind = hsui::RangeKind::LastCycles;
    range.cycles = 1;
    const hsui::TimeWindow cycle = *hsui::slideRange(range, sine, 0, 100, shown, error);
    QCOMPARE(cycle.t1, 100.0);
    QVERIFY(std::abs(cycle.length() - 2 * 3.14159265358979 / sine.omega) < 1e-9);
    range.kind = hsui::RangeKind::Between;
    range.from = 5;
    range.to = 30;
    QCOMPARE(*hsui::slideRange(range, sine, 0, 100, shown, error), (hsui::TimeWindow{5, 30}));
    range.to = 5;
    QVERIFY(!hsui::slideRange(range, sine, 0, 100, shown, error));
    QVERIFY2(QString::fromStdString(error).contains(QStringLiteral("after the start")), error.c_str());
    hs::Parameters step;
    step.input = hs::InputKind::Step;
    range.kind = hsui::RangeKind::LastCycles;
    QVERIFY(!hsui::slideRange(range, step, 0, 100, shown, error));
    QVERIFY2(QString::fromStdString(error).contains(QStringLiteral("sine input")), error.c_str());
}

void TestSlides::animationFrames()
{
    const std::vector<hs::Sample> run = defaultRun(40);
    QTemporaryDir dir;
    hsui::AnimationRequest request;
    request.slide = slideOf(
        run, *[] {
            std::string e;
            return hsui::parseViews(QStringLiteral("servo,v,y"), e);
        }());
    request.slide.cursor = true;
    request.slide.figure.window = hsui::TimeWindow{10, 30};
    request.size = QSize(480, 270);
    request.fps = 12;
    request.speed = 10; // 20 time units in 2 s of video: 24 frames
    request.target = dir.filePath(QStringLiteral("frames"));
    std::vector<int> progress;
    const hsui::AnimationResult result =
        hsui::exportAnimation(request, [&](int done, int) { progress.push_back(done); });
    QVERIFY2(result.ok, result.message.c_str());
    QCOMPARE(result.frames, 24);
    QCOMPARE(progress.size(), std::size_t(24));
    QCOMPARE(progress.back(), 24);
    const QStringList files = QDir(request.target).entryList(QDir::Files, QDir::Name);
    QCOMPARE(files.size(), 24);
    QCOMPARE(files.front(), QStringLiteral("frame_00000.png"));
    QCOMPARE(files.back(), QStringLiteral("frame_00023.png"));
    // No temporary left beside the target.
    QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
             QStringList{QStringLiteral("frames")});
    // Each frame decodes at the asked size; the cursor moves: the column of frame k's cursor is
    // dark in frame k and not in frame 0.
    const hsui::SlideLayout layout = hsui::layoutSlide(request.slide, request.size);
    const QImage first(QDir(request.target).filePath(files.front()));
    const QImage last(QDir(request.target).filePath(files.back()));
    QCOMPARE(first.size(), request.size);
    QCOMPARE(last.size(), request.size);
    QVERIFY(first != last);
    const QRectF panel = layout.figure.panels[1];
    const int x = qRound(layout.figure.xAt(hsui::frameTime(request, 23)));
    const auto darkIn = [&](const QImage& image) {
        int n = 0;
        for (int y = qRound(panel.top()) + 2; y < qRound(panel.bottom()) - 2; ++y)
            n += std::min({qGray(image.pixel(x - 1, y)), qGray(image.pixel(x, y)), qGray(image.pixel(x + 1, y))}) < 110;
        return n;
    };
    QVERIFY(darkIn(last) > panel.height() * 0.6);
    QVERIFY(darkIn(first) < panel.height() * 0.3);

    // A second, shorter export into the same folder replaces the frames and drops the extra ones.
    request.fps = 6;
    QVERIFY(hsui::exportAnimation(request).ok);
    QCOMPARE(QDir(request.target).entryList(QDir::Files).size(), 12);
}

void TestSlides::animationCancelled()
{
    const std::vector<hs::Sample> run = defaultRun(40);
    QTemporaryDir dir;
    hsui::AnimationRequest request = smallRequest(run, dir.filePath(QStringLiteral("frames")), 1);
    std::atomic<bool> cancel{false};
    const hsui::AnimationResult result = hsui::exportAnimation(
        request, [&](int done, int) { cancel = done >= 3; }, &cancel);
    QVERIFY(!result.ok);
    QVERIFY(result.cancelled);
    QVERIFY(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot).isEmpty());
    // Bad requests name what is wrong.
    request.fps = 0;
    QVERIFY(QString::fromStdString(hsui::exportAnimation(request).message).contains(QStringLiteral("frame rate 0")));
}

void TestSlides::animationMp4()
{
    if (hsui::ffmpegPath().isEmpty())
        QSKIP("ffmpeg is not installed");
    const std::vector<hs::Sample> run = defaultRun(40);
    QTemporaryDir dir;
    hsui::AnimationRequest request;
    request.slide = slideOf(run, {true, {"v"}});
    request.slide.figure.window = hsui::TimeWindow{0, 30};
    request.size = QSize(321, 181); // odd sides: padded to even for H.264
    request.fps = 10;
    request.speed = 10; // 30 frames
    for (const char* name : {"a.mp4", "a.gif"}) {
        request.target = dir.filePath(QString::fromLatin1(name));
        request.format = hsui::animationFormatOf(request.target);
        const hsui::AnimationResult result = hsui::exportAnimation(request);
        QVERIFY2(result.ok, result.message.c_str());
        QVERIFY(QFileInfo(request.target).size() > 1000);
        const QString ffprobe = QStandardPaths::findExecutable(QStringLiteral("ffprobe"));
        if (ffprobe.isEmpty())
            continue;
        QProcess probe;
        probe.start(ffprobe, {QStringLiteral("-v"), QStringLiteral("error"), QStringLiteral("-count_frames"),
                              QStringLiteral("-select_streams"), QStringLiteral("v:0"), QStringLiteral("-show_entries"),
                              QStringLiteral("stream=nb_read_frames,width,height"), QStringLiteral("-of"),
                              QStringLiteral("csv=p=0"), request.target});
        QVERIFY(probe.waitForFinished(60000));
        const QString line = QString::fromUtf8(probe.readAllStandardOutput()).trimmed();
        QCOMPARE(line, QString::fromLatin1(name).endsWith(QLatin1String("mp4")) ? QStringLiteral("322,182,30")
                                                                                : QStringLiteral("321,181,30"));
    }
    QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot).size(), 2);
}

void TestSlides::ffmpegMissingMessage()
{
    // Without ffmpeg on PATH, MP4 is refused with the plain message and no file.
    const QByteArray path = qgetenv("PATH");
    qputenv("PATH", "/nonexistent");
    const std::vector<hs::Sample> run = defaultRun(20);
    QTemporaryDir dir;
    const hsui::AnimationRequest request = smallRequest(run, dir.filePath(QStringLiteral("a.mp4")), 10);
    const hsui::AnimationResult result = hsui::exportAnimation(request);
    qputenv("PATH", path);
    QVERIFY(!result.ok);
    QCOMPARE(QString::fromStdString(result.message), QString::fromLatin1(hsui::ffmpegMissingMessage));
    QVERIFY(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot).isEmpty());
}

void TestSlides::frameStateAcrossAnEvent()
{
    // Within one mode the frame's state is the blend of the samples around it; across a breakaway
    // (stuck, F_f = 0.08, then slipping, F_f = f_c = 0.18) it is the nearer sample, never a
    // slipping state with a friction between the two.
    hs::Sample a, b, c;
    a.t = 0;
    a.motion = hs::Motion::Stuck;
    a.friction = 0.08;
    a.p1 = 0.5;
    b.t = 1;
    b.motion = hs::Motion::SlipForward;
    b.friction = 0.18;
    b.p1 = 0.6;
    b.v = 0.2;
    c = b;
    c.t = 2;
    c.p1 = 0.7;
    c.v = 0.4;
    const std::vector<hs::Sample> run{a, b, c};
    const hs::Sample early = hsui::sampleAt(run, 0.4);
    QCOMPARE(early.motion, hs::Motion::Stuck);
    QCOMPARE(early.friction, 0.08);
    QCOMPARE(early.p1, 0.5);
    const hs::Sample late = hsui::sampleAt(run, 0.6);
    QCOMPARE(late.motion, hs::Motion::SlipForward);
    QCOMPARE(late.friction, 0.18);
    const hs::Sample within = hsui::sampleAt(run, 1.5);
    QCOMPARE(within.p1, 0.65);
    QCOMPARE(within.v, 0.3);
    QCOMPARE(within.t, 1.5);
}

QTEST_MAIN(TestSlides)
#include "tst_slides.moc"
