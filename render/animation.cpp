// Animations of a recorded run (see animation.hpp): frames painted over a static slide, written as
// a PNG sequence or handed to ffmpeg.
#include "animation.hpp"

#include "atomic_file.hpp"
#include "figurestyle.hpp"

#include <QBuffer>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QPainter>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QThread>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include <csignal>
#include <sys/prctl.h>
#include <sys/statvfs.h>
#include <unistd.h>

namespace hsui {

namespace {

using Clock = std::chrono::steady_clock;

std::string str(const QString& s)
{
    return s.toStdString();
}

std::string path8(const QString& path)
{
    return QFile::encodeName(path).toStdString();
}

QString frameName(int k)
{
    return QStringLiteral("frame_%1.png").arg(k, 5, 10, QLatin1Char('0'));
}

// The slide's static part painted once; each frame is a copy with the instant painted over it.
class FramePainter {
public:
    explicit FramePainter(const AnimationRequest& request)
        : m_request(request), m_layout(layoutSlide(request.slide, request.size)),
          m_base(request.size, QImage::Format_ARGB32_Premultiplied)
    {
        m_base.fill(style::background);
        QPainter painter(&m_base);
        paintSlideStatic(painter, request.slide, m_layout, request.size);
    }
    bool valid() const { return !m_base.isNull(); }
    const QImage& frame(double t)
    {
        m_frame = m_base.copy();
        QPainter painter(&m_frame);
        paintSlideInstant(painter, m_request.slide, m_layout, t);
        return m_frame;
    }

private:
    const AnimationRequest& m_request;
    SlideLayout m_layout;
    QImage m_base, m_frame;
};

std::string writePng(const QImage& image, const QString& path)
{
    QByteArray bytes;
    QBuffer buffer(&bytes);
    // Light compression (zlib level 1: Qt's quality 80): frames are many, and a plot page is
    // mostly white; the encoding is most of a frame's cost.
    if (!buffer.open(QIODevice::WriteOnly) || !image.save(&buffer, "PNG", 80))
        return "cannot encode the frame " + str(path);
    return hs::writeFileAtomically(path8(path),
                                   std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));
}

AnimationResult failure(std::string message)
{
    AnimationResult r;
    r.message = std::move(message);
    return r;
}

AnimationResult cancelled(const QString& target)
{
    AnimationResult r;
    r.cancelled = true;
    r.message = "export cancelled; " + str(target) + " was not changed";
    return r;
}

bool stopped(const std::atomic<bool>* cancel)
{
    return cancel && cancel->load();
}

// A temporary folder beside the target (same file system, so that the final moves are renames),
// named with the process id; for a stream target in a virtual folder (/dev), in the system's
// temporary folder.
std::optional<std::string> makeTemporary(const QString& target, bool stream, std::unique_ptr<QTemporaryDir>& dir)
{
    const QFileInfo info(target);
    QString parent = info.absolutePath();
    if (!QFileInfo(parent).isDir())
        return "cannot write " + str(target) + ": the folder " + str(parent) + " does not exist";
    if (hs::isVirtualFileSystem(path8(parent))) {
        if (!stream)
            return "cannot write " + str(target) + ": " + str(parent) + " is on a virtual file system";
        parent = QDir::tempPath();
    }
    dir = std::make_unique<QTemporaryDir>(QDir(parent).filePath(
        QStringLiteral(".%1.partial-%2-XXXXXX").arg(info.fileName()).arg(static_cast<qint64>(::getpid()))));
    if (!dir->isValid())
        return "cannot write " + str(target) + ": cannot create a temporary folder in " + str(parent) + ": " +
               str(dir->errorString());
    return std::nullopt;
}

// Render every frame into folder as frame_00000.png ... on a few threads (each with its own
// painter; frame k on thread k mod n): the encoding dominates, and frames are independent.
std::optional<AnimationResult> renderPngFrames(const AnimationRequest& request, int frames, const QString& folder,
                                               const AnimationProgress& progress, const std::atomic<bool>* cancel)
{
    const int threads = std::clamp(QThread::idealThreadCount(), 1, 4);
    std::mutex mutex; // guards error, done and the progress callback
    std::optional<AnimationResult> error;
    int done = 0;
    std::atomic<bool> failed{false};
    const auto work = [&](int first) {
        FramePainter painter(request);
        if (!painter.valid()) {
            const std::lock_guard lock(mutex);
            error = failure("cannot allocate a frame of " + std::to_string(request.size.width()) + " x " +
                            std::to_string(request.size.height()) + " pixels");
            failed = true;
            return;
        }
        for (int k = first; k < frames && !failed.load() && !stopped(cancel); k += threads) {
            const std::string e = writePng(painter.frame(frameTime(request, k)), QDir(folder).filePath(frameName(k)));
            const std::lock_guard lock(mutex);
            if (!e.empty()) {
                if (!error)
                    error = failure(e);
                failed = true;
                return;
            }
            ++done;
            if (progress)
                progress(done, frames);
        }
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i)
        pool.emplace_back(work, i);
    work(0);
    for (std::thread& t : pool)
        t.join();
    if (error)
        return error;
    if (stopped(cancel))
        return cancelled(request.target);
    return std::nullopt;
}

// Move the frames of `from` into the folder `to` (created when missing), and remove frames of an
// earlier export beyond the last new one.
std::string publishFrames(QTemporaryDir& from, const QString& to, int frames)
{
    std::error_code ec;
    const std::filesystem::path target(path8(to));
    if (!std::filesystem::exists(target, ec)) {
        std::filesystem::rename(path8(from.path()), target, ec);
        if (ec)
            return "cannot move the frames to " + str(to) + ": " + ec.message();
        from.setAutoRemove(false);
        return {};
    }
    for (int k = 0; k < frames; ++k) {
        const QString name = frameName(k);
        std::filesystem::rename(path8(QDir(from.path()).filePath(name)), path8(QDir(to).filePath(name)), ec);
        if (ec)
            return "cannot move " + str(name) + " to " + str(to) + " (frames before it are in place): " + ec.message();
    }
    static const QRegularExpression framePattern(QStringLiteral("^frame_(\\d{5})\\.png$"));
    for (const QString& name : QDir(to).entryList(QDir::Files)) {
        const QRegularExpressionMatch m = framePattern.match(name);
        if (m.hasMatch() && m.captured(1).toInt() >= frames)
            QFile::remove(QDir(to).filePath(name));
    }
    return {};
}

// What ffmpeg says when it could not write its output. It may still exit 0 then (a full disk at
// the trailer: "Error writing trailer of out.mp4: No space left on device"), leaving a short file.
bool ffmpegWriteFailed(const QString& errors)
{
    for (const char* sign : {"No space left on device", "Error writing trailer", "Error closing file",
                             "Input/output error", "Disk quota exceeded"})
        if (errors.contains(QLatin1String(sign), Qt::CaseInsensitive))
            return true;
    return false;
}

// The message of a failed ffmpeg: its exit, its stderr, and first the cause when it is a full disk
// (its own words, or no space left in the folder it wrote into).
AnimationResult ffmpegFailure(const QString& target, const QString& folder, const QProcess& process,
                              const QString& errors)
{
    const std::string what = process.exitStatus() != QProcess::NormalExit ? std::string("ffmpeg crashed")
                             : process.exitCode() != 0
                                 ? "ffmpeg failed (exit status " + std::to_string(process.exitCode()) + ")"
                                 : std::string("ffmpeg could not write its file");
    // ffmpeg's lines as one line of the message.
    QString oneLine = errors.right(800);
    oneLine.replace(QLatin1Char('\n'), QLatin1String("; "));
    const std::string quoted = errors.isEmpty() ? std::string() : ": " + str(oneLine);
    struct statvfs fs {};
    const bool full = errors.contains(QLatin1String("No space left on device"), Qt::CaseInsensitive) ||
                      (::statvfs(path8(folder).c_str(), &fs) == 0 && fs.f_bavail == 0);
    if (full)
        return failure("cannot write " + str(target) + ": " + hs::errorText(ENOSPC) + " (" + what + quoted + ")");
    return failure(what + " for " + str(target) + quoted);
}

// Run ffmpeg with `arguments` (writing into `folder`), feeding it (frames on its standard input)
// when given; its stderr is gathered as it comes, and quoted when it fails.
using FfmpegFeed = std::function<std::optional<AnimationResult>(QProcess&, QByteArray& errors)>;
std::optional<AnimationResult> runFfmpeg(const QString& ffmpeg, const QStringList& arguments, const QString& target,
                                         const QString& folder, const FfmpegFeed& feed, const std::atomic<bool>* cancel)
{
    QProcess process;
    process.setProcessChannelMode(QProcess::SeparateChannels);
    // Ended with the thread that started it, should that thread's process die unprepared.
    const pid_t parent = ::getpid();
    process.setChildProcessModifier([parent] {
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != parent)
            ::_exit(127);
    });
    process.start(ffmpeg, arguments);
    if (!process.waitForStarted(-1))
        return failure("cannot start " + str(ffmpeg) + ": " + str(process.errorString()));
    QByteArray errors;
    std::optional<AnimationResult> fed;
    if (feed) {
        fed = feed(process, errors);
        process.closeWriteChannel();
    }
    while (!process.waitForFinished(200) && process.state() != QProcess::NotRunning)
        if (stopped(cancel)) {
            process.kill();
            process.waitForFinished(-1);
            return cancelled(target);
        }
    if (fed && fed->cancelled)
        return fed;
    errors += process.readAllStandardError();
    const QString said = QString::fromUtf8(errors).trimmed();
    if (process.exitStatus() != QProcess::NormalExit || process.exitCode() != 0 || ffmpegWriteFailed(said))
        return ffmpegFailure(target, folder, process, said);
    if (fed)
        return fed;
    return std::nullopt;
}

// The file ffmpeg wrote, read back and written to the target atomically (or into a stream).
std::string publishFile(const QString& written, const QString& target, hs::Streams streams)
{
    QFile file(written);
    if (!file.open(QIODevice::ReadOnly))
        return "ffmpeg wrote no file for " + str(target);
    const QByteArray bytes = file.readAll();
    if (bytes.isEmpty() || bytes.size() != file.size())
        return "ffmpeg wrote an empty or unreadable file for " + str(target);
    return hs::writeFileAtomically(
        path8(target), std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())), streams);
}

QString fpsText(double fps)
{
    return QString::number(fps, 'g', 10);
}

AnimationResult exportVideo(const AnimationRequest& request, int frames, const AnimationProgress& progress,
                            const std::atomic<bool>* cancel)
{
    const QString ffmpeg = ffmpegPath();
    if (ffmpeg.isEmpty())
        return failure(ffmpegMissingMessage);
    if (std::string why = hs::unwritableReason(path8(request.target), request.streams); !why.empty())
        return failure(why);
    std::unique_ptr<QTemporaryDir> temporary;
    const bool stream = QFileInfo::exists(request.target) && !QFileInfo(request.target).isFile();
    if (auto e = makeTemporary(request.target, stream, temporary))
        return failure(*e);
    const QDir tmp(temporary->path());
    const bool gif = request.format == AnimationFormat::Gif;
    const QString written = tmp.filePath(gif ? QStringLiteral("out.gif") : QStringLiteral("out.mp4"));
    const QStringList quiet = {QStringLiteral("-hide_banner"), QStringLiteral("-nostdin"), QStringLiteral("-loglevel"),
                               QStringLiteral("error"), QStringLiteral("-y")};
    if (gif) {
        // A palette of the whole animation, then the frames mapped onto it, from a PNG sequence.
        // Ordered (Bayer) dithering, and only the rectangle that changed from the frame before
        // re-encoded (the plots stand still; the servo and the cursor move): 2.4 times faster
        // than the default error diffusion here, and a smaller file (docs/performance.md).
        if (auto r = renderPngFrames(request, frames, tmp.path(), progress, cancel))
            return *r;
        const QString pattern = tmp.filePath(QStringLiteral("frame_%05d.png"));
        const QString palette = tmp.filePath(QStringLiteral("palette.png"));
        const QStringList input = {QStringLiteral("-framerate"), fpsText(request.fps), QStringLiteral("-i"), pattern};
        if (auto r = runFfmpeg(
                ffmpeg, quiet + input + QStringList{QStringLiteral("-vf"), QStringLiteral("palettegen"), palette},
                request.target, tmp.path(), {}, cancel))
            return *r;
        if (auto r =
                runFfmpeg(ffmpeg,
                          quiet + input +
                              QStringList{QStringLiteral("-i"), palette, QStringLiteral("-lavfi"),
                                          QStringLiteral("paletteuse=dither=bayer:bayer_scale=4:diff_mode=rectangle"),
                                          QStringLiteral("-loop"), QStringLiteral("0"), written},
                          request.target, tmp.path(), {}, cancel))
            return *r;
    } else {
        // Raw frames on a pipe; H.264 needs even sides: an odd one is padded with white.
        FramePainter painter(request);
        if (!painter.valid())
            return failure("cannot allocate a frame of the requested size");
        const QString size = QStringLiteral("%1x%2").arg(request.size.width()).arg(request.size.height());
        const QStringList arguments = quiet + QStringList{QStringLiteral("-f"),
                                                          QStringLiteral("rawvideo"),
                                                          QStringLiteral("-pix_fmt"),
                                                          QStringLiteral("bgra"),
                                                          QStringLiteral("-s"),
                                                          size,
                                                          QStringLiteral("-r"),
                                                          fpsText(request.fps),
                                                          QStringLiteral("-i"),
                                                          QStringLiteral("-"),
                                                          QStringLiteral("-vf"),
                                                          QStringLiteral("pad=ceil(iw/2)*2:ceil(ih/2)*2:0:0:white"),
                                                          QStringLiteral("-c:v"),
                                                          QStringLiteral("libx264"),
                                                          QStringLiteral("-preset"),
                                                          QStringLiteral("veryfast"),
                                                          QStringLiteral("-pix_fmt"),
                                                          QStringLiteral("yuv420p"),
                                                          QStringLiteral("-movflags"),
                                                          QStringLiteral("+faststart"),
                                                          QStringLiteral("-f"),
                                                          QStringLiteral("mp4"),
                                                          written};
        // A failed write stops the feed at once (writing on loses what ffmpeg said); its exit
        // status and stderr then tell why (runFfmpeg).
        const auto feed = [&](QProcess& process, QByteArray& errors) -> std::optional<AnimationResult> {
            for (int k = 0; k < frames; ++k) {
                if (stopped(cancel))
                    return cancelled(request.target);
                const QImage& frame = painter.frame(frameTime(request, k));
                const qint64 bytes = frame.sizeInBytes();
                if (process.write(reinterpret_cast<const char*>(frame.constBits()), bytes) != bytes)
                    return failure("ffmpeg stopped reading frames: " + str(process.errorString()));
                while (process.bytesToWrite() > 0)
                    if (!process.waitForBytesWritten(-1))
                        return failure("ffmpeg stopped reading frames at frame " + std::to_string(k));
                errors += process.readAllStandardError();
                if (progress)
                    progress(k + 1, frames);
            }
            return std::nullopt;
        };
        if (auto r = runFfmpeg(ffmpeg, arguments, request.target, tmp.path(), feed, cancel))
            return *r;
    }
    if (stopped(cancel))
        return cancelled(request.target);
    if (std::string e = publishFile(written, request.target, request.streams); !e.empty())
        return failure(e);
    AnimationResult r;
    r.ok = true;
    return r;
}

} // namespace

std::optional<int> animationFrames(const AnimationRequest& request, std::string& error)
{
    const auto number = [](double v) { return hs::formatReadable(v); };
    if (!(request.fps >= minAnimationFps && request.fps <= maxAnimationFps)) {
        error = "frame rate " + number(request.fps) + " is out of range: expected " + number(minAnimationFps) + " to " +
                number(maxAnimationFps) + " frames/s";
        return std::nullopt;
    }
    if (!(request.speed > 0) || !std::isfinite(request.speed)) {
        error = "speed " + number(request.speed) + ": expected simulated time per second of video > 0";
        return std::nullopt;
    }
    if (!request.slide.figure.window || !(request.slide.figure.window->length() > 0)) {
        error = "the time range is empty";
        return std::nullopt;
    }
    const double count = std::round(request.slide.figure.window->length() * request.fps / request.speed);
    if (count > maxAnimationFrames) {
        error = "the animation would have " + number(count) + " frames, more than " +
                std::to_string(maxAnimationFrames) + ": raise the speed or shorten the range";
        return std::nullopt;
    }
    if (request.slide.servo == false && request.slide.figure.panels.empty() && request.slide.xy.empty()) {
        error = "no view: choose the servo or at least one plot";
        return std::nullopt;
    }
    return std::max(1, static_cast<int>(count));
}

double frameTime(const AnimationRequest& request, int k)
{
    return request.slide.figure.window->t0 + k * request.speed / request.fps;
}

AnimationFormat animationFormatOf(const QString& target)
{
    const QString suffix = QFileInfo(target).suffix().toLower();
    return suffix == QLatin1String("mp4")   ? AnimationFormat::Mp4
           : suffix == QLatin1String("gif") ? AnimationFormat::Gif
                                            : AnimationFormat::PngSequence;
}

QString animationFormatName(AnimationFormat format)
{
    switch (format) {
    case AnimationFormat::PngSequence: return QStringLiteral("PNG sequence");
    case AnimationFormat::Mp4: return QStringLiteral("MP4");
    case AnimationFormat::Gif: return QStringLiteral("GIF");
    }
    return {};
}

QString ffmpegPath()
{
    return QStandardPaths::findExecutable(QStringLiteral("ffmpeg"));
}

AnimationResult exportAnimation(const AnimationRequest& request, const AnimationProgress& progress,
                                const std::atomic<bool>* cancel)
{
    const Clock::time_point start = Clock::now();
    std::string error;
    const std::optional<int> frames = animationFrames(request, error);
    if (!frames)
        return failure(error);
    if (request.size.width() < minSlideSide || request.size.height() < minSlideSide ||
        request.size.width() > maxSlideSide || request.size.height() > maxSlideSide)
        return failure("size " + std::to_string(request.size.width()) + " x " + std::to_string(request.size.height()) +
                       ": each side must be " + std::to_string(minSlideSide) + " to " + std::to_string(maxSlideSide) +
                       " pixels");
    AnimationResult result;
    if (request.format == AnimationFormat::PngSequence) {
        const QFileInfo info(request.target);
        if (info.exists() && !info.isDir())
            return failure("cannot write the frames to " + str(request.target) + ": it exists and is not a folder");
        std::unique_ptr<QTemporaryDir> temporary;
        if (auto e = makeTemporary(request.target, false, temporary))
            return failure(*e);
        if (auto r = renderPngFrames(request, *frames, temporary->path(), progress, cancel))
            return *r;
        if (stopped(cancel))
            return cancelled(request.target);
        if (std::string e = publishFrames(*temporary, request.target, *frames); !e.empty())
            return failure(e);
        result.ok = true;
    } else {
        result = exportVideo(request, *frames, progress, cancel);
        if (!result.ok)
            return result;
    }
    result.frames = *frames;
    result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    result.message = "wrote " + std::to_string(*frames) + " frames (" + std::to_string(request.size.width()) + "x" +
                     std::to_string(request.size.height()) + ", " + hs::formatReadable(request.fps) + " frames/s) to " +
                     str(request.target) + " as " + str(animationFormatName(request.format));
    return result;
}

} // namespace hsui
