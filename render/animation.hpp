// An animation of a recorded run: a time range rendered frame by frame as slides (slide.hpp: the
// animated servo and the chosen plots side by side, the cursor line moving), to a numbered PNG
// sequence, or to MP4 or GIF through ffmpeg. Qt Gui only (no Widgets), so that the GUI's Export
// animation (on a thread of its own, ui/io/animationexport.hpp) and `hydroservo-cli animate`
// (headless) run the same code.
//
//   frames   t_k = t0 + k * speed / fps for k = 0 .. N-1, N = round((t1 - t0) * fps / speed) (at
//            least 1): `speed` is simulated time (nondimensional) per second of video
//   speed    the static part (title, caption, plots over the range) is painted once; each frame
//            copies it and paints only the servo at t_k and the cursor line
//   PNG      DIR/frame_00000.png ...: written into a temporary folder beside DIR, every file
//            checked and synced, then moved into DIR (created if missing) only when all are
//            complete; frames of an earlier, longer export beyond the new last one are removed
//   MP4      H.264, yuv420p, odd sides padded to even with white (ffmpeg: raw frames on a pipe)
//   GIF      a palette of the whole animation (ffmpeg palettegen, then paletteuse), from a
//            temporary PNG sequence; loops
//   files    ffmpeg writes a temporary file beside the target, which is then written to the target
//            atomically (hs::writeFileAtomically) and removed: a failed or cancelled export
//            leaves no file, no temporary, and an existing target as it was. ffmpeg's stderr is
//            part of the message when it fails, after the cause when it is a full disk ("cannot
//            write a.mp4: no space left on device (ffmpeg ...)"). The temporaries' names carry the
//            process id (.NAME.partial-PID-XXXXXX), so that a parent can remove those of a helper
//            that died. With streams = hs::Streams::Direct (the CLI) a video target that is a FIFO
//            or a device gets the finished file copied into it (MP4's index comes at the end, so
//            ffmpeg cannot stream it), its temporary folder beside it or, in /dev, in the system's
//            temporary folder
//   ffmpeg   runs in the caller's process group and dies with the thread that started it
//            (PR_SET_PDEATHSIG), so that no encoder outlives an export that was killed
//   ffmpeg   an optional tool, found on PATH at run time (ffmpegPath); without it MP4 and GIF
//            are refused with ffmpegMissingMessage, and the PNG sequence still works
#pragma once

#include "atomic_file.hpp"
#include "slide.hpp"

#include <QSize>
#include <QString>

#include <atomic>
#include <functional>
#include <optional>
#include <string>

namespace hsui {

enum class AnimationFormat { PngSequence, Mp4, Gif };

inline constexpr double minAnimationFps = 1;
inline constexpr double maxAnimationFps = 120;
inline constexpr int maxAnimationFrames = 36000; // 20 minutes at 30 frames/s

struct AnimationRequest {
    Slide slide; // figure.window is the range; servo, views, units, title, caption
    QSize size{1280, 720};
    double fps = 30;
    double speed = 1; // simulated time (nondimensional) per second of video
    AnimationFormat format = AnimationFormat::PngSequence;
    QString target;                             // a folder (PNG sequence) or a .mp4 / .gif file
    hs::Streams streams = hs::Streams::Refused; // Direct: a video may go to a FIFO or a device
};

// The number of frames of a request, or empty and an error (fps, speed, range, frame cap).
std::optional<int> animationFrames(const AnimationRequest& request, std::string& error);
// The time of frame k.
double frameTime(const AnimationRequest& request, int k);

// The format a target names: .mp4, .gif, or anything else a folder of PNG frames.
AnimationFormat animationFormatOf(const QString& target);
QString animationFormatName(AnimationFormat format);

// ffmpeg on PATH, or empty.
QString ffmpegPath();
// What to tell a user without ffmpeg.
inline constexpr char ffmpegMissingMessage[] =
    "MP4/GIF need ffmpeg: apt-get install ffmpeg; the PNG sequence works without it";

struct AnimationResult {
    bool ok = false;
    bool cancelled = false;
    int frames = 0;
    double seconds = 0;  // wall time
    std::string message; // what was written, or why nothing was
};

// Progress: frames done of the total (called from the rendering thread); cancel: checked between
// frames.
using AnimationProgress = std::function<void(int done, int total)>;
AnimationResult exportAnimation(const AnimationRequest& request, const AnimationProgress& progress = {},
                                const std::atomic<bool>* cancel = nullptr);

} // namespace hsui
