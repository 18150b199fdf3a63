// Timing in the tests. A CTest suite asserts no wall-clock bound: on the shared 2-core machine and
// on CI the wall time of anything depends on what else runs. What a suite may bound is what the
// load does not inflate: the calling thread's own CPU time, and the time it spent off the CPU
// without waiting for one (blocked in a read, a lock, a sleep). Wall times are printed (qInfo)
// and asserted only in the perf mode, HS_PERF_FULL=1, which CTest never sets
// (docs/performance.md, "Timing bounds: measured, not asserted in ctest").
#pragma once

#include <QFile>
#include <QtGlobal>

#include <time.h>

namespace hstest {

// HS_PERF_FULL=1: the measurements' wall-clock targets are asserted too (by hand, on a quiet machine).
inline bool perfMode()
{
    return qEnvironmentVariableIsSet("HS_PERF_FULL");
}

// The calling thread's own CPU time so far [ns] (user and system, e.g. page faults).
inline qint64 threadCpuNs()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<qint64>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The time the calling thread has spent runnable but waiting for a CPU so far [ns] (the second
// field of /proc/thread-self/schedstat), or -1 where the kernel does not say. Wall time minus
// this and minus the CPU time is the time the thread was blocked or asleep by its own doing.
inline qint64 threadRunQueueWaitNs()
{
    QFile f(QStringLiteral("/proc/thread-self/schedstat"));
    if (!f.open(QIODevice::ReadOnly | QIODevice::Unbuffered))
        return -1;
    const QList<QByteArray> fields = f.readLine().simplified().split(' ');
    bool ok = false;
    const qint64 wait = fields.size() >= 2 ? fields[1].toLongLong(&ok) : -1;
    return ok ? wait : -1;
}

// The machine's load average, printed beside a measured figure.
inline QByteArray loadAverage()
{
    QFile f(QStringLiteral("/proc/loadavg"));
    return f.open(QIODevice::ReadOnly) ? f.readLine().trimmed() : QByteArray("?");
}

} // namespace hstest
