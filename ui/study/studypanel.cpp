// The study panel: description, family legend, family computation and export (see studypanel.hpp).
#include "study/studypanel.hpp"

#include "io/exportdialog.hpp"
#include "plot/familyoverlay.hpp"
#include "qtext.hpp"
#include "study/studyrunner.hpp"

#include <QDir>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

namespace hsui {

StudyPanel::StudyPanel(FamilyOverlay& overlay, QWidget* parent) : QWidget(parent), m_overlay(overlay)
{
    m_runner = new StudyRunner(this);
    auto* layout = new QVBoxLayout(this);

    // What is loaded and what to look for.
    m_title = new QLabel(this);
    m_title->setWordWrap(true);
    QFont bold = m_title->font();
    bold.setBold(true);
    m_title->setFont(bold);
    m_description = new QLabel(this);
    m_description->setWordWrap(true);
    m_description->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_description->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    layout->addWidget(m_title);
    layout->addWidget(m_description);
    layout->addSpacing(8);

    // The family: legend, progress, actions.
    m_legend = new QLabel(this);
    m_legend->setWordWrap(true);
    m_note = new QLabel(this);
    m_note->setWordWrap(true);
    m_progress = new QProgressBar(this);
    m_progress->setVisible(false);
    m_cancel = new QPushButton(tr("Cancel"), this);
    m_cancel->setVisible(false);
    m_clear = new QPushButton(tr("Clear family"), this);
    m_exportCsv = new QPushButton(tr("Export CSVs..."), this);
    m_exportCsv->setToolTip(tr("One CSV per member (and its scenario file) into a folder"));
    m_exportFigure = new QPushButton(tr("Export figure..."), this);
    m_exportFigure->setToolTip(tr("The four plots with one curve per member and a legend (PNG or SVG)"));
    layout->addWidget(m_legend);
    layout->addWidget(m_note);
    auto* progressRow = new QHBoxLayout();
    progressRow->addWidget(m_progress, 1);
    progressRow->addWidget(m_cancel);
    layout->addLayout(progressRow);
    // Two rows, so that the panel stays narrow beside the plots.
    auto* buttons = new QGridLayout();
    buttons->addWidget(m_clear, 0, 0);
    buttons->addWidget(m_exportCsv, 1, 0);
    buttons->addWidget(m_exportFigure, 1, 1);
    layout->addLayout(buttons);
    layout->addStretch(1);

    connect(m_runner, &StudyRunner::progress, this, [this](int done, int total) {
        m_progress->setRange(0, total);
        m_progress->setValue(done);
    });
    connect(m_runner, &StudyRunner::finished, this, &StudyPanel::onFamilyComputed);
    connect(m_cancel, &QPushButton::clicked, m_runner, &StudyRunner::cancel);
    connect(m_clear, &QPushButton::clicked, this, &StudyPanel::clearFamily);
    connect(m_exportCsv, &QPushButton::clicked, this, &StudyPanel::exportCsvFiles);
    connect(m_exportFigure, &QPushButton::clicked, this, &StudyPanel::exportFigure);
    showLegend();
}

const QString& StudyPanel::description() const
{
    return m_descriptionText;
}

void StudyPanel::showScenario(const hs::Scenario& scenario)
{
    m_title->setText(qs(scenario.name));
    m_descriptionText = qs(scenario.description);
    m_description->setText(m_descriptionText.isEmpty() ? tr("(no description)") : m_descriptionText);
    clearFamily();
    if (scenario.family.empty())
        return;

    // Compute the family in the background; the runner refuses while a cancelled run winds down,
    // in which case the new family starts when that one has ended.
    m_pending = Family{qs(scenario.name), scenario, {}};
    m_note->setText(tr("Computing the family of %1...").arg(qs(scenario.family.parameter)));
    m_progress->setRange(0, static_cast<int>(scenario.family.values.size()));
    m_progress->setValue(0);
    m_progress->setVisible(true);
    m_cancel->setVisible(true);
    m_pendingRunning = !m_runner->busy() && m_runner->startFamily(scenario);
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
        m_pendingRunning = m_runner->startFamily(m_pending.base);
        return;
    }
    hs::SweepResult result = m_runner->sweepResult();
    m_progress->setVisible(false);
    m_cancel->setVisible(false);
    Family family = std::move(m_pending);
    m_pending = {};
    m_pendingRunning = false;
    if (!result.error.empty()) {
        m_note->setText(qs(result.error));
        return;
    }
    if (result.cancelled) {
        m_note->setText(tr("Family cancelled after %1 of %2 runs; nothing drawn.").arg(result.runs.size()).arg(result.values.size()));
        return;
    }
    family.sweep = std::move(result);
    showFamily(std::move(family));
}

void StudyPanel::showFamily(Family family)
{
    m_family = std::move(family);
    m_overlay.setFamily(familyCurves(m_family.sweep));
    // Runs that failed are named; the others are drawn.
    QStringList failed;
    for (const hs::SweepRun& run : m_family.sweep.runs)
        if (run.status != hs::AdvanceStatus::Ok)
            failed << QStringLiteral("%1 = %2: %3").arg(qs(m_family.sweep.key)).arg(run.value).arg(qs(run.message));
    m_note->setText(failed.isEmpty() ? tr("Live run: rewound and paused; press Run to draw it over the family.")
                                     : tr("Failed runs (drawn up to the failure): %1").arg(failed.join(QStringLiteral("; "))));
    showLegend();
    emit familyShown(m_overlay.duration());
}

void StudyPanel::clearFamily()
{
    const bool had = !m_family.empty();
    m_runner->cancel();
    m_family = {};
    m_pending = {};
    m_pendingRunning = false;
    m_overlay.clear();
    m_note->clear();
    m_progress->setVisible(false);
    m_cancel->setVisible(false);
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
    if (!any) {
        m_legend->setText(tr("No family on show. Presets with several values, and Study > Parameter sweep, draw one."));
        return;
    }
    // One swatch per member, in the colour of its curves.
    QString html = tr("<b>Family: %1</b><br>").arg(qs(m_family.sweep.key).toHtmlEscaped());
    const QStringList labels = m_overlay.labels();
    for (int i = 0; i < labels.size(); ++i)
        html += QStringLiteral("<span style='color:%1'>&#9644;&#9644;</span>&nbsp;%2<br>")
                    .arg(m_overlay.color(i).name(), labels[i].toHtmlEscaped());
    html += tr("<span style='color:gray'>live run in the signal colours</span>");
    m_legend->setText(html);
}

void StudyPanel::exportCsvFiles()
{
    const QString folder = askExportFolder(this, tr("Folder for the family's CSV files"));
    if (folder.isEmpty())
        return;
    const ExportResult result = exportFamilyCsv(folder, m_family);
    if (result.ok)
        rememberExportFolder(folder);
    emit exported(result);
}

void StudyPanel::exportFigure()
{
    const QString path = askSavePath(this, tr("Export family figure"), QStringLiteral("family.png"),
                                     tr("PNG images (*.png);;SVG images (*.svg)"));
    if (path.isEmpty())
        return;
    const ExportResult result = exportFamilyFigure(path, m_family);
    if (result.ok)
        rememberExportFolder(path);
    emit exported(result);
}

} // namespace hsui
