// Measured data in the GUI: the one imported measurement (File > Import measurement...), read on
// a BackgroundJob (a million rows take about a second) with its units converted through the
// scenario's physical base (SimController::physicalBase()), drawn in the plots
// (MeasurementOverlay), and compared with the recorded run (the History): RMS error and R^2 per
// signal in a small table, the residuals in the plots on demand (View > Show residuals). A file
// that cannot be read leaves the previous measurement as it was and says why (line and reason).
//
// The comparison follows the run (hs::RunningComparison): each frame compares only the measured
// rows the run has reached since the last frame, at most kRowsPerFrame (50,000, about 2.5 ms) of them, reading the
// history in place (no copy, no reordering of the ring), so a frame's cost is bounded whatever the
// record's length; a million-row record is caught up over a few frames. A reset of the run starts
// the comparison again. The table and the residual traces are refreshed at most every 250 ms.
#pragma once

#include "measurement.hpp"
#include "sim/backgroundjob.hpp"

#include <QElapsedTimer>
#include <QObject>
#include <QPointer>
#include <QString>
#include <QWidget>

#include <cstdint>
#include <memory>

class QAction;
class QLabel;
class QTableWidget;

namespace hsui {

class DisplayUnits;
class MeasurementOverlay;
class PlotPanel;
class SimController;

// The table of the comparison: per signal, the points compared, RMS (display units) and R^2.
class MeasuredTable : public QWidget {
    Q_OBJECT
public:
    explicit MeasuredTable(const DisplayUnits& units, QWidget* parent = nullptr);
    void show(const hs::Measurement* m, const hs::MeasurementComparison& c);
    QTableWidget* table() const { return m_table; }
    QLabel* title() const { return m_title; }

private:
    const DisplayUnits& m_units;
    QLabel* m_title = nullptr;
    QTableWidget* m_table = nullptr;
};

class MeasuredData : public QObject {
    Q_OBJECT
public:
    MeasuredData(SimController& controller, PlotPanel& plots, const DisplayUnits& units, QObject* parent = nullptr);
    ~MeasuredData() override;

    // The measurement on show, or null.
    const hs::Measurement* measurement() const { return m_measurement.get(); }
    std::shared_ptr<const hs::Measurement> shared() const { return m_measurement; }
    // Read a file on the reading thread (ignored while one is read); measurementChanged() or
    // importFailed() when it is done.
    void importFile(const QString& path);
    bool importing() const { return m_reader.running(); }
    // Use this measurement (e.g. from a test); null clears.
    void setMeasurement(std::shared_ptr<const hs::Measurement> m);
    // The comparison with the recorded run so far (advanced by update()).
    const hs::MeasurementComparison& comparison() const { return m_running.comparison(); }
    // Each frame: compare the rows the run reached since the last frame (at most kRowsPerFrame).
    // compareNow() catches up at once (every reached row; a test, or a single explicit request).
    static constexpr std::size_t kRowsPerFrame = 50'000;
    void update();
    void compareNow();

    QAction* importAction() const { return m_import; }
    QAction* clearAction() const { return m_clear; }
    QAction* residualsAction() const { return m_residuals; }
    MeasuredTable* tableWidget() const { return m_table; }
    MeasurementOverlay& overlay() const { return *m_overlay; }
    // The wall time of the last import's reading, in seconds.
    double lastReadSeconds() const { return m_readSeconds; }

signals:
    void measurementChanged();
    void importFailed(const QString& message);
    void compared();

private:
    void finishImport(JobOutcome<std::shared_ptr<const hs::Measurement>> outcome);

    SimController& m_controller;
    const DisplayUnits& m_units;
    MeasurementOverlay* m_overlay = nullptr;
    QPointer<MeasuredTable> m_table; // owned here until a dock takes it
    QAction* m_import = nullptr;
    QAction* m_clear = nullptr;
    QAction* m_residuals = nullptr;
    std::shared_ptr<const hs::Measurement> m_measurement;
    hs::RunningComparison m_running;
    void advance(std::size_t maxRows);
    void showComparison();
    double m_readSeconds = 0;
    QElapsedTimer m_sinceShown;
    bool m_shownCurrent = true;
    bool m_continuePending = false; // the table and the residuals show the comparison as it is
    std::uint64_t m_comparedGeneration = 0;
    std::uint64_t m_comparedClears = 0;
    BackgroundJob m_reader; // cancelled on destruction: a long read (a FIFO) ends at once
};

} // namespace hsui
