// The study panel: description, family legend, family computation and export (see studypanel.hpp).
#include "study/studypanel.hpp"

#include "figurestyle.hpp"
#include "figurewindow.hpp"
#include "io/exportdialog.hpp"
#include "memory_budget.hpp"
#include "plot/familyoverlay.hpp"
#include "qtext.hpp"
#include "study/studyrunner.hpp"
#include "study_io.hpp"
#include "units/displayunits.hpp"

#include <QCheckBox>
#include <QDir>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QProgressDialog>
#include <QPushButton>
#include <QScrollArea>
#include <QVBoxLayout>

namespace hsui {

namespace {

// The parameters worth naming for a scenario: the load, friction and valve, and the input's own
// (the sine's or the step's, the dither when it is on), in the panel's order.
bool worthNaming(const hs::ParamSpec& spec, const hs::Parameters& p)
{
    if (spec.isChoice())
        return false;
    const bool sine = p.input == hs::InputKind::Sine;
    if (spec.group == "Load" || spec.group == "Friction" || spec.group == "Valve")
        return true;
    if (spec.key == "amplitude" || spec.key == "omega")
        return sine;
    if (spec.key == "step" || spec.key == "feedback_gain")
        return !sine;
    if (spec.key == "dither_amplitude" || spec.key == "dither_omega")
        return p.dither_amplitude > 0;
    return false;
}

} // namespace

StudyPanel::StudyPanel(FamilyOverlay& overlay, const DisplayUnits& units, QWidget* parent)
    : QWidget(parent), m_overlay(overlay), m_units(units)
{
    m_runner = new StudyRunner(this);
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);

    // The texts, scrolled, so that a long description or family is never cut off in a short dock.
    m_scroll = new QScrollArea(this);
    m_scroll->setWidgetResizable(true);
    m_scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    m_scroll->setFrameShape(QFrame::NoFrame);
    auto* texts = new QWidget(m_scroll);
    auto* layout = new QVBoxLayout(texts);
    auto wrapped = [texts] {
        auto* label = new QLabel(texts);
        label->setWordWrap(true);
        label->setAlignment(Qt::AlignTop | Qt::AlignLeft);
        return label;
    };

    // What is loaded and what to look for, and its values in the display units.
    m_title = wrapped();
    QFont bold = m_title->font();
    bold.setBold(true);
    m_title->setFont(bold);
    m_description = wrapped();
    m_description->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_values = wrapped();
    m_values->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(m_title);
    layout->addWidget(m_description);
    layout->addWidget(m_values);
    layout->addSpacing(8);
    // The family: legend and notes.
    m_legend = wrapped();
    m_note = wrapped();
    layout->addWidget(m_legend);
    layout->addWidget(m_note);
    layout->addStretch(1);
    m_scroll->setWidget(texts);
    outer->addWidget(m_scroll, 1);

    // Progress and actions, always in sight under the texts; two buttons a row, so that the panel
    // stays narrow beside the plots (the dock cannot get narrower than they are).
    m_buttons = new QWidget(this);
    auto* bar = new QGridLayout(m_buttons);
    m_progress = new QProgressBar(m_buttons);
    m_progress->setVisible(false);
    m_cancel = new QPushButton(tr("Cancel"), m_buttons);
    m_cancel->setVisible(false);
    m_wholeRun = new QCheckBox(tr("Whole run"), m_buttons);
    m_wholeRun->setToolTip(tr("Show the family from t = 0; unticked, the plots show its last %1 input periods, "
                              "as hydroservo-cli figures does")
                               .arg(figurePeriods));
    m_clear = new QPushButton(tr("Clear family"), m_buttons);
    m_exportCsv = new QPushButton(tr("Export CSVs..."), m_buttons);
    m_exportCsv->setToolTip(tr("One CSV per member (and its scenario file) into a folder"));
    m_exportFigure = new QPushButton(tr("Export figure..."), m_buttons);
    m_exportFigure->setToolTip(tr("What the plots show: the window, one curve and stuck lane per member, the live "
                                  "run, a legend (PNG or SVG)"));
    bar->addWidget(m_progress, 0, 0);
    bar->addWidget(m_cancel, 0, 1);
    bar->addWidget(m_wholeRun, 1, 0);
    bar->addWidget(m_clear, 1, 1);
    bar->addWidget(m_exportCsv, 2, 0);
    bar->addWidget(m_exportFigure, 2, 1);
    outer->addWidget(m_buttons);

    connect(m_runner, &StudyRunner::progress, this, [this](int done, int total) {
        m_progress->setRange(0, total);
        m_progress->setValue(done);
    });
    connect(m_runner, &StudyRunner::finished, this, &StudyPanel::onFamilyComputed);
    connect(m_runner, &StudyRunner::estimate, this, [this](const QString& text) {
        if (m_pendingRunning && !m_pendingNote.isEmpty())
            m_note->setText(m_pendingNote + QStringLiteral(" ") + text);
    });
    connect(m_cancel, &QPushButton::clicked, m_runner, &StudyRunner::cancel);
    connect(m_clear, &QPushButton::clicked, this, &StudyPanel::clearFamily);
    connect(m_exportCsv, &QPushButton::clicked, this, &StudyPanel::exportCsvFiles);
    connect(m_exportFigure, &QPushButton::clicked, this, &StudyPanel::exportFigure);
    connect(m_wholeRun, &QCheckBox::toggled, this, [this] {
        if (!family().empty())
            emit familyWindowWanted(familyWindowLength());
    });
    connect(&m_units, &DisplayUnits::changed, this, [this] {
        showTexts();
        showLegend();
    });
    showTexts();
    showLegend();
}

// An export being written is abandoned (nothing is written) by the job before the panel goes.
StudyPanel::~StudyPanel() = default;

const Family& StudyPanel::family() const
{
    static const Family none;
    return m_family ? *m_family : none;
}

const QString& StudyPanel::description() const
{
    return m_descriptionText;
}

QString StudyPanel::valuesText() const
{
    return m_values->text();
}

QString StudyPanel::noteText() const
{
    return m_note->text();
}

void StudyPanel::showScenario(const hs::Scenario& scenario)
{
    clearFamily();
    m_scenario = scenario;
    showTexts();
    if (scenario.family.empty())
        return;

    // Every member's samples are held: against the memory cap before anything runs.
    const hs::ParamSpec* spec = hs::findParameter(scenario.family.parameter);
    if (spec) {
        const hs::MemoryEstimate need = hs::sweepMemory(scenario, *spec, scenario.family.values);
        if (std::string e = hs::checkMemory("The family's " + std::to_string(scenario.family.values.size()) + " runs",
                                            need, hs::memoryCap(), "");
            !e.empty()) {
            m_note->setText(tr("%1. Nothing was computed: give the scenario fewer values, a shorter duration or a "
                               "coarser output step, or raise the cap with %2 (set before the GUI starts).")
                                .arg(qs(e), qs(hs::capWaysOut({}))));
            return;
        }
    }

    // Compute the family in the background; the runner refuses while a cancelled run winds down,
    // in which case the new family starts when that one has ended.
    m_pending = Family{qs(scenario.name), scenario, {}, qs(scenario.description)};
    m_pendingNote = tr("Computing the family of %1...").arg(spec ? qs(spec->symbol) : qs(scenario.family.parameter));
    m_note->setText(m_pendingNote);
    m_progress->setRange(0, static_cast<int>(scenario.family.values.size()));
    m_progress->setValue(0);
    m_progress->setVisible(true);
    m_cancel->setVisible(true);
    m_pendingRunning = !m_runner->busy() && m_runner->startFamily(scenario, m_pending);
}

// The title, the description and the values: the family's when a custom sweep is on show,
// otherwise the scenario's. Preset texts are written in nondimensional values; in physical units
// the values line gives them converted.
void StudyPanel::showTexts()
{
    const Family& f = family();
    const bool sweep = !f.empty() && f.description.isEmpty();
    const hs::Scenario& shown = sweep ? f.base : m_scenario;
    m_title->setText(sweep ? f.title : qs(m_scenario.name));
    m_descriptionText = sweep ? sweepDescription(f, m_units) : qs(m_scenario.description);
    m_description->setText(m_descriptionText.isEmpty() ? tr("(no description)") : m_descriptionText);
    QStringList values;
    for (const hs::ParamSpec& spec : hs::parameterTable())
        if (worthNaming(spec, shown.parameters) && !(sweep && spec.key == f.sweep.key))
            values << qs(hs::memberLegend(spec, hs::getValue(shown.parameters, spec), m_units.factor(spec),
                                          m_units.unit(spec).toStdString()));
    const QString header = m_units.physical()
                               ? tr("<i>Numbers in the text are nondimensional (docs/model.md). In physical units:</i>")
                               : tr("<i>Values (nondimensional, as in the text):</i>");
    m_values->setText(header + QStringLiteral("<br>") + values.join(QStringLiteral(", ")).toHtmlEscaped());
}

void StudyPanel::onFamilyComputed()
{
    // Nothing wanted any more (cleared, or a scenario without a family loaded meanwhile).
    if (m_pending.base.family.empty()) {
        m_progress->setVisible(false);
        m_cancel->setVisible(false);
        return;
    }
    // A superseded family has wound down: start the one now wanted.
    if (!m_pendingRunning) {
        m_pendingRunning = m_runner->startFamily(m_pending.base, m_pending);
        return;
    }
    // The family as the study thread built it (the pending texts and base, the runs moved in):
    // taken over, not copied; the runner keeps no share of it.
    std::shared_ptr<const Family> computed = m_runner->sweepFamily();
    m_runner->releaseSweep();
    m_progress->setVisible(false);
    m_cancel->setVisible(false);
    m_pending = {};
    m_pendingRunning = false;
    m_pendingNote.clear();
    if (!computed)
        return;
    const hs::SweepResult& result = computed->sweep;
    if (!result.error.empty()) {
        m_note->setText(qs(result.error));
        return;
    }
    if (result.cancelled) {
        m_note->setText(tr("Family cancelled after %1 of %2 runs; nothing drawn.")
                            .arg(result.runs.size())
                            .arg(result.values.size()));
        return;
    }
    showFamily(std::move(computed));
}

void StudyPanel::showFamily(std::shared_ptr<const Family> family)
{
    if (!family) {
        clearFamily();
        return;
    }
    m_family = std::move(family);
    // The overlay draws the family's own samples (it keeps a share of the family alive).
    m_overlay.setFamily(familyCurves(m_family->sweep), m_family);
    // Runs that failed are named; the others are drawn.
    QStringList failed;
    const QStringList labels = familyLabels(m_family->sweep, &m_units);
    for (std::size_t k = 0; k < m_family->sweep.runs.size(); ++k)
        if (const hs::SweepRun& run = m_family->sweep.runs[k]; run.status != hs::AdvanceStatus::Ok)
            failed << QStringLiteral("%1: %2").arg(labels[static_cast<qsizetype>(k)], qs(run.message));
    m_note->setText(failed.isEmpty()
                        ? tr("Live run: rewound and paused at t = 0; press Run to draw the current parameters over "
                             "the family (it enters the window when it reaches its start and pauses at its end).")
                        : tr("Failed runs (drawn up to the failure): %1").arg(failed.join(QStringLiteral("; "))));
    showTexts();
    showLegend();
    emit familyShown(m_overlay.duration());
    emit familyWindowWanted(familyWindowLength());
}

double StudyPanel::familyWindowLength() const
{
    const double end = m_overlay.duration();
    if (m_wholeRun->isChecked())
        return end;
    return figureWindow(family().base.parameters, 0.0, end).length();
}

void StudyPanel::clearFamily()
{
    const bool had = !family().empty();
    m_runner->cancel();
    m_family.reset();
    m_pending = {};
    m_pendingRunning = false;
    m_pendingNote.clear();
    m_overlay.clear();
    m_note->clear();
    m_progress->setVisible(false);
    m_cancel->setVisible(false);
    showTexts();
    showLegend();
    if (had)
        emit familyCleared();
}

QString StudyPanel::legendText() const
{
    return m_legend->text();
}

void StudyPanel::showLegend()
{
    const bool any = m_overlay.curveCount() > 0;
    m_clear->setEnabled(any);
    m_exportCsv->setEnabled(any);
    m_exportFigure->setEnabled(any);
    m_wholeRun->setEnabled(any);
    if (!any) {
        m_legend->setText(tr("No family on show. Presets with several values, and Study > Parameter sweep, draw one."));
        return;
    }
    // One swatch per member, in the colour of its curves and lane, labelled with the panel's
    // symbol in the display units; then the live run.
    const hs::SweepResult& sweep = family().sweep;
    const hs::ParamSpec* spec = hs::findParameter(sweep.key);
    QString html = tr("<b>Family: %1</b> (%2)<br>")
                       .arg(spec ? qs(spec->symbol).toHtmlEscaped() : qs(sweep.key), qs(sweep.key).toHtmlEscaped());
    const QStringList labels = familyLabels(sweep, &m_units);
    QStringList drawn;
    for (std::size_t k = 0; k < sweep.runs.size(); ++k) {
        if (sweep.runs[k].samples.empty())
            continue;
        const QString& label = labels[static_cast<qsizetype>(k)];
        html += QStringLiteral("<span style='color:%1'>&#9644;&#9644;</span>&nbsp;%2<br>")
                    .arg(m_overlay.color(static_cast<int>(drawn.size())).name(), label.toHtmlEscaped());
        drawn << label;
    }
    m_overlay.setLegendLabels(drawn);
    html += tr("<span style='color:%1'><b>&#9644;&#9644;</b></span>&nbsp;live run (current parameters)<br>")
                .arg(style::liveOverFamilyColor.name());
    html +=
        tr("<span style='color:gray'>Stuck: one lane per member at the top of each plot, the live run's last.</span>");
    m_legend->setText(html);
}

Figure StudyPanel::figureOnShow(std::vector<hs::Sample>& live) const
{
    Figure figure;
    const Family& f = family();
    if (f.empty())
        return figure;
    figure.title = f.title;
    figure.subtitle = m_descriptionText;
    figure.window = m_overlay.shownWindow();
    figure.units = figureUnits(m_units);
    const QStringList labels = familyLabels(f.sweep, &m_units);
    for (std::size_t k = 0; k < f.sweep.runs.size(); ++k)
        if (!f.sweep.runs[k].samples.empty())
            figure.curves.push_back({labels[static_cast<qsizetype>(k)], f.sweep.runs[k].samples});
    live = m_liveSource ? m_liveSource(*figure.window) : std::vector<hs::Sample>{};
    figure.live = {tr("live run (current parameters)"), live};
    return figure;
}

void StudyPanel::exportCsvFiles()
{
    const QString folder = askExportFolder(this, tr("Folder for the family's CSV files"));
    if (folder.isEmpty())
        return;
    exportCsvInBackground(folder);
}

bool StudyPanel::exportCsvInBackground(const QString& folder)
{
    if (m_csvJob.running() || !m_family || m_family->empty())
        return false;
    // The thread holds its own share of the family: a family cleared meanwhile is still written.
    std::shared_ptr<const Family> family = m_family;
    std::size_t rows = 0;
    for (const hs::SweepRun& run : family->sweep.runs)
        rows += run.samples.size();
    auto* busy = new QProgressDialog(tr("Writing the family's %1 CSV files (%2 rows) to %3 ...")
                                         .arg(family->sweep.runs.size())
                                         .arg(rows)
                                         .arg(QDir::toNativeSeparators(folder)),
                                     tr("Cancel"), 0, 1000, this);
    busy->setWindowTitle(tr("Export CSVs"));
    busy->setWindowModality(Qt::WindowModal);
    busy->setMinimumDuration(400);
    busy->setAutoClose(false);
    busy->setAutoReset(false);
    busy->setValue(0);
    connect(busy, &QProgressDialog::canceled, this, [this] { m_csvJob.cancel(); });
    return m_csvJob.start(
        [family, folder, busy](const BackgroundJob::Control& job) {
            return exportFamilyCsv(folder, *family, [&job, busy](std::size_t done, std::size_t total) {
                job.progress(done, total,
                             [busy, permille = BackgroundJob::permille(done, total)] { busy->setValue(permille); });
                return !job.cancelled();
            });
        },
        [this, folder, busy](const JobOutcome<ExportResult>& outcome) {
            busy->reset();
            busy->deleteLater();
            const ExportResult result = exportOutcome(outcome);
            if (result.ok)
                rememberExportFolder(folder);
            emit exported(result);
        });
}

void StudyPanel::exportFigure()
{
    const QString path = askSavePath(this, tr("Export family figure"), QStringLiteral("family.png"),
                                     tr("PNG images (*.png);;SVG images (*.svg)"));
    if (path.isEmpty())
        return;
    std::vector<hs::Sample> live;
    const ExportResult result = exportFamilyFigure(path, figureOnShow(live));
    if (result.ok)
        rememberExportFolder(path);
    emit exported(result);
}

} // namespace hsui
