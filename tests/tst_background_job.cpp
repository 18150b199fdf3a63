// BackgroundJob (ui/sim/backgroundjob.hpp), headless and without widgets: the outcome arrives on
// the GUI thread, progress in order and at its rate, Cancel stops a long job promptly and says so,
// an exception becomes an error value, a job destroyed while it runs (or with its outcome queued)
// neither crashes nor delivers, and a second start is refused while restart() abandons the first
// run. Every wait is on state (QTRY_*, std::atomic::wait), never a sleep. Clean under
// ThreadSanitizer (see docs/testing.md).
#include "sim/backgroundjob.hpp"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QTest>
#include <QThread>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

using hsui::BackgroundJob;
using hsui::JobOutcome;
using hsui::ProgressRate;

namespace {

// A work that goes on until it is cancelled, telling that it has begun.
int untilCancelled(BackgroundJob::Control& job, std::atomic<bool>& begun)
{
    begun.store(true);
    begun.notify_all();
    int rounds = 0;
    while (!job.cancelled())
        ++rounds;
    return rounds;
}

} // namespace

class TestBackgroundJob : public QObject {
    Q_OBJECT
private slots:
    void outcomeArrivesOnTheGuiThread();
    void progressArrivesInOrderBeforeTheOutcome();
    void progressRates();
    void cancelStopsALongJobPromptly();
    void exceptionBecomesAnError();
    void destroyedWhileRunningDeliversNothing();
    void destroyedWithItsOutcomeQueuedDeliversNothing();
    void secondStartIsRefusedAndRestartAbandonsTheFirst();
    void doneMayStartTheNextRun();
};

void TestBackgroundJob::outcomeArrivesOnTheGuiThread()
{
    BackgroundJob job;
    QThread* workThread = nullptr;
    QThread* doneThread = nullptr;
    std::optional<int> value;
    QVERIFY(job.start(
        [&workThread](BackgroundJob::Control&) {
            workThread = QThread::currentThread();
            return 42;
        },
        [&](JobOutcome<int> outcome) {
            doneThread = QThread::currentThread();
            QVERIFY(!job.running()); // idle again inside done
            value = outcome.value;
            QVERIFY(!outcome.cancelled);
            QVERIFY(outcome.error.isEmpty());
            QVERIFY(outcome.seconds >= 0);
        }));
    QVERIFY(job.running());
    QTRY_VERIFY(value.has_value());
    QCOMPARE(*value, 42);
    QCOMPARE(doneThread, QCoreApplication::instance()->thread());
    QVERIFY(workThread != doneThread);
    QVERIFY(!job.running());
}

void TestBackgroundJob::progressArrivesInOrderBeforeTheOutcome()
{
    BackgroundJob job;
    std::vector<int> seen; // progress values, then -1 for the outcome
    QThread* progressThread = nullptr;
    job.start(
        [&seen, &progressThread](BackgroundJob::Control& control) {
            for (int i = 0; i < 500; ++i) {
                control.progress(static_cast<std::uint64_t>(i), 500, [&seen, &progressThread, i] {
                    progressThread = QThread::currentThread();
                    seen.push_back(i);
                });
                if (i % 100 == 0)
                    control.post([&seen] { seen.push_back(1000); }); // a plain post keeps its place too
            }
            return 7;
        },
        [&seen](JobOutcome<int> outcome) { seen.push_back(-*outcome.value); });
    QTRY_COMPARE(seen.size(), std::size_t(506));
    QCOMPARE(progressThread, QCoreApplication::instance()->thread());
    std::vector<int> expected;
    for (int i = 0; i < 500; ++i) {
        expected.push_back(i);
        if (i % 100 == 0)
            expected.push_back(1000);
    }
    expected.push_back(-7);
    QCOMPARE(seen, expected);
}

void TestBackgroundJob::progressRates()
{
    // In thousandths: 10,000 reports make 1,000 deliveries, one per change, in order.
    {
        BackgroundJob job(ProgressRate{.perMille = true});
        std::vector<int> permille;
        bool done = false;
        job.start(
            [&permille](BackgroundJob::Control& control) {
                for (std::uint64_t i = 0; i < 10'000; ++i)
                    control.progress(i, 10'000,
                                     [&permille, p = BackgroundJob::permille(i, 10'000)] { permille.push_back(p); });
                return 0;
            },
            [&done](JobOutcome<int>) { done = true; });
        QTRY_VERIFY(done);
        QCOMPARE(permille.size(), std::size_t(1000));
        for (std::size_t k = 0; k < permille.size(); ++k)
            QCOMPARE(permille[k], static_cast<int>(k));
    }
    // At most every hour: only the first of many reports goes.
    {
        BackgroundJob job(ProgressRate{.interval = std::chrono::hours(1)});
        int delivered = 0;
        bool done = false;
        job.start(
            [&delivered](BackgroundJob::Control& control) {
                for (std::uint64_t i = 0; i < 10'000; ++i)
                    control.progress(i, 10'000, [&delivered] { ++delivered; });
                return 0;
            },
            [&done](JobOutcome<int>) { done = true; });
        QTRY_VERIFY(done);
        QCOMPARE(delivered, 1);
        // A new run reports at once again.
        done = false;
        job.start(
            [&delivered](BackgroundJob::Control& control) {
                control.progress(0, 1, [&delivered] { ++delivered; });
                return 0;
            },
            [&done](JobOutcome<int>) { done = true; });
        QTRY_VERIFY(done);
        QCOMPARE(delivered, 2);
    }
    QCOMPARE(BackgroundJob::permille(0, 0), 1000);
    QCOMPARE(BackgroundJob::permille(1, 3), 333);
}

void TestBackgroundJob::cancelStopsALongJobPromptly()
{
    BackgroundJob job;
    std::atomic<bool> begun{false};
    std::optional<JobOutcome<int>> outcome;
    job.start([&begun](BackgroundJob::Control& control) { return untilCancelled(control, begun); },
              [&outcome](JobOutcome<int> o) { outcome = std::move(o); });
    begun.wait(false);
    QVERIFY(job.running());
    QElapsedTimer clock;
    clock.start();
    job.cancel();
    QTRY_VERIFY(outcome.has_value());
    QVERIFY2(clock.elapsed() < 2000, qPrintable(QString::number(clock.elapsed())));
    QVERIFY(outcome->ok());
    QVERIFY(outcome->cancelled);
    QVERIFY(!job.running());

    // The next run starts with the flag down.
    outcome.reset();
    job.start(
        [](BackgroundJob::Control& control) { return control.cancelled() || control.cancelFlag()->load() ? 1 : 0; },
        [&outcome](JobOutcome<int> o) { outcome = std::move(o); });
    QTRY_VERIFY(outcome.has_value());
    QCOMPARE(*outcome->value, 0);
    QVERIFY(!outcome->cancelled);
}

void TestBackgroundJob::exceptionBecomesAnError()
{
    BackgroundJob job;
    std::optional<JobOutcome<int>> outcome;
    job.start([](BackgroundJob::Control&) -> int { throw std::runtime_error("no such file: x.csv"); },
              [&outcome](JobOutcome<int> o) { outcome = std::move(o); });
    QTRY_VERIFY(outcome.has_value());
    QVERIFY(!outcome->ok());
    QCOMPARE(outcome->error, QStringLiteral("no such file: x.csv"));

    outcome.reset();
    job.start([](BackgroundJob::Control&) -> int { throw 3; },
              [&outcome](JobOutcome<int> o) { outcome = std::move(o); });
    QTRY_VERIFY(outcome.has_value());
    QVERIFY(!outcome->ok());
    QCOMPARE(outcome->error, QStringLiteral("unknown exception"));
}

void TestBackgroundJob::destroyedWhileRunningDeliversNothing()
{
    auto delivered = std::make_shared<std::atomic<int>>(0);
    std::atomic<bool> begun{false};
    {
        auto job = std::make_unique<BackgroundJob>();
        job->start(
            [&begun, delivered](BackgroundJob::Control& control) {
                const int rounds = untilCancelled(control, begun);
                control.post([delivered] { ++*delivered; }); // after the cancel: must not arrive
                return rounds;
            },
            [delivered](JobOutcome<int>) { ++*delivered; });
        begun.wait(false);
        job.reset(); // cancels and joins
    }
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
    QCOMPARE(delivered->load(), 0);
}

void TestBackgroundJob::destroyedWithItsOutcomeQueuedDeliversNothing()
{
    int delivered = 0;
    std::atomic<bool> returned{false};
    auto job = std::make_unique<BackgroundJob>();
    job->start(
        [&returned](BackgroundJob::Control& control) {
            control.post([] {});
            returned.store(true);
            returned.notify_all();
            return 1;
        },
        [&delivered](JobOutcome<int>) { ++delivered; });
    returned.wait(false); // no event is processed meanwhile: the calls stay queued
    job.reset();
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
    QCOMPARE(delivered, 0);
}

void TestBackgroundJob::secondStartIsRefusedAndRestartAbandonsTheFirst()
{
    BackgroundJob job;
    std::atomic<bool> begun{false};
    std::vector<QString> seen;
    job.start(
        [&begun](BackgroundJob::Control& control) {
            control.progress(0, 1, [] {});
            const int rounds = untilCancelled(control, begun);
            control.post([] {});
            return rounds;
        },
        [&seen](JobOutcome<int>) { seen.push_back(QStringLiteral("first")); });
    begun.wait(false); // its progress is queued, not delivered
    QVERIFY(!job.start([](BackgroundJob::Control&) { return 0; },
                       [&seen](JobOutcome<int>) { seen.push_back(QStringLiteral("refused")); }));
    QVERIFY(job.running());

    job.restart(
        [](BackgroundJob::Control& control) {
            control.post([] {});
            return 2;
        },
        [&seen](JobOutcome<int> o) {
            QVERIFY(!o.cancelled); // the first run's Cancel is not the second's
            seen.push_back(QStringLiteral("second %1").arg(*o.value));
        });
    QVERIFY(job.running());
    QTRY_VERIFY(!job.running());
    QCoreApplication::processEvents();
    QCOMPARE(seen, std::vector<QString>{QStringLiteral("second 2")});

    // stop() on an idle job, and twice, is harmless.
    job.stop();
    job.stop();
    QVERIFY(!job.running());
}

void TestBackgroundJob::doneMayStartTheNextRun()
{
    BackgroundJob job;
    std::vector<int> values;
    std::function<void(JobOutcome<int>)> chain = [&](JobOutcome<int> o) {
        values.push_back(*o.value);
        if (values.size() < 3)
            QVERIFY(job.start([n = *o.value](BackgroundJob::Control&) { return n + 1; }, chain));
    };
    job.start([](BackgroundJob::Control&) { return 1; }, chain);
    QTRY_COMPARE(values.size(), std::size_t(3));
    QCOMPARE(values, (std::vector<int>{1, 2, 3}));
}

QTEST_GUILESS_MAIN(TestBackgroundJob)
#include "tst_background_job.moc"
