// Test support for the suites that run hydroservo-cli through QProcess (HS_CLI_PATH).
#pragma once

#include <QByteArray>
#include <QFile>
#include <QProcess>
#include <QProcessEnvironment>
#include <QString>
#include <QStringList>

namespace hstest {

// The signals process `pid` has a handler for (SigCgt in /proc/PID/status, bit n - 1 for signal
// n), or 0 when that cannot be read: a test signals a child once its handlers are in place.
inline quint64 caughtSignals(qint64 pid)
{
    QFile status(QStringLiteral("/proc/%1/status").arg(pid));
    if (!status.open(QIODevice::ReadOnly))
        return 0;
    for (QByteArray line = status.readLine(); !line.isEmpty(); line = status.readLine())
        if (line.startsWith("SigCgt:"))
            return line.mid(7).trimmed().toULongLong(nullptr, 16);
    return 0;
}

struct CliRun {
    int exitCode = -1; // -1: did not finish normally
    QByteArray out, err;
};

// hydroservo-cli with `args`, in `workDir` (empty: this one), with the environment `env` (none
// given: this process's).
inline CliRun runCli(const QStringList& args, const QString& workDir = {}, int timeoutMs = 300000,
                     const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment())
{
    QProcess process;
    process.setProcessEnvironment(env);
    if (!workDir.isEmpty())
        process.setWorkingDirectory(workDir);
    process.start(QStringLiteral(HS_CLI_PATH), args);
    CliRun r;
    if (!process.waitForFinished(timeoutMs) || process.exitStatus() != QProcess::NormalExit)
        return r;
    r.exitCode = process.exitCode();
    r.out = process.readAllStandardOutput();
    r.err = process.readAllStandardError();
    return r;
}

inline QByteArray readAll(const QString& path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

inline bool writeAll(const QString& path, const QByteArray& data)
{
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(data) == data.size();
}

} // namespace hstest
