// Runs one study at a time (a parameter sweep, a scenario's family, or a frequency response) on a
// BackgroundJob (sim/backgroundjob.hpp), so the GUI stays responsive while the model computes many
// runs.
//
// Threads: the study's inputs are copied into the job when it starts; the job owns the result
// until the study ends and then hands it over to the GUI thread. A sweep's result is moved into
// its Family on the study thread and handed over as a std::shared_ptr<const Family>: the GUI
// thread never copies a study's samples (the study panel, the plots' overlay and the CSV export
// share that one copy). Progress goes the same way (queued calls carrying two integers), and so
// does the sweep's cost estimate (cost_estimate.hpp: from about every quarter second of its runs,
// the text "about 3 h left (...)"). The only state both threads touch is the job's cancel flag.
// Destroying the runner cancels the study and joins the thread; nothing is delivered after.
#pragma once

#include "sim/backgroundjob.hpp"
#include "study.hpp"
#include "study/family.hpp"

#include <QObject>
#include <QString>

#include <memory>

namespace hsui {

class StudyRunner : public QObject {
    Q_OBJECT
public:
    enum class Kind { None, Sweep, FrequencyResponse };

    explicit StudyRunner(QObject* parent = nullptr);

    // Start a study; false (and nothing started) while another one runs. A sweep's family is
    // `shell` (its title, base and description) with the result moved in.
    bool startSweep(const hs::Scenario& base, const std::string& key, std::vector<double> values, Family shell = {});
    bool startFamily(const hs::Scenario& scenario, Family shell = {});
    bool startFrequencyResponse(const hs::Parameters& base, const hs::FrequencyResponseOptions& options);
    // Ask the running study to stop soon; it ends with cancelled = true and the runs done so far.
    void cancel();

    bool busy() const { return m_job.running(); }
    Kind kind() const { return m_kind; }
    // The last finished study of each kind (valid after finished()); a sweep as its family, shared.
    const hs::SweepResult& sweepResult() const;
    std::shared_ptr<const Family> sweepFamily() const { return m_sweep; }
    // Drop the runner's share of the last sweep (a family on show keeps its own).
    void releaseSweep() { m_sweep.reset(); }
    const hs::FrequencyResponse& frequencyResult() const { return m_frequency; }

signals:
    void progress(int done, int total);
    // A sweep's expected time left, once its runs have gone for half a second ("about 3 h left
    // (82,000 steps per time unit)"), then about every quarter second.
    void estimate(const QString& text);
    // The study ended (normally, cancelled or refused): read the result of kind().
    void finished();

private:
    hs::StudyOptions options(const BackgroundJob::Control& job);

    Kind m_kind = Kind::None;
    std::shared_ptr<const Family> m_sweep;
    hs::FrequencyResponse m_frequency;
    BackgroundJob m_job;
};

} // namespace hsui
