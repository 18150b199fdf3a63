// Runs one study at a time (a parameter sweep, a scenario's family, or a frequency response) on a
// background std::thread, so the GUI stays responsive while the model computes many runs.
//
// Threads: the study's inputs are copied into the thread when it starts; the thread owns the
// result until the study ends and then hands it over, moved into a queued call, to the GUI
// thread. Progress goes the same way (queued calls carrying two integers). The only state both
// threads touch is the std::atomic<bool> cancel flag. Destroying the runner cancels the study and
// joins the thread; queued calls to a destroyed runner are dropped by Qt.
#pragma once

#include "study.hpp"

#include <QObject>
#include <QString>

#include <atomic>
#include <memory>
#include <thread>

namespace hsui {

class StudyRunner : public QObject {
    Q_OBJECT
public:
    enum class Kind { None, Sweep, FrequencyResponse };

    explicit StudyRunner(QObject* parent = nullptr);
    ~StudyRunner() override;

    // Start a study; false (and nothing started) while another one runs.
    bool startSweep(const hs::Scenario& base, const std::string& key, std::vector<double> values);
    bool startFamily(const hs::Scenario& scenario);
    bool startFrequencyResponse(const hs::Parameters& base, const hs::FrequencyResponseOptions& options);
    // Ask the running study to stop soon; it ends with cancelled = true and the runs done so far.
    void cancel();

    bool busy() const { return m_busy; }
    Kind kind() const { return m_kind; }
    // The last finished study of each kind (valid after finished()).
    const hs::SweepResult& sweepResult() const { return m_sweep; }
    const hs::FrequencyResponse& frequencyResult() const { return m_frequency; }

signals:
    void progress(int done, int total);
    // The study ended (normally, cancelled or refused): read the result of kind().
    void finished();

private:
    bool launch(Kind kind);
    hs::StudyOptions options();
    void join();

    std::thread m_thread;
    std::atomic<bool> m_cancel{false};
    bool m_busy = false;
    Kind m_kind = Kind::None;
    hs::SweepResult m_sweep;
    hs::FrequencyResponse m_frequency;
};

} // namespace hsui
