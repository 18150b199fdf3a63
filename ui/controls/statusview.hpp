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
    QString speedText() const;

    // The widest the warnings label gets (the whole text is its tooltip).
    static constexpr int warningWidth = 320;
    // How long a message cut to fit stays (Qt does not tell the original timeout).
    static constexpr int elidedMessageMs = 12000;

private:
    void showSpeed(const ModelStatus& status);

    bool m_eliding = false;
    SlidingCount m_stuckCount;
    QString m_elidedShown;
    QString m_warningsText;
    QLabel* m_time = nullptr;
    QLabel* m_speed = nullptr;
    QLabel* m_stuck = nullptr;
    QLabel* m_events = nullptr;
    QLabel* m_history = nullptr;
    QLabel* m_warnings = nullptr;
};

} // namespace hsui
