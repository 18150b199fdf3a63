// Measured data in the GUI: import, overlay and comparison (see measureddata.hpp).
#include "measured/measureddata.hpp"

#include "plot/measurementoverlay.hpp"
#include "plot/plotpanel.hpp"
#include "qtext.hpp"
#include "sim/simcontroller.hpp"
#include "units/displayunits.hpp"

#include <QAction>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QPointer>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>

namespace hsui {

MeasuredTable::MeasuredTable(const DisplayUnits& units, QWidget* parent) : QWidget(parent), m_units(units)
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    m_title = new QLabel(this);
    m_title->setWordWrap(true);
    m_table = new QTableWidget(static_cast<int>(hs::measuredCount), 3, this);
    m_table->setHorizontalHeaderLabels({tr("points"), tr("RMS error"), tr("R\u00B2")});
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_table->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
    m_table->setWordWrap(false);
    m_table->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_table->setMaximumHeight(150);
    layout->addWidget(m_title);
    layout->addWidget(m_table);
    layout->addStretch(1);
    show(nullptr, {});
}

void MeasuredTable::show(const hs::Measurement* m, const hs::MeasurementComparison& c)
{
    m_title->setText(m ? tr("%1: %2 rows, compared with the recorded run at the measured times")
                             .arg(QFileInfo(QString::fromStdString(m->source)).fileName())
                             .arg(m->size())
                       : tr("No measurement. File > Import measurement... reads a CSV with a t column and any of "
                            "y, v, p1, p2 (units in brackets: t[s], y[mm], p1[bar], ...)."));
    for (std::size_t k = 0; k < hs::measuredCount; ++k) {
        const auto row = static_cast<int>(k);
        const std::string_view key = hs::measuredKey(static_cast<hs::Measured>(k));
        const hs::SignalSpec& spec = *hs::findSignal(key);
        m_table->setVerticalHeaderItem(row, new QTableWidgetItem(qs(key)));
        const hs::SignalComparison& s = c.channels[k];
        const bool shown = m && s.present;
        const QString unit = m_units.unit(spec);
        const QString rms = shown && s.points > 0
                                ? QString::number(s.rms * m_units.factor(spec), 'g', 4) +
                                      (unit == QLatin1String("-") ? QString() : QLatin1Char(' ') + unit)
                                : QStringLiteral("-");
        m_table->setItem(row, 0, new QTableWidgetItem(shown ? QString::number(s.points) : QStringLiteral("-")));
        m_table->setItem(row, 1, new QTableWidgetItem(rms));
        m_table->setItem(
            row, 2, new QTableWidgetItem(shown && s.points > 0 ? QString::number(s.r2, 'f', 4) : QStringLiteral("-")));
    }
}

MeasuredData::MeasuredData(SimController& controller, PlotPanel& plots, const DisplayUnits& units, QObject* parent)
    : QObject(parent), m_controller(controller), m_units(units)
{
    m_overlay = new MeasurementOverlay(plots, units, this);
    m_table = new MeasuredTable(units);
    m_import = new QAction(tr("&Import measurement..."), this);
    m_clear = new QAction(tr("Clear &measurement"), this);
    m_clear->setEnabled(false);
    m_residuals = new QAction(tr("Show &residuals"), this);
    m_residuals->setCheckable(true);
    m_residuals->setToolTip(tr("Draw model - measured at the measured times in each plot"));
    connect(m_clear, &QAction::triggered, this, [this] { setMeasurement(nullptr); });
    connect(m_residuals, &QAction::toggled, this, [this, &plots](bool on) {
        m_overlay->setShowResiduals(on);
        plots.refreshLegend();
        showComparison();
    });
    connect(&units, &DisplayUnits::changed, this, [this] { m_table->show(measurement(), comparison()); });
    m_sinceShown.start();
}

MeasuredData::~MeasuredData()
{
    // The reading thread ends before the object it reports to (told to stop reading first).
    m_reader.stop();
    if (m_table && !m_table->parent())
        delete m_table;
}

void MeasuredData::importFile(const QString& path)
{
    const hs::PhysicalBase base = m_controller.physicalBase();
    const std::string file = path.toStdString();
    m_reader.start(
        [base, file](const BackgroundJob::Control& job) {
            hs::MeasurementReadOptions options;
            options.cancel = job.cancelFlag();
            return std::make_shared<const hs::Measurement>(hs::readMeasurementFile(file, base, options));
        },
        [this](JobOutcome<std::shared_ptr<const hs::Measurement>> outcome) { finishImport(std::move(outcome)); });
}

void MeasuredData::finishImport(JobOutcome<std::shared_ptr<const hs::Measurement>> outcome)
{
    m_readSeconds = outcome.seconds;
    if (!outcome.ok()) {
        emit importFailed(outcome.error);
        return;
    }
    setMeasurement(std::move(*outcome.value));
}

void MeasuredData::setMeasurement(std::shared_ptr<const hs::Measurement> m)
{
    m_measurement = std::move(m);
    m_running.reset(m_measurement);
    m_overlay->setMeasurement(m_measurement);
    m_clear->setEnabled(m_measurement != nullptr);
    advance(kRowsPerFrame);
    showComparison();
    emit measurementChanged();
}

void MeasuredData::update()
{
    advance(kRowsPerFrame);
}

void MeasuredData::compareNow()
{
    advance(0);
    showComparison();
}

void MeasuredData::advance(std::size_t maxRows)
{
    if (!m_measurement)
        return;
    const History& history = m_controller.history();
    // A reset (or any clear of the history) starts the comparison again.
    if (m_controller.generation() != m_comparedGeneration || history.clears() != m_comparedClears) {
        m_comparedGeneration = m_controller.generation();
        m_comparedClears = history.clears();
        m_running.reset(m_measurement);
        m_shownCurrent = false;
    }
    const std::size_t before = m_running.rowsDone();
    const bool caughtUp = m_running.advance(
        history.size(), [&history](std::size_t i) -> const hs::Sample& { return history.at(i); }, maxRows);
    m_shownCurrent = m_shownCurrent && m_running.rowsDone() == before;
    // Rows left over: go on in the next turn of the event loop, even with no new frame (paused).
    if (!caughtUp && !m_continuePending) {
        m_continuePending = true;
        QTimer::singleShot(16, this, [this] {
            m_continuePending = false;
            advance(kRowsPerFrame);
        });
    }
    // The table and the residual traces (a redraw of the whole record) at most every 250 ms.
    if (!m_shownCurrent && (caughtUp || m_sinceShown.elapsed() >= 250) && m_sinceShown.elapsed() >= 250)
        showComparison();
}

void MeasuredData::showComparison()
{
    m_sinceShown.restart();
    m_shownCurrent = true;
    m_overlay->setResiduals(&m_running.comparison().residual);
    m_table->show(measurement(), comparison());
    emit compared();
}

} // namespace hsui
