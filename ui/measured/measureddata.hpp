// Measured data in the GUI: the one imported measurement (File > Import measurement...), read on
// a reading thread (a million rows take about a second) with its units converted through the
// scenario's physical base (SimController::physicalBase()), drawn in the plots
// (MeasurementOverlay), and compared with the recorded run (the History): RMS error and R^2 per
// signal in a small table, the residuals in the plots on demand (View > Show residuals). A file
// that cannot be read leaves the previous measurement as it was and says why (line and reason).
//
// The comparison runs on the GUI thread when the history or the measurement changed, at most once
// a second and at most 5 % of the thread's time: it is one pass over both
// (hs::compareToMeasurement), 0.1 to 0.45 s for a million measured rows on a loaded 2-core machine.
#pragma once

#include "measurement.hpp"

#include <QElapsedTimer>
#include <QObject>
#include <QPointer>
#include <QString>
#include <QWidget>

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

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
    bool importing() const { return m_reading.load(); }
    // Use this measurement (e.g. from a test); null clears.
    void setMeasurement(std::shared_ptr<const hs::Measurement> m);
    // The last comparison with the recorded run (refreshed by update()).
    const hs::MeasurementComparison& comparison() const { return m_comparison; }
    // Each frame: compare anew when due (at most once a second, when something changed), soon
    // after the frame. compareNow() compares at once: never from within a frame (frameReady).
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
    void finishImport(std::shared_ptr<const hs::Measurement> m, const QString& error, double seconds);

    SimController& m_controller;
    const DisplayUnits& m_units;
    MeasurementOverlay* m_overlay = nullptr;
    QPointer<MeasuredTable> m_table; // owned here until a dock takes it
    QAction* m_import = nullptr;
    QAction* m_clear = nullptr;
    QAction* m_residuals = nullptr;
    std::shared_ptr<const hs::Measurement> m_measurement;
    hs::MeasurementComparison m_comparison;
    std::jthread m_reader;
    std::atomic<bool> m_reading{false};
    double m_readSeconds = 0;
    QElapsedTimer m_sinceCompare;
    qint64 m_compareMilliseconds = 0; // the last comparison's wall time
    bool m_comparePending = false;
    std::uint64_t m_comparedGeneration = 0;
    std::uint64_t m_comparedSamples = 0;
};

} // namespace hsui
