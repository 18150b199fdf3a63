// The instruments between the two cursor marks (the "Marks" dock tab): the stopwatch
// dt = t2 - t1 (the dwell time of a stick phase, the time between two breakaways), and for the
// signals a class measures (v, y, p1, p2, friction, driving force) the value at mark 1, at mark 2
// and the difference. A value at a mark is the event's own sample when the mark is on an event, else
// the history's sample nearest to the mark's time.
// Values in the display units (the stopwatch also in seconds when physical units are on).
#pragma once

#include "signals.hpp"

#include <QWidget>

#include <array>
#include <optional>
#include <vector>

class QLabel;

namespace hsui {

class DisplayUnits;
class EventLog;
class History;

// The readings, nondimensional: the marks' times and, per signal of markSignals(), the values at
// mark 1 and mark 2 (NaN for a mark not set).
struct MarkReadings {
    std::optional<double> t1, t2;
    std::vector<std::array<double, 2>> values;
    std::optional<double> dt() const; // t2 - t1 when both are set
    std::optional<double> difference(std::size_t signal) const;
};
// The signals of the readout: v, y, p1, p2, friction, driving_force.
const std::vector<const hs::SignalSpec*>& markSignals();
// A mark on an event (set with the cursor on it) reads the event's own sample, its exact state
// (v = 0 at a stick); any other mark the history's nearest sample.
MarkReadings readMarks(const History& history, const EventLog& events, std::optional<double> mark1,
                       std::optional<double> mark2);

class MarksReadout : public QWidget {
    Q_OBJECT
public:
    explicit MarksReadout(const DisplayUnits& units, QWidget* parent = nullptr);

    void show(const MarkReadings& readings);
    // What is shown (tests): the stopwatch line, and a cell of the table (row: the signal of
    // markSignals(); column 0 mark 1, 1 mark 2, 2 the difference).
    QString stopwatchText() const;
    QString cellText(std::size_t signal, int column) const;

private:
    const DisplayUnits& m_units;
    QLabel* m_stopwatch = nullptr;
    QLabel* m_times[2] = {};
    std::vector<QLabel*> m_names;
    std::vector<std::array<QLabel*, 3>> m_cells;
};

} // namespace hsui
