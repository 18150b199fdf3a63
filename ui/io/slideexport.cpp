// The slide-ready exports of the GUI (see slideexport.hpp).
#include "io/slideexport.hpp"

#include "io/exportdialog.hpp"
#include "sim/history.hpp"
#include "sim/simcontroller.hpp"
#include "study.hpp"
#include "units/figureunits.hpp"

#include <QFileInfo>
#include <QProgressDialog>

namespace hsui {

namespace {

ExportResult failed(const QString& message)
{
    return {false, message};
}

QString sentence(const std::string& text)
{
    QString s = QString::fromStdString(text);
    if (!s.isEmpty())
        s[0] = s[0].toUpper();
    return s.endsWith(QLatin1Char('.')) ? s : s + QLatin1Char('.');
}

QString suffixOf(FigureFormat format)
{
    return format == FigureFormat::Svg   ? QStringLiteral("svg")
           : format == FigureFormat::Pdf ? QStringLiteral("pdf")
                                         : QStringLiteral("png");
}

} // namespace

std::vector<hs::Sample> samplesBetween(const History& history, TimeWindow window)
{
    const auto [first, last] = history.spanning(window.t0, window.t1);
    std::vector<hs::Sample> samples;
    for (const std::span<const hs::Sample>& piece : history.segments(first, last))
        samples.insert(samples.end(), piece.begin(), piece.end());
    return samples;
}

// --- AnimationExport ---

AnimationExport::AnimationExport(AnimationRequest request, std::vector<std::vector<hs::Sample>> store, QObject* parent)
    : QObject(parent), m_request(std::move(request)), m_store(std::move(store))
{
}

void AnimationExport::start()
{
    if (m_started)
        return;
    m_started = true;
    // The work reads the request and the store, which the GUI thread leaves alone; its calls back
    // are dropped if this is deleted first.
    m_job.start(
        [this](const BackgroundJob::Control& job) {
            const auto onProgress = [this, &job](int done, int total) {
                job.progress(static_cast<std::uint64_t>(done), static_cast<std::uint64_t>(total),
                             [this, done, total] { emit progress(done, total); });
            };
            const AnimationResult r = exportAnimation(m_request, onProgress, job.cancelFlag());
            ExportResult result{r.ok, sentence(r.message), r.cancelled};
            if (r.ok)
                result.message =
                    sentence(r.message + " in " + hs::formatReadable(std::round(r.seconds * 10) / 10) + " s");
            return result;
        },
        [this](const JobOutcome<ExportResult>& outcome) { emit finished(exportOutcome(outcome)); });
}

// --- SlideExporter ---

SlideExporter::SlideExporter(const SimController& controller, SlideSources sources, const DisplayUnits& units,
                             QWidget* window)
    : QObject(window), m_controller(controller), m_sources(std::move(sources)), m_units(units), m_window(window)
{
}

SlideExporter::~SlideExporter()
{
    delete m_animation; // cancelled and waited for
}

void SlideExporter::setPreset(const QString& name, const hs::Parameters& parameters)
{
    m_presetName = name;
    m_presetParameters = parameters;
}

QString SlideExporter::defaultTitle() const
{
    return QString::fromStdString(m_controller.studyScenario().name);
}

QString SlideExporter::defaultCaption() const
{
    return parameterCaption(m_controller.parameters(), m_presetName.isEmpty() ? hs::Parameters{} : m_presetParameters,
                            m_presetName, figureUnits(m_units));
}

std::optional<Slide> SlideExporter::compose(const SlideChoice& choice, std::vector<std::vector<hs::Sample>>& store,
                                            bool animation, QString& error) const
{
    const History& history = m_controller.history();
    if (history.empty()) {
        error = tr("Nothing is recorded yet: run the simulation first.");
        return std::nullopt;
    }
    if (choice.views.empty()) {
        error = tr("No view chosen: tick the animated servo or at least one plot.");
        return std::nullopt;
    }
    std::string why;
    const hs::Parameters& p = m_controller.parameters();
    const std::optional<TimeWindow> window =
        slideRange(choice.range, p, history.at(0).t, history.back().t, m_sources.shownWindow(), why);
    if (!window) {
        error = sentence(why);
        return std::nullopt;
    }
    Slide slide;
    std::optional<Figure> family = m_sources.familyOnShow();
    store.push_back(samplesBetween(history, *window));
    if (family) {
        // The family on show, as its Export figure draws it, with the live run; an animation keeps
        // copies of the members (the family may be cleared while it renders).
        slide.figure = std::move(*family);
        slide.figure.live = {slide.figure.live.label, store.front()};
        if (animation)
            for (FigureCurve& curve : slide.figure.curves) {
                store.emplace_back(curve.samples.begin(), curve.samples.end());
                curve.samples = store.back();
            }
    } else {
        // The exact stick and breakaway instants of the range (the shading's edges).
        auto events = std::make_shared<std::vector<hs::Event>>();
        const EventLog& log = m_controller.events();
        for (std::size_t i = log.firstAtOrAfter(window->t0 - 1e-9 * (1 + std::abs(window->t0))), n = log.size(); i < n;
             ++i) {
            const hs::Event& e = log.at(i).event;
            events->push_back(e);
            if (e.t > window->t1)
                break; // one past the range: the breakaway of a stick that runs out of it
        }
        if (log.firstAtOrAfter(window->t0) > 0)
            events->insert(events->begin(), log.at(log.firstAtOrAfter(window->t0) - 1).event);
        slide.eventStore = events;
        slide.figure.curves.push_back({QString(), store.front(), *events});
    }
    slide.title = choice.title;
    slide.caption = choice.caption;
    slide.parameters = p;
    setViews(slide, choice.views);
    slide.figure.units = figureUnits(m_units);
    slide.figure.window = *window;
    slide.figure.title.clear();
    slide.servoRun = store.front();
    slide.servoTime = window->t1;
    slide.cursor = animation;
    slide.marks = m_markTimes;
    if (!animation) {
        // The time cursor's instant, exactly, when it lies in the range.
        slide.instantLine = true;
        if (m_instant && m_instant->t >= window->t0 && m_instant->t <= window->t1) {
            slide.servoTime = m_instant->t;
            slide.instant = m_instant;
            slide.cursor = true;
        }
    }
    if (slide.servoRun.empty()) {
        error = tr("The live run has no samples in this range: choose another range.");
        return std::nullopt;
    }
    return slide;
}

ExportResult SlideExporter::writeFigure(const SlideChoice& choice, const QString& path)
{
    std::vector<std::vector<hs::Sample>> store;
    store.reserve(1 + hs::kMaxSweepValues);
    QString error;
    const std::optional<Slide> slide = compose(choice, store, false, error);
    if (!slide)
        return failed(error);
    if (choice.size.isEmpty())
        return failed(tr("The size is not valid."));
    if (std::string e = saveSlide(*slide, choice.size, choice.format, choice.dpi, path); !e.empty())
        return failed(sentence(e));
    return {true,
            tr("Wrote the figure (%1x%2 pixels) to %3").arg(choice.size.width()).arg(choice.size.height()).arg(path)};
}

ExportResult SlideExporter::startAnimation(const SlideChoice& choice, const QString& target)
{
    if (m_animation)
        return failed(tr("An animation export is already running."));
    std::vector<std::vector<hs::Sample>> store;
    // The slide's spans point into the store: room for the live run and every member, no reallocation.
    store.reserve(1 + hs::kMaxSweepValues);
    QString error;
    std::optional<Slide> slide = compose(choice, store, true, error);
    if (!slide)
        return failed(error);
    AnimationRequest request;
    request.slide = std::move(*slide);
    request.size = choice.size;
    request.fps = choice.fps;
    request.speed = choice.speed;
    request.format = choice.animation;
    request.target = target;
    std::string why;
    if (!animationFrames(request, why))
        return failed(sentence(why));
    m_animation = new AnimationExport(std::move(request), std::move(store), this);
    connect(m_animation, &AnimationExport::finished, this, [this](const ExportResult& result) {
        m_animation->deleteLater();
        m_animation = nullptr;
        emit exported(result);
    });
    m_animation->start();
    return {true, tr("Rendering the animation to %1").arg(target)};
}

void SlideExporter::prepare(SlideDialog& dialog) const
{
    dialog.setDefaults(defaultTitle(), defaultCaption());
    dialog.setRemember(m_remember);
    if (m_marked)
        dialog.setRange(m_marked->first, m_marked->second);
    dialog.suggestSpeed(m_sources.shownWindow().length());
}

void SlideExporter::exportFigure()
{
    SlideDialog dialog(SlideDialog::Kind::Figure, m_units, m_window);
    prepare(dialog);
    if (dialog.exec() != QDialog::Accepted)
        return;
    const SlideChoice choice = dialog.choice();
    const QString suffix = suffixOf(choice.format);
    const QString path = askSavePath(m_window, tr("Export figure"), QStringLiteral("hydroservo.") + suffix,
                                     tr("%1 files (*.%2)").arg(suffix.toUpper(), suffix));
    if (path.isEmpty())
        return;
    const ExportResult result = writeFigure(choice, path);
    if (result.ok)
        rememberExportFolder(path);
    emit exported(result);
}

void SlideExporter::exportAnimation()
{
    if (m_animation)
        return;
    SlideDialog dialog(SlideDialog::Kind::Animation, m_units, m_window);
    prepare(dialog);
    if (dialog.exec() != QDialog::Accepted)
        return;
    const SlideChoice choice = dialog.choice();
    QString target;
    if (choice.animation == AnimationFormat::PngSequence) {
        target = askExportFolder(m_window, tr("Folder for the frames (frame_00000.png ...)"));
    } else {
        const QString suffix = choice.animation == AnimationFormat::Mp4 ? QStringLiteral("mp4") : QStringLiteral("gif");
        target = askSavePath(m_window, tr("Export animation"), QStringLiteral("hydroservo.") + suffix,
                             tr("%1 files (*.%2)").arg(suffix.toUpper(), suffix));
    }
    if (target.isEmpty())
        return;
    const ExportResult started = startAnimation(choice, target);
    if (!started.ok) {
        emit exported(started);
        return;
    }
    // Progress with Cancel, window-modal: the plots and the run go on.
    auto* progress =
        new QProgressDialog(tr("Rendering the animation to %1 ...").arg(target), tr("Cancel"), 0, 1000, m_window);
    progress->setWindowTitle(tr("Export animation"));
    progress->setWindowModality(Qt::WindowModal);
    progress->setMinimumDuration(300);
    progress->setAutoClose(false);
    progress->setAutoReset(false);
    progress->setValue(0);
    connect(m_animation, &AnimationExport::progress, progress, [progress](int done, int total) {
        progress->setLabelText(tr("Rendering frame %1 of %2 ...").arg(done).arg(total));
        progress->setValue(total ? static_cast<int>(1000LL * done / total) : 1000);
    });
    connect(progress, &QProgressDialog::canceled, m_animation, &AnimationExport::cancel);
    connect(m_animation, &AnimationExport::finished, progress, [progress, target](const ExportResult& result) {
        if (result.ok)
            rememberExportFolder(target);
        progress->deleteLater();
    });
}

} // namespace hsui
