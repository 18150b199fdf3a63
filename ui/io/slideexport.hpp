// File > Export figure... and File > Export animation...: the slide-ready exports of what the GUI
// recorded (render/slide.hpp, render/animation.hpp), composed from the history, the parameters,
// the display units and the family on show (the same options for a family: its members, lanes and
// legend, with the live run), after the options of a SlideDialog.
//
//   figure     written at once (a slide renders in tens of milliseconds), atomically
//   animation  the samples of the range (and a family's) are copied on the GUI thread, then the
//              frames are rendered and written on a thread of its own (AnimationExport, as
//              CsvExport does for a CSV), with a progress dialog that can cancel it; the plots
//              and the run go on meanwhile
//   caption    the parameters that differ from the preset last opened (setPreset), or "no preset"
//   range      the window shown, the last N input cycles, or from t0 to t1; setMarkedRange
//              prefills "from t0 to t1" (the timeline's two cursor marks)
#pragma once

#include "animation.hpp"
#include "io/exporter.hpp"
#include "io/slidedialog.hpp"
#include "sim/backgroundjob.hpp"

#include <QObject>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

class QWidget;

namespace hsui {

class DisplayUnits;
class History;
class SimController;

// The samples of the history inside the window (copied).
std::vector<hs::Sample> samplesBetween(const History& history, TimeWindow window);

// An animation written on a thread of its own; finished() comes exactly once, on the GUI thread.
class AnimationExport : public QObject {
    Q_OBJECT
public:
    // The request's slide refers to the samples in `store`, which the export keeps.
    AnimationExport(AnimationRequest request, std::vector<std::vector<hs::Sample>> store, QObject* parent = nullptr);
    // Once; destroying a running export cancels it and waits for it.
    void start();
    void cancel() { m_job.cancel(); }
    const AnimationRequest& request() const { return m_request; }

signals:
    void progress(int done, int total);
    void finished(const hsui::ExportResult& result);

private:
    AnimationRequest m_request;
    std::vector<std::vector<hs::Sample>> m_store;
    bool m_started = false;
    BackgroundJob m_job{ProgressRate{.perMille = true}}; // after what its work reads: it goes first
};

// What the exports read from the panels above io/ (the plots, the study), as values: the caller
// (MainWindow) knows the panels, and each export asks afresh, since both change as the run goes on.
struct SlideSources {
    std::function<TimeWindow()> shownWindow; // the window the time plots show
    // The family on show as its Export figure draws it (its curves refer to the family's runs; its
    // live run is not read, the exporter puts in its own), or nullopt when no family is on show.
    std::function<std::optional<Figure>()> familyOnShow;
};

class SlideExporter : public QObject {
    Q_OBJECT
public:
    SlideExporter(const SimController& controller, SlideSources sources, const DisplayUnits& units, QWidget* window);
    ~SlideExporter() override;

    // The preset the caption compares with (empty name: none, compared with the defaults).
    void setPreset(const QString& name, const hs::Parameters& parameters);
    // Prefill "from t0 to t1" (nondimensional) in the next dialogs; nullopt: the window shown.
    // The hook for the timeline's cursor marks (MainWindow::markedRange()).
    void setMarkedRange(std::optional<std::pair<double, double>> range) { m_marked = range; }
    std::optional<std::pair<double, double>> markedRange() const { return m_marked; }
    // The time cursor's instant (its exact state; nullopt: live): a figure's servo and XY plots
    // show it, with the cursor line over the plots and a line of text naming it; without one they
    // show the range's last instant. The cursor's marks are drawn dashed on the time plots.
    void setInstant(std::optional<hs::Sample> instant) { m_instant = std::move(instant); }
    void setMarks(std::vector<double> marks) { m_markTimes = std::move(marks); }
    // The dialogs start from the last accepted choices (SlideDialog::setRemember); off for tests.
    void setRememberSettings(bool on) { m_remember = on; }

    // The dialogs, then the file dialog, then the export.
    void exportFigure();
    void exportAnimation();
    // The same without any dialog (tests, scripted use). A figure is written at once; an
    // animation starts on its thread (finished() of running() reports it). The result's message
    // names what is wrong when nothing was written or started.
    ExportResult writeFigure(const SlideChoice& choice, const QString& path);
    ExportResult startAnimation(const SlideChoice& choice, const QString& target);
    AnimationExport* running() const { return m_animation; }

    // The defaults of a dialog: the scenario's name and the parameter caption.
    QString defaultTitle() const;
    QString defaultCaption() const;

signals:
    void exported(const hsui::ExportResult& result);

private:
    // The slide of a choice over the recorded run; the samples it shows go into store.
    std::optional<Slide> compose(const SlideChoice& choice, std::vector<std::vector<hs::Sample>>& store, bool animation,
                                 QString& error) const;
    void prepare(SlideDialog& dialog) const;

    const SimController& m_controller;
    SlideSources m_sources;
    const DisplayUnits& m_units;
    QWidget* m_window;
    QString m_presetName;
    hs::Parameters m_presetParameters;
    std::optional<std::pair<double, double>> m_marked;
    std::optional<hs::Sample> m_instant;
    std::vector<double> m_markTimes;
    bool m_remember = false;
    AnimationExport* m_animation = nullptr;
};

} // namespace hsui
