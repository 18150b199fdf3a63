// BackgroundJob: the one way the GUI runs a one-shot job off its thread (a sweep, a map, a fit and
// its profiles, a lesson step's verification, a measured file's reading, the CSV, report and
// animation exports). The work runs on a thread the job owns; what it reports and what it returns
// come back to the GUI thread as queued calls, in the order the work made them.
//
//   start(work, done)  work(Control&) -> R on the job's thread; done(JobOutcome<R>) on the GUI
//                      thread. An exception thrown by the work is caught there and comes back
//                      as JobOutcome::error (its what()), not as a crash. While a run goes on,
//                      start() refuses (false): the callers wait for the last run's outcome.
//   restart(work, done) stop() then start(): the run in progress is abandoned.
//   cancel()           sets the cancel flag the work polls (Control::cancelled(), or cancelFlag()
//                      handed to the model's APIs); the run still ends with its outcome, and
//                      JobOutcome::cancelled tells that Cancel was asked before it was delivered.
//   stop()             cancel, wait for the thread, and drop whatever the run has not delivered
//                      yet (its progress and its outcome): nothing of it reaches the GUI after.
//   ~BackgroundJob     stop(): a job is destroyed with its owner, and nothing is delivered after.
//
// Progress: Control::progress(done, total, show) posts `show` to the GUI thread when the job's
// ProgressRate lets it through (every report, a change of done / total in thousandths, or at
// most every interval); Control::post(call) posts any call unconditionally (a map's chunk of
// points, a sweep's estimate). Both may be called from any thread of the work.
//
// Threads: the only state the two sides share is the cancel flag (an atomic) and the queue of
// calls (under a std::mutex). A delivery is one item of the queue per posted event to a context
// object that lives on the GUI thread and dies with the job, so the queued calls keep their place
// among the GUI thread's other events, and a destroyed job drops them. Because the hand-over goes
// through a std::mutex and not through Qt's own (futex) locks, ThreadSanitizer sees it.
// Use a job from the thread that created it (the GUI thread). Its deliveries may destroy its owner
// with deleteLater, not with delete. Declare the job after the members its work reads, so that it
// is destroyed (and its thread joined) first.
//
// Not for the long-lived workers: the live simulation (SimController's worker, moved to a QThread
// with its own event loop and a stream of commands), the page warmer and the frozen curves
// (threads that live as long as their owner and take new requests as they come) are services, not
// runs with one outcome.
#pragma once

#include <QString>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <utility>

class QObject;

namespace hsui {

// What a run gave, on the GUI thread.
template <class R> struct JobOutcome {
    std::optional<R> value; // absent when the work threw
    QString error;          // then the exception's message
    bool cancelled = false; // cancel() was asked before the outcome was delivered
    double seconds = 0;     // the work's wall time on its thread
    bool ok() const { return value.has_value(); }
};

// How often Control::progress reaches the GUI thread (the first report always goes).
struct ProgressRate {
    bool perMille = false;                 // only when done / total in thousandths has changed
    std::chrono::milliseconds interval{0}; // at most this often
};

class BackgroundJob {
public:
    class Control;

    explicit BackgroundJob(ProgressRate rate = {});
    ~BackgroundJob();
    BackgroundJob(const BackgroundJob&) = delete;
    BackgroundJob& operator=(const BackgroundJob&) = delete;

    template <class Work, class Done> bool start(Work work, Done done);
    template <class Work, class Done> void restart(Work work, Done done)
    {
        stop();
        start(std::move(work), std::move(done));
    }
    void cancel() { m_cancel.store(true); }
    void stop();
    // From start() until its outcome is delivered (false again inside `done`).
    bool running() const { return m_running; }

    // done / total in thousandths (1000 when total is 0), as the export dialogs show it.
    static int permille(std::uint64_t done, std::uint64_t total)
    {
        return total ? static_cast<int>(1000 * done / total) : 1000;
    }

private:
    struct Call {
        virtual ~Call() = default;
        virtual void run() = 0;
    };
    template <class F> struct CallOf final : Call {
        explicit CallOf(F f) : m_f(std::move(f)) {}
        void run() override { m_f(); }
        F m_f;
    };
    class Context;

    void prepare();
    void push(std::unique_ptr<Call> call);
    bool progressDue(std::uint64_t done, std::uint64_t total);
    void deliverOne();

    ProgressRate m_rate;
    std::unique_ptr<QObject> m_context; // on the GUI thread: the receiver of every delivery
    std::mutex m_mutex;
    std::deque<std::unique_ptr<Call>> m_queue;                         // under m_mutex
    int m_reportedPermille = -1;                                       // under m_mutex
    std::optional<std::chrono::steady_clock::time_point> m_reportedAt; // under m_mutex
    std::atomic<bool> m_cancel{false};
    bool m_running = false; // GUI thread only
    std::jthread m_thread;
};

// What the work sees of its job (on the job's thread, or on threads of its own).
class BackgroundJob::Control {
public:
    bool cancelled() const { return m_job.m_cancel.load(); }
    // For the model's APIs that poll a flag (StudyOptions::cancel, BatchOptions::cancel, ...).
    const std::atomic<bool>* cancelFlag() const { return &m_job.m_cancel; }
    template <class F> void post(F call) const { m_job.push(std::make_unique<CallOf<F>>(std::move(call))); }
    template <class F> void progress(std::uint64_t done, std::uint64_t total, F show) const
    {
        if (m_job.progressDue(done, total))
            post(std::move(show));
    }

private:
    friend class BackgroundJob;
    explicit Control(BackgroundJob& job) : m_job(job) {}
    BackgroundJob& m_job;
};

template <class Work, class Done> bool BackgroundJob::start(Work work, Done done)
{
    using R = std::invoke_result_t<Work&, Control&>;
    static_assert(!std::is_void_v<R>, "the work returns its result");
    if (m_running)
        return false;
    prepare();
    m_thread = std::jthread([this, work = std::move(work), done = std::move(done)]() mutable {
        Control control(*this);
        JobOutcome<R> outcome;
        const auto started = std::chrono::steady_clock::now();
        try {
            outcome.value.emplace(work(control));
        } catch (const std::exception& e) {
            outcome.error = QString::fromUtf8(e.what());
        } catch (...) {
            outcome.error = QStringLiteral("unknown exception");
        }
        outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        // The last call of the run: on the GUI thread, the job is idle again before `done` runs,
        // so that done may start the next run.
        control.post([this, done = std::move(done), outcome = std::move(outcome)]() mutable {
            m_running = false;
            outcome.cancelled = m_cancel.load();
            done(std::move(outcome));
        });
    });
    return true;
}

} // namespace hsui
