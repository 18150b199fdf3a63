// The background regime map (maprunner.hpp).
#include "study/maprunner.hpp"

#include "mapfigure.hpp"

#include "batch.hpp"
#include "memory_budget.hpp"

#include <algorithm>
#include <cmath>

namespace hsui {

MapRunner::MapRunner(QObject* parent) : QObject(parent) {}

bool MapRunner::start(const hs::Scenario& base, const hs::MapOptions& options, unsigned threads)
{
    if (busy())
        return false;
    if (const std::string e = hs::checkMapOptions(options); !e.empty()) {
        m_error = QString::fromStdString(e);
        return false;
    }
    m_error.clear();
    m_base = base;
    m_options = options;
    m_points.clear();
    m_result = {};
    m_overlays.clear();
    const unsigned workers = static_cast<unsigned>(hs::studyWorkers(threads));
    return m_job.start(
        [this, base, options, workers](const BackgroundJob::Control& job) {
            job.post([this, lines = hs::mapOverlays(base, options)]() mutable {
                m_overlays = std::move(lines);
                emit overlaysReady();
            });
            hs::BatchOptions batch;
            batch.threads = workers;
            batch.cancel = job.cancelFlag();
            const hs::MapEvaluator inner = hs::scenarioEvaluator(base, options, batch);
            const int finest = hs::finestPoints(options);
            const auto grid = [finest](const hs::MapAxis& axis, double value) {
                return static_cast<int>(std::lround(axisFraction(axis, value) * (finest - 1)));
            };
            int round = 0;
            // Each round in chunks of a few runs per worker, each chunk handed over once it has run.
            const hs::MapEvaluator chunked = [&](std::span<const std::array<double, 2>> points) {
                std::vector<hs::MapValue> values;
                values.reserve(points.size());
                const std::size_t chunk = std::max<std::size_t>(16, 4 * std::size_t(workers));
                for (std::size_t from = 0; from < points.size(); from += chunk) {
                    const std::span<const std::array<double, 2>> part =
                        points.subspan(from, std::min(chunk, points.size() - from));
                    std::vector<hs::MapValue> got = inner(part);
                    std::vector<hs::MapPoint> known;
                    known.reserve(part.size());
                    for (std::size_t k = 0; k < part.size(); ++k)
                        known.push_back({grid(options.x, part[k][0]), grid(options.y, part[k][1]), round, part[k][0],
                                         part[k][1], got[k]});
                    values.insert(values.end(), std::make_move_iterator(got.begin()),
                                  std::make_move_iterator(got.end()));
                    const int done = static_cast<int>(values.size()), total = static_cast<int>(points.size());
                    job.post([this, known = std::move(known), r = round, done, total]() mutable {
                        m_points.insert(m_points.end(), std::make_move_iterator(known.begin()),
                                        std::make_move_iterator(known.end()));
                        emit pointsAdded(r, done, total);
                    });
                }
                ++round;
                return values;
            };
            return hs::buildMap(options, chunked, {}, job.cancelFlag());
        },
        [this](JobOutcome<hs::MapResult> outcome) {
            m_result = outcome.ok() ? std::move(*outcome.value) : hs::MapResult{};
            if (!outcome.ok())
                m_result.error = outcome.error.toStdString();
            m_points = m_result.points;
            if (!m_result.error.empty())
                m_error = QString::fromStdString(m_result.error);
            emit finished();
        });
}

} // namespace hsui
