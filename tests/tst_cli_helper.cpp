// hydroservo-cli's helper process, hydroservo-figures (figures, animate), end to end through
// QProcess (HS_CLI_PATH): SIGINT and SIGTERM reach it (animate with ffmpeg too): the command exits
// 130 or 143, no process of it is left, no temporary either, and the old targets are unchanged; a
// helper that dies on its own or is killed by a second signal has its temporaries removed by the
// CLI; an animation into a FIFO; animate on a full disk names the cause ("no space left on
// device"), not only ffmpeg's exit. The other outputs are tst_cli_outputs. Each wait is on a state
// (a temporary appearing, a process running, a signal pending), never on a fixed sleep.
#include "cli_support.hpp"
#include "small_disk.hpp"

#include <QDir>
#include <QDirIterator>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QProcessEnvironment>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include <csignal>
#include <cstring>
#include <functional>

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "process_support.hpp"

namespace {

using hstest::readAll;
using hstest::runCli;
using hstest::writeAll;
using Run = hstest::CliRun;
using namespace hstest;

} // namespace

class TestCliHelper : public QObject {
    Q_OBJECT
private slots:
    void init();
    void signalsReachTheHelper_data();
    void signalsReachTheHelper();
    void helperThatDiesLeavesNothing();
    void secondSignalKillsTheHelper();
    void animationIntoAFifo();
    void animateOnAFullDisk_data();
    void animateOnAFullDisk();

private:
    std::unique_ptr<QTemporaryDir> m_dir;
    QString path(const QString& name) const { return m_dir->filePath(name); }
    QString figuresPresets(); // a preset folder with "a" (quick) and "b" (slow)
    static bool haveFfmpeg() { return !QStandardPaths::findExecutable(QStringLiteral("ffmpeg")).isEmpty(); }
};

void TestCliHelper::init()
{
    m_dir = std::make_unique<QTemporaryDir>();
    QVERIFY(m_dir->isValid());
}

QString TestCliHelper::figuresPresets()
{
    const QString dir = path(QStringLiteral("presets"));
    if (!QDir().mkpath(dir) || !writeAll(dir + "/a.json", kQuickPreset) || !writeAll(dir + "/b.json", kSlowPreset))
        return {};
    return dir;
}

// SIGINT or SIGTERM to hydroservo-cli while hydroservo-figures works (figures on a slow preset,
// animate into MP4 with ffmpeg running, animate into PNG frames): exit 130 or 143 with the
// message, the helper and its ffmpeg gone, no temporary, the old outputs unchanged.
void TestCliHelper::signalsReachTheHelper_data()
{
    QTest::addColumn<QString>("kind");
    QTest::addColumn<int>("signo");
    QTest::addColumn<int>("exitCode");
    for (const char* kind : {"figures", "mp4", "png"}) {
        QTest::addRow("%s, SIGINT", kind) << QString::fromLatin1(kind) << int(SIGINT) << 130;
        QTest::addRow("%s, SIGTERM", kind) << QString::fromLatin1(kind) << int(SIGTERM) << 143;
    }
}

void TestCliHelper::signalsReachTheHelper()
{
    QFETCH(QString, kind);
    QFETCH(int, signo);
    QFETCH(int, exitCode);
    if (kind == "mp4" && !haveFfmpeg())
        QSKIP("no ffmpeg here (tools/install-deps.sh installs it)");
    QProcess process;
    QStringList args;
    QString folder = m_dir->path();          // where the outputs and the temporaries are
    std::function<bool(qint64 helper)> busy; // the state to wait for before the signal
    if (kind == "figures") {
        const QString presets = figuresPresets();
        QVERIFY(!presets.isEmpty());
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("HYDROSERVO_PRESET_DIR", presets);
        process.setProcessEnvironment(env);
        folder = path("figs");
        QVERIFY(QDir().mkpath(folder));
        QVERIFY(writeAll(folder + "/a.png", "old a\n") && writeAll(folder + "/b.png", "old b\n"));
        args = QStringList{"figures", "--preset", "a", "--preset", "b", "--size", "400x300", "--out", folder};
        // a.png drawn and waiting as a temporary; b running.
        busy = [&](qint64) { return entries(folder).size() == 3; };
    } else if (kind == "mp4") {
        QVERIFY(writeAll(path("a.mp4"), "old\n"));
        args = QStringList{"animate", "--from", "200",     "--to",  "300",        "--speed",
                           "1",       "--size", "320x180", "--out", path("a.mp4")};
        busy = [&](qint64 helper) {
            const QList<qint64> children = childrenOf(helper);
            return !children.isEmpty() && commandOf(children.first()) == "ffmpeg" && entries(folder).size() == 2;
        };
    } else {
        QVERIFY(QDir().mkpath(path("frames")));
        QVERIFY(writeAll(path("frames/frame_00000.png"), "old\n"));
        args = QStringList{"animate", "--from", "200",     "--to",  "300",         "--speed",
                           "1",       "--size", "320x180", "--out", path("frames")};
        // The temporary folder beside frames/, with a frame in it.
        busy = [&](qint64) {
            for (const QString& name : entries(folder))
                if (name.startsWith(".frames.partial-") && !entries(path(name)).isEmpty())
                    return true;
            return false;
        };
    }
    const QStringList before = entries(folder);
    process.start(QStringLiteral(HS_CLI_PATH), args);
    QVERIFY(process.waitForStarted());
    const qint64 cli = process.processId();
    qint64 helper = -1;
    QVERIFY(waitFor([&] {
        const QList<qint64> children = childrenOf(cli);
        helper = children.isEmpty() ? -1 : children.first();
        return helper > 0 && busy(helper);
    }));
    QCOMPARE(procInfo(helper).pgrp, helper); // a process group of its own
    QCOMPARE(process.state(), QProcess::Running);
    ::kill(static_cast<pid_t>(cli), signo);
    QVERIFY(process.waitForFinished(30000));
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    const QByteArray err = process.readAllStandardError();
    QVERIFY2(process.exitCode() == exitCode, err.constData());
    QVERIFY2(err.contains("interrupted") && err.contains("no output was written"), err.constData());
    QCOMPARE(QString::fromUtf8(err).count("hydroservo-cli: "), 1);
    // Nothing of it runs on: not the helper, nothing in its group (ffmpeg).
    QVERIFY(waitFor([&] { return !alive(helper) && inGroup(helper).isEmpty(); }, 10000));
    QCOMPARE(entries(folder), before);
    if (kind == "figures") {
        QCOMPARE(readAll(folder + "/a.png"), QByteArray("old a\n"));
        QCOMPARE(readAll(folder + "/b.png"), QByteArray("old b\n"));
    } else if (kind == "mp4") {
        QCOMPARE(readAll(path("a.mp4")), QByteArray("old\n"));
    } else {
        QCOMPARE(entries(path("frames")), QStringList{"frame_00000.png"});
        QCOMPARE(readAll(path("frames/frame_00000.png")), QByteArray("old\n"));
    }
}

// The helper killed outright (SIGKILL, no handler runs): the CLI says it crashed and removes the
// temporaries it left (its process id is in their names); ffmpeg dies with it.
void TestCliHelper::helperThatDiesLeavesNothing()
{
    const QString presets = figuresPresets();
    QVERIFY(!presets.isEmpty());
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("HYDROSERVO_PRESET_DIR", presets);
    const QString folder = path("figs");
    QVERIFY(QDir().mkpath(folder));
    QVERIFY(writeAll(folder + "/a.png", "old a\n"));
    QProcess process;
    process.setProcessEnvironment(env);
    process.start(QStringLiteral(HS_CLI_PATH),
                  {"figures", "--preset", "a", "--preset", "b", "--size", "400x300", "--out", folder});
    QVERIFY(process.waitForStarted());
    qint64 helper = -1;
    QVERIFY(waitFor([&] {
        const QList<qint64> children = childrenOf(process.processId());
        helper = children.isEmpty() ? -1 : children.first();
        return helper > 0 && entries(folder).size() == 2;
    }));
    ::kill(static_cast<pid_t>(helper), SIGKILL);
    QVERIFY(process.waitForFinished(30000));
    const QByteArray err = process.readAllStandardError();
    QCOMPARE(process.exitCode(), 3);
    QVERIFY2(err.contains("crashed (the temporaries it left were removed)"), err.constData());
    QCOMPARE(entries(folder), QStringList{"a.png"});
    QCOMPARE(readAll(folder + "/a.png"), QByteArray("old a\n"));
}

// A second signal while the helper has not ended yet (here it is stopped, the forwarded SIGINT
// pending): the helper's group is killed, the CLI removes what it left and exits 130.
void TestCliHelper::secondSignalKillsTheHelper()
{
    if (!haveFfmpeg())
        QSKIP("no ffmpeg here (tools/install-deps.sh installs it)");
    QVERIFY(writeAll(path("a.mp4"), "old\n"));
    QProcess process;
    process.start(QStringLiteral(HS_CLI_PATH), {"animate", "--from", "200", "--to", "300", "--speed", "1", "--size",
                                                "320x180", "--out", path("a.mp4")});
    QVERIFY(process.waitForStarted());
    const qint64 cli = process.processId();
    qint64 helper = -1, ffmpeg = -1;
    QVERIFY(waitFor([&] {
        const QList<qint64> children = childrenOf(cli);
        helper = children.isEmpty() ? -1 : children.first();
        const QList<qint64> grandchildren = helper > 0 ? childrenOf(helper) : QList<qint64>();
        ffmpeg = grandchildren.isEmpty() ? -1 : grandchildren.first();
        return ffmpeg > 0 && commandOf(ffmpeg) == "ffmpeg";
    }));
    ::kill(static_cast<pid_t>(helper), SIGSTOP);
    QVERIFY(waitFor([&] { return procInfo(helper).state == 'T'; }));
    ::kill(static_cast<pid_t>(cli), SIGINT);
    QVERIFY(waitFor([&] { return pending(helper, SIGINT); })); // forwarded, not handled yet
    ::kill(static_cast<pid_t>(cli), SIGINT);
    QVERIFY(process.waitForFinished(30000));
    const QByteArray err = process.readAllStandardError();
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QCOMPARE(process.exitCode(), 130);
    QVERIFY2(err.contains("a second signal killed it; the temporaries it left were removed"), err.constData());
    QVERIFY(waitFor([&] { return !alive(helper) && !alive(ffmpeg); }, 10000));
    QCOMPARE(entries(m_dir->path()), QStringList{"a.mp4"});
    QCOMPARE(readAll(path("a.mp4")), QByteArray("old\n"));
}

// An MP4 into a FIFO: ffmpeg renders into a temporary folder, the finished file is copied into
// the FIFO (an MP4's index comes last, so it cannot be streamed); no temporary is left.
void TestCliHelper::animationIntoAFifo()
{
    if (!haveFfmpeg())
        QSKIP("no ffmpeg here (tools/install-deps.sh installs it)");
    const QString fifo = path("live.mp4");
    QVERIFY(::mkfifo(QFile::encodeName(fifo).constData(), 0600) == 0);
    QProcess reader;
    reader.setStandardOutputFile(path("received.mp4"));
    reader.start(QStringLiteral("cat"), {fifo});
    QVERIFY(reader.waitForStarted());
    const Run r = runCli({"animate", "--from", "200", "--to", "210", "--size", "320x180", "--out", fifo});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY(reader.waitForFinished(30000));
    const QByteArray video = readAll(path("received.mp4"));
    QVERIFY(video.size() > 1000);
    QCOMPARE(video.mid(4, 4), QByteArray("ftyp"));
    QCOMPARE(entries(m_dir->path()), (QStringList{"live.mp4", "received.mp4"}));
}

// An animation on a small disk filled to several levels: it fits, or it fails saying "no space
// left on device" in one line (for MP4 too, whose ffmpeg exits 1 without a word when its frames
// do not fit, and 0 when only its trailer does not), keeping the old target and leaving no
// temporary.
void TestCliHelper::animateOnAFullDisk_data()
{
    QTest::addColumn<QString>("target");
    QTest::addColumn<int>("free");
    for (const char* target : {"a.mp4", "a.gif", "frames"})
        for (const int free : {0, 4096, 20000, 60000, 150000, 1000000, 3500000})
            QTest::addRow("%s, %d bytes free", target, free) << QString::fromLatin1(target) << free;
}

void TestCliHelper::animateOnAFullDisk()
{
    QFETCH(QString, target);
    QFETCH(int, free);
    if (target != "frames" && !haveFfmpeg())
        QSKIP("no ffmpeg here (tools/install-deps.sh installs it)");
    hstest::SmallDisk disk;
    HS_MOUNT_SMALL_DISK(disk, 6 << 20);
    hstest::OldFiles old(disk);
    QVERIFY(old.put(target == "frames" ? QStringLiteral("frames/frame_00000.png") : target));
    disk.leaveFree(free);
    // 50 frames: about 35 kB of MP4, 70 kB of GIF, 1.4 MB of PNG frames.
    const Run r = runCli(
        {"animate", "--from", "200", "--to", "206", "--fps", "5", "--size", "320x180", "--out", disk.file(target)});
    QVERIFY2(r.exitCode == 0 || r.exitCode == 2, r.err.constData());
    QCOMPARE(disk.entries(), QStringList{target});
    if (r.exitCode == 0) {
        QCOMPARE(old.changed(), 1);
    } else {
        QVERIFY2(r.err.contains("no space left on device"), r.err.constData());
        const QList<QByteArray> lines = r.err.trimmed().split('\n');
        QVERIFY2(lines.last().startsWith("hydroservo-cli: animate: cannot write ") &&
                     r.err.count("hydroservo-cli") == 1,
                 r.err.constData());
        QCOMPARE(old.changed(), 0);
        QCOMPARE(old.found(), old.names());
    }
    if (free == 0)
        QCOMPARE(r.exitCode, 2);
    if (free >= 3500000)
        QVERIFY2(r.exitCode == 0, r.err.constData());
}

QTEST_GUILESS_MAIN(TestCliHelper)
#include "tst_cli_helper.moc"
