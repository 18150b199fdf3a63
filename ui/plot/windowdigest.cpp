// Incremental decimation of the scrolling live window (see windowdigest.hpp).
#include "plot/windowdigest.hpp"

#include <algorithm>
#include <cmath>

namespace hsui {

std::pair<double, double> WindowDigest::window(const History& history, double length, int columns)
{
    const int c = std::max(columns, 1);
    const double ct = length / c;
    if (history.empty())
        return {0.0, c * ct};
    const auto kLast = static_cast<long long>(std::floor(history.back().t / ct));
    if (static_cast<double>(kLast + 1) * ct < length)
        return {0.0, c * ct};
    const long long k0 = kLast + 1 - c;
    return {static_cast<double>(k0) * ct, static_cast<double>(k0 + c) * ct};
}

void WindowDigest::reset()
{
    m_cols.clear();
    m_next = 0;
    m_lastT = 0;
}

void WindowDigest::consume(const hs::Sample& s, std::uint64_t absolute, const DigestRequest& request)
{
    const auto k = static_cast<long long>(std::floor(s.t / m_columnTime));
    if (m_cols.empty() || k > m_cols.back().k) {
        Column c;
        c.k = k;
        c.firstAbsolute = absolute;
        c.signal.resize(request.values.size());
        c.flag.resize(request.flags.size());
        m_cols.push_back(std::move(c));
    }
    Column& c = m_cols.back();
    const bool first = c.count == 0;
    for (std::size_t j = 0; j < request.values.size(); ++j)
        takeExtremes(c.signal[j], first, s.t, request.values[j](s), absolute);
    for (std::size_t f = 0; f < request.flags.size(); ++f) {
        const bool on = request.flags[f](s);
        FlagColumn& fc = c.flag[f];
        if (on) {
            if (fc.on == 0)
                fc.firstOn = s.t;
            fc.lastOn = s.t;
            ++fc.on;
            if (!m_prevOn[f])
                ++fc.runStarts;
            else if (first)
                fc.firstContinues = true;
        }
        m_prevOn[f] = on;
    }
    ++c.count;
    m_next = absolute + 1;
    m_lastT = s.t;
    ++m_visited;
}

void WindowDigest::update(const History& history, double length, DigestRequest& request, Digest& out)
{
    const int columns = std::max(request.columns, 1);
    const double ct = length / columns;
    const auto [t0, t1] = window(history, length, columns);
    request.t0 = t0;
    request.t1 = t1;
    m_visited = 0;

    // The cache holds for the same clear() generation, column grid and readers, when the last
    // sample it took is still where it was.
    const std::uint64_t dropped = history.dropped();
    const std::uint64_t end = dropped + history.size();
    // A column whose first samples the ring buffer has dropped since is built again (a window
    // longer than the history: every frame starts afresh, as digest() would).
    const bool continuous = m_next > dropped && m_next <= end &&
                            history.at(static_cast<std::size_t>(m_next - 1 - dropped)).t == m_lastT &&
                            (m_cols.empty() || m_cols.front().firstAbsolute >= dropped);
    if (history.clears() != m_clears || ct != m_columnTime || columns != m_columns || request.values != m_values ||
        request.flags != m_flags || !continuous) {
        reset();
        m_clears = history.clears();
        m_columnTime = ct;
        m_columns = columns;
        m_values = request.values;
        m_flags = request.flags;
        m_prevOn.assign(request.flags.size(), false);
    }
    // Samples before the window are never taken; the flag state of the one just before is.
    const std::size_t inWindow = history.lowerBound(t0);
    std::uint64_t start = std::max<std::uint64_t>(m_next, dropped + inWindow);
    if (start != m_next) {
        m_prevOn.assign(request.flags.size(), false);
        if (start > dropped)
            for (std::size_t f = 0; f < request.flags.size(); ++f)
                m_prevOn[f] = request.flags[f](history.at(static_cast<std::size_t>(start - 1 - dropped)));
    }
    for (std::uint64_t a = start; a < end; ++a)
        consume(history.at(static_cast<std::size_t>(a - dropped)), a, request);
    const auto k0 = static_cast<long long>(std::llround(t0 / ct));
    while (!m_cols.empty() && m_cols.front().k < k0)
        m_cols.pop_front();

    // Few samples: each is a point, as digest() draws them.
    std::size_t count = 0;
    for (const Column& c : m_cols)
        count += static_cast<std::size_t>(c.count);
    if (count <= 2 * static_cast<std::size_t>(columns)) {
        const auto [first, last] = history.spanning(t0, t1);
        digest(history, first, last, request, out);
        return;
    }

    const std::size_t nSignals = request.values.size();
    const std::size_t nFlags = request.flags.size();
    const double xf = request.xFactor;
    startDigest(request, out);
    // The line enters the plot from the sample before the window.
    if (inWindow > 0)
        appendSample(history.at(inWindow - 1), request, out);
    for (const Column& c : m_cols)
        for (std::size_t j = 0; j < nSignals; ++j)
            appendColumn(c.signal[j], xf, request.yFactors[j], out.points[j], out.ranges[j]);
    // Shading as digest() does it: the runs merged across gaps under one column if they are few
    // enough to see (a run already on at the window's first sample counts), else the density.
    for (std::size_t f = 0; f < nFlags; ++f) {
        Shading& sh = out.shadings[f];
        std::size_t runs = 0;
        for (const Column& c : m_cols)
            runs += static_cast<std::size_t>(c.flag[f].runStarts);
        if (!m_cols.empty() && m_cols.front().flag[f].firstContinues)
            ++runs;
        startShading(sh, runs, columns);
        if (sh.runs) {
            for (const Column& c : m_cols)
                if (c.flag[f].on > 0)
                    appendRun(sh, {c.flag[f].firstOn, c.flag[f].lastOn}, ct);
            continue;
        }
        for (const Column& c : m_cols)
            appendDensity(sh, {static_cast<double>(c.k) * ct, static_cast<double>(c.k + 1) * ct},
                          static_cast<std::size_t>(c.flag[f].on), static_cast<std::size_t>(c.count));
    }
}

} // namespace hsui
