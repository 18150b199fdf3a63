// Test support for the CLI suites that watch processes (tst_cli_outputs, tst_cli_helper): folder
// listings, waiting on a state, /proc (a process's state, children, group, pending signals), and
// two presets, one quick and one that runs for ever.
#pragma once

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QList>
#include <QString>
#include <QStringList>
#include <QTest>

#include <csignal>
#include <functional>

namespace hstest {

// Everything in a folder, hidden names included, sorted.
inline QStringList entries(const QString& dir)
{
    QStringList names = QDir(dir).entryList(QDir::AllEntries | QDir::Hidden | QDir::System | QDir::NoDotAndDotDot);
    names.sort();
    return names;
}

// Whether `pred` holds within `ms`, polled every 20 ms (a wait on a state, not a sleep).
inline bool waitFor(const std::function<bool()>& pred, int ms = 60000)
{
    QElapsedTimer timer;
    timer.start();
    while (!pred()) {
        if (timer.elapsed() > ms)
            return false;
        QTest::qSleep(20);
    }
    return true;
}

// A process from /proc: its state letter, parent and process group (-1 when it is gone).
struct ProcInfo {
    char state = '?';
    qint64 ppid = -1, pgrp = -1;
};

inline ProcInfo procInfo(qint64 pid)
{
    QFile f(QStringLiteral("/proc/%1/stat").arg(pid));
    ProcInfo info;
    if (!f.open(QIODevice::ReadOnly))
        return info;
    const QByteArray text = f.readAll();
    const qsizetype close = text.lastIndexOf(')');
    const QList<QByteArray> fields = text.mid(close + 2).split(' ');
    if (close < 0 || fields.size() < 3)
        return info;
    info.state = fields[0].isEmpty() ? '?' : fields[0][0];
    info.ppid = fields[1].toLongLong();
    info.pgrp = fields[2].toLongLong();
    return info;
}

inline bool alive(qint64 pid)
{
    const ProcInfo info = procInfo(pid);
    return info.ppid >= 0 && info.state != 'Z' && info.state != 'X';
}

// The live processes for which `match` holds.
inline QList<qint64> processes(const std::function<bool(const ProcInfo&)>& match)
{
    QList<qint64> found;
    for (const QString& name : QDir(QStringLiteral("/proc")).entryList(QDir::Dirs)) {
        bool ok = false;
        const qint64 pid = name.toLongLong(&ok);
        if (!ok)
            continue;
        const ProcInfo info = procInfo(pid);
        if (info.ppid >= 0 && info.state != 'Z' && info.state != 'X' && match(info))
            found << pid;
    }
    return found;
}

inline QList<qint64> childrenOf(qint64 pid)
{
    return processes([pid](const ProcInfo& p) { return p.ppid == pid; });
}

inline QList<qint64> inGroup(qint64 pgrp)
{
    return processes([pgrp](const ProcInfo& p) { return p.pgrp == pgrp; });
}

// The executable name of a process ("ffmpeg"), or empty.
inline QString commandOf(qint64 pid)
{
    return QString::fromUtf8(readAll(QStringLiteral("/proc/%1/comm").arg(pid))).trimmed();
}

// Whether `signo` is pending for the process (it is stopped, say).
inline bool pending(qint64 pid, int signo)
{
    const QList<QByteArray> lines = readAll(QStringLiteral("/proc/%1/status").arg(pid)).split('\n');
    for (const QByteArray& line : lines)
        if (line.startsWith("ShdPnd:") || line.startsWith("SigPnd:")) {
            bool ok = false;
            const qulonglong mask = line.mid(7).trimmed().toULongLong(&ok, 16);
            if (ok && (mask & (1ull << (signo - 1))))
                return true;
        }
    return false;
}

// A scenario that takes long (a minute), for a run to interrupt.
inline constexpr char kSlowPreset[] =
    R"({"format": "hydroservo-scenario", "version": 1, "name": "slow", "duration": 1e7,
 "output_step": 5, "parameters": {}})";
inline constexpr char kQuickPreset[] =
    R"({"format": "hydroservo-scenario", "version": 1, "name": "quick", "duration": 20,
 "output_step": 0.5, "parameters": {}})";

} // namespace hstest
