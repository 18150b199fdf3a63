// The status bar's read-outs: simulated time (nondimensional and in seconds via T_c), achieved
// speed against real time, stuck fraction over the plotted window, event counts, the history
// size against its cap, and the model's warnings (chattering, end stop, cavitation) as text.
#pragma once

#include "sim/history.hpp"
#include "sim/samplechannel.hpp"

#include <QObject>

class QLabel;
class QStatusBar;

namespace hsui {

class StatusView : public QObject {
    Q_OBJECT
public:
    StatusView(QStatusBar& bar, QObject* parent = nullptr);

    // window: the plotted time span (nondimensional), for the stuck fraction.
    void update(const ModelStatus& status, const History& history, double timeScale, double window);
    QString warningsText() const;

private:
    QLabel* m_time = nullptr;
    QLabel* m_speed = nullptr;
    QLabel* m_stuck = nullptr;
    QLabel* m_events = nullptr;
    QLabel* m_history = nullptr;
    QLabel* m_warnings = nullptr;
};

} // namespace hsui
