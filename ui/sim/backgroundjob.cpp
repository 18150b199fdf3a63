// A one-shot job off the GUI thread (see backgroundjob.hpp).
#include "sim/backgroundjob.hpp"

#include <QCoreApplication>
#include <QEvent>
#include <QObject>

namespace hsui {

namespace {

QEvent::Type deliveryEvent()
{
    static const auto type = static_cast<QEvent::Type>(QEvent::registerEventType());
    return type;
}

} // namespace

// The GUI thread's end of the queue: each delivery event runs the queue's next call. The event is
// only a wake-up, read by Qt alone (QObject::event hands a user type to customEvent): the call
// itself comes through the std::mutex of the queue, the hand-over ThreadSanitizer can see.
class BackgroundJob::Context final : public QObject {
public:
    explicit Context(BackgroundJob& job) : m_job(job) {}

protected:
    void customEvent(QEvent*) override
    {
        m_job.deliverOne(); // may destroy the job (and this) last: nothing is touched after it
    }

private:
    BackgroundJob& m_job;
};

BackgroundJob::BackgroundJob(ProgressRate rate) : m_rate(rate), m_context(std::make_unique<Context>(*this)) {}

BackgroundJob::~BackgroundJob()
{
    stop();
}

void BackgroundJob::prepare()
{
    // The thread of the last run has delivered its outcome, its last act: joining it is short.
    if (m_thread.joinable())
        m_thread.join();
    m_cancel.store(false);
    {
        const std::lock_guard lock(m_mutex);
        m_reportedPermille = -1;
        m_reportedAt.reset();
    }
    m_running = true;
}

void BackgroundJob::stop()
{
    m_cancel.store(true);
    if (m_thread.joinable())
        m_thread.join();
    // The run's undelivered calls go, and with them their events (one per call), so that a next
    // run's calls keep one event each.
    std::deque<std::unique_ptr<Call>> dropped;
    {
        const std::lock_guard lock(m_mutex);
        dropped.swap(m_queue);
    }
    QCoreApplication::removePostedEvents(m_context.get(), deliveryEvent());
    m_running = false;
}

void BackgroundJob::push(std::unique_ptr<Call> call)
{
    // The event is made before the queue's unlock: Qt deletes it on the GUI thread after the
    // delivery has locked the queue, so ThreadSanitizer sees its new and its delete in order.
    auto* wake = new QEvent(deliveryEvent());
    {
        const std::lock_guard lock(m_mutex);
        m_queue.push_back(std::move(call));
    }
    QCoreApplication::postEvent(m_context.get(), wake);
}

bool BackgroundJob::progressDue(std::uint64_t done, std::uint64_t total)
{
    const std::lock_guard lock(m_mutex);
    if (m_rate.perMille) {
        const int p = permille(done, total);
        if (p == m_reportedPermille)
            return false;
        m_reportedPermille = p;
    }
    if (m_rate.interval.count() > 0) {
        const auto now = std::chrono::steady_clock::now();
        if (m_reportedAt && now - *m_reportedAt < m_rate.interval)
            return false;
        m_reportedAt = now;
    }
    return true;
}

void BackgroundJob::deliverOne()
{
    std::unique_ptr<Call> call;
    {
        const std::lock_guard lock(m_mutex);
        if (m_queue.empty())
            return;
        call = std::move(m_queue.front());
        m_queue.pop_front();
    }
    call->run();
}

} // namespace hsui
