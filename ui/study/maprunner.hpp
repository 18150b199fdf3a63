// Runs one regime map (model/regime_map.hpp buildMap) on a BackgroundJob (sim/backgroundjob.hpp), so that the GUI
// thread never waits for it. Each refinement round's points are run in chunks (a few per worker
// thread) and every chunk, once run, is handed to the GUI thread in a queued call: the map fills
// in while it computes. When the map ends (done, cancelled or refused) the runner's points are
// replaced by buildMap's own result, in its order, and finished() is emitted.
//
// Threads: the scenario and options are copied into the job; the only state both threads touch
// is the job's cancel flag. Destroying the runner cancels the map and joins the thread; nothing
// is delivered after.
#pragma once

#include "map_overlay.hpp"
#include "regime_map.hpp"
#include "scenario.hpp"
#include "sim/backgroundjob.hpp"

#include <QObject>

#include <vector>

namespace hsui {

class MapRunner : public QObject {
    Q_OBJECT
public:
    explicit MapRunner(QObject* parent = nullptr);

    // Start a map; false (and nothing started) while another runs or the options are refused
    // (hs::checkMapOptions: error() says why).
    bool start(const hs::Scenario& base, const hs::MapOptions& options, unsigned threads = 0);
    // Ask the map to stop soon; it ends with result().cancelled and the points run so far.
    void cancel() { m_job.cancel(); }

    bool busy() const { return m_job.running(); }
    const hs::MapOptions& options() const { return m_options; }
    const hs::Scenario& base() const { return m_base; }
    // The points known so far (all of them after finished()).
    const std::vector<hs::MapPoint>& points() const { return m_points; }
    // The finished map (valid after finished()).
    const hs::MapResult& result() const { return m_result; }
    // The analytic lines of the map's axes (map_overlay.hpp), computed on the map's thread first.
    const std::vector<hs::OverlayLine>& overlays() const { return m_overlays; }
    QString error() const { return m_error; }

signals:
    // More points are known (points().size() of them); round is the refinement round (0: coarse),
    // done and total the runs of that round.
    void pointsAdded(int round, int done, int total);
    void overlaysReady();
    void finished();

private:
    hs::Scenario m_base;
    hs::MapOptions m_options;
    std::vector<hs::MapPoint> m_points;
    hs::MapResult m_result;
    std::vector<hs::OverlayLine> m_overlays;
    QString m_error;
    BackgroundJob m_job;
};

} // namespace hsui
