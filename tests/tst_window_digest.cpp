// The incremental decimation of the scrolling window (WindowDigest) against the one-pass digest()
// of the same window computed afresh: the same points, ranges and shadings frame after frame,
// while samples arrive in chunks of any size, the ring buffer drops its oldest, the history is
// cleared and refilled with other values at the same times, and the column count changes; and a
// frame visits only the samples that arrived since the last. The sliding count of flagged samples
// (SlidingCount: the status bar's stuck fraction) against a count of the window afresh.
#include "plot/windowdigest.hpp"

#include <QTest>

#include <cmath>
#include <random>
#include <vector>

using hsui::Digest;
using hsui::DigestRequest;
using hsui::History;
using hsui::WindowDigest;

namespace {

double readV(const hs::Sample& s)
{
    return s.v;
}
double readY(const hs::Sample& s)
{
    return s.y;
}
bool stuck(const hs::Sample& s)
{
    return s.stuck();
}
bool cav1(const hs::Sample& s)
{
    return s.cavitating1;
}

// Sample i of a run: a velocity with fine structure, stuck runs of varying length, a rare flag.
hs::Sample sampleAt(std::size_t i, double dt, double phase)
{
    hs::Sample s;
    s.t = static_cast<double>(i) * dt;
    s.v = std::sin(0.37 * static_cast<double>(i) + phase) + 0.3 * std::sin(0.013 * static_cast<double>(i));
    s.y = std::cos(0.002 * static_cast<double>(i) + phase);
    s.motion = (i / 7) % 11 < 3 || (i / 600) % 5 == 0 ? hs::Motion::Stuck : hs::Motion::SlipForward;
    s.cavitating1 = i % 997 < 4;
    return s;
}

DigestRequest request(int columns)
{
    DigestRequest r;
    r.columns = columns;
    r.xFactor = 2.0;
    r.values = {readV, readY};
    r.yFactors = {1.5, 1.0};
    r.flags = {stuck, cav1};
    return r;
}

// digest() of the samples inside [t0, t1), with the sample before the window as the first point.
Digest reference(const History& h, const DigestRequest& r)
{
    Digest out;
    const std::size_t first = h.lowerBound(r.t0);
    hsui::digest(h, first, h.size(), r, out);
    if (first > 0) {
        const hs::Sample& s = h.at(first - 1);
        for (std::size_t j = 0; j < r.values.size(); ++j) {
            const double y = r.values[j](s) * r.yFactors[j];
            out.points[j].prepend(QPointF(s.t * r.xFactor, y));
            out.ranges[j].min = std::min(out.ranges[j].min, y);
            out.ranges[j].max = std::max(out.ranges[j].max, y);
        }
    }
    return out;
}

void compare(const Digest& got, const Digest& want, const QString& where)
{
    QCOMPARE(got.points.size(), want.points.size());
    for (std::size_t j = 0; j < got.points.size(); ++j) {
        QVERIFY2(got.points[j] == want.points[j], qPrintable(QStringLiteral("%1: signal %2: %3 points, want %4")
                                                                 .arg(where)
                                                                 .arg(j)
                                                                 .arg(got.points[j].size())
                                                                 .arg(want.points[j].size())));
        QCOMPARE(got.ranges[j].min, want.ranges[j].min);
        QCOMPARE(got.ranges[j].max, want.ranges[j].max);
    }
    QCOMPARE(got.shadings.size(), want.shadings.size());
    for (std::size_t f = 0; f < got.shadings.size(); ++f) {
        QVERIFY2(got.shadings[f].intervals.size() == want.shadings[f].intervals.size(),
                 qPrintable(QStringLiteral("%1: flag %2: %3 intervals, want %4")
                                .arg(where)
                                .arg(f)
                                .arg(got.shadings[f].intervals.size())
                                .arg(want.shadings[f].intervals.size())));
        for (std::size_t k = 0; k < got.shadings[f].intervals.size(); ++k) {
            QCOMPARE(got.shadings[f].intervals[k].from, want.shadings[f].intervals[k].from);
            QCOMPARE(got.shadings[f].intervals[k].to, want.shadings[f].intervals[k].to);
            QCOMPARE(got.shadings[f].weights[k], want.shadings[f].weights[k]);
        }
    }
}

} // namespace

class TestWindowDigest : public QObject {
    Q_OBJECT
private slots:
    void sameAsAFreshDigestFrameAfterFrame_data();
    void sameAsAFreshDigestFrameAfterFrame();
    void aFrameVisitsOnlyTheNewSamples();
    void slidingCountEqualsACountAfresh();
};

void TestWindowDigest::sameAsAFreshDigestFrameAfterFrame_data()
{
    QTest::addColumn<double>("window");
    QTest::addColumn<int>("columns");
    // Many samples per column (density shading), a few per column (runs), and near two per column.
    QTest::newRow("long window") << 400.0 << 300;
    QTest::newRow("short window") << 40.0 << 500;
    QTest::newRow("two per column") << 12.0 << 500;
}

void TestWindowDigest::sameAsAFreshDigestFrameAfterFrame()
{
    QFETCH(double, window);
    QFETCH(int, columns);
    History history(20000);
    WindowDigest incremental;
    std::mt19937 random(7);
    std::uniform_int_distribution<int> chunk(1, 900);
    const double dt = 0.0101234567; // never on a column boundary
    std::size_t next = 0;
    double phase = 0;
    for (int frame = 0; frame < 120; ++frame) {
        // Samples arrive in chunks; after frame 60 the run restarts with other values at the same
        // times (a reset), and from frame 90 on the plot is narrower.
        if (frame == 60) {
            history.clear();
            next = 0;
            phase = 1.0;
        }
        std::vector<hs::Sample> batch;
        for (int n = chunk(random); n > 0; --n)
            batch.push_back(sampleAt(next++, dt, phase));
        history.append(batch);
        DigestRequest r = request(frame >= 90 ? columns / 2 : columns);
        Digest got;
        incremental.update(history, window, r, got);
        const auto [t0, t1] = WindowDigest::window(history, window, r.columns);
        QCOMPARE(r.t0, t0);
        QCOMPARE(r.t1, t1);
        // The window ends with the newest sample's column (or at its length at the start), and
        // spans `window`.
        if (t0 > 0)
            QVERIFY(history.back().t < t1 && (t1 - history.back().t) <= window / r.columns * (1 + 1e-9));
        else
            QVERIFY(history.back().t < window * (1 + 1e-9));
        QVERIFY(std::abs((t1 - t0) - window) < 1e-9 * window);
        compare(got, reference(history, r), QStringLiteral("frame %1").arg(frame));
        if (QTest::currentTestFailed())
            return;
    }
    QVERIFY(history.dropped() > 0); // the ring buffer did drop its oldest samples
}

void TestWindowDigest::aFrameVisitsOnlyTheNewSamples()
{
    History history(200000);
    WindowDigest incremental;
    std::vector<hs::Sample> batch;
    for (std::size_t i = 0; i < 100000; ++i)
        batch.push_back(sampleAt(i, 0.01, 0));
    history.append(batch);
    DigestRequest r = request(800);
    Digest out;
    incremental.update(history, 500.0, r, out);
    QVERIFY(incremental.visited() >= 50000 - 2 && incremental.visited() <= 50000 + 2); // the window: 500 / 0.01
    batch.clear();
    for (std::size_t i = 100000; i < 100123; ++i)
        batch.push_back(sampleAt(i, 0.01, 0));
    history.append(batch);
    incremental.update(history, 500.0, r, out);
    QCOMPARE(incremental.visited(), std::size_t(123));
    incremental.update(history, 500.0, r, out);
    QCOMPARE(incremental.visited(), std::size_t(0));
}

void TestWindowDigest::slidingCountEqualsACountAfresh()
{
    // A small ring (it drops its oldest), chunks of any size, window changes, a clear and refill.
    History history(5000);
    hsui::SlidingCount count;
    std::mt19937 random(11);
    std::uniform_int_distribution<int> chunk(0, 1500);
    const double dt = 0.0101234567;
    std::size_t next = 0;
    double length = 20.0;
    for (int frame = 0; frame < 200; ++frame) {
        if (frame == 80) {
            history.clear();
            next = 0;
        }
        if (frame % 37 == 0)
            length = frame % 74 == 0 ? 35.0 : 12.5;
        std::vector<hs::Sample> samples;
        const int n = chunk(random);
        for (int k = 0; k < n; ++k)
            samples.push_back(sampleAt(next++, dt, frame >= 80 ? 1.0 : 0.0));
        history.append(samples);
        const auto got = count.update(history, length, stuck);
        std::size_t on = 0, total = 0;
        if (!history.empty())
            for (std::size_t i = history.lowerBound(history.back().t - length); i < history.size(); ++i, ++total)
                on += stuck(history.at(i)) ? 1 : 0;
        QVERIFY2(got.on == on && got.total == total, qPrintable(QStringLiteral("frame %1: %2 of %3, afresh %4 of %5")
                                                                    .arg(frame)
                                                                    .arg(got.on)
                                                                    .arg(got.total)
                                                                    .arg(on)
                                                                    .arg(total)));
    }
}

QTEST_APPLESS_MAIN(TestWindowDigest)
#include "tst_window_digest.moc"
