// The decimation of the scrolling live window, kept from frame to frame: the pixel columns are
// anchored to absolute time (column k covers [k w, (k + 1) w), w = window / columns), so a column
// never changes once its samples are in, and each frame visits only the samples added since the
// last one, not the whole window (320,000 samples at a 50,000 T_c window took 17 ms per frame).
// The output is the one digest() gives for the same window: per column the minimum and the maximum
// of each signal in time order, the flag runs merged across gaps under one column, or the flagged
// fraction per column when the runs are too many; plus the last sample before the window, so that
// the line enters the plot. Few samples (at most two per column) go through digest() itself.
//
// The window scrolls in whole columns: it ends at the end of the newest sample's column (or at its
// own length at the start of a run).
#pragma once

#include "plot/historydigest.hpp"
#include "sim/history.hpp"

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

namespace hsui {

class WindowDigest {
public:
    // The window [t0, t1] of this length and column count that ends with the newest sample.
    static std::pair<double, double> window(const History& history, double length, int columns);

    // Bring the columns up to date with the history and write the digest of the window ending now
    // (request.t0 and request.t1 are set to it). request.values and request.flags must stay the
    // same functions from call to call for the cache to be kept (a change starts it afresh).
    void update(const History& history, double length, DigestRequest& request, Digest& out);

    // Samples visited by the last update (for the tests: a frame visits only the new ones).
    std::size_t visited() const { return m_visited; }

private:
    struct FlagColumn {
        int on = 0;
        int runStarts = 0;           // on samples whose predecessor was off
        bool firstContinues = false; // the column's first sample is on, and so was its predecessor
        double firstOn = 0, lastOn = 0;
    };
    struct Column {
        long long k = 0;
        std::uint64_t firstAbsolute = 0; // of its first sample
        int count = 0;
        std::vector<ColumnExtremes> signal;
        std::vector<FlagColumn> flag;
    };

    void reset();
    void consume(const hs::Sample& s, std::uint64_t absolute, const DigestRequest& request);

    // What the cache was built for.
    std::uint64_t m_clears = ~std::uint64_t(0);
    double m_columnTime = 0;
    int m_columns = 0;
    std::vector<SignalRead> m_values;
    std::vector<FlagRead> m_flags;
    // The samples consumed: absolute numbers (History::dropped() + index) [.., m_next), the last one's time.
    std::uint64_t m_next = 0;
    double m_lastT = 0;
    std::vector<bool> m_prevOn;
    std::deque<Column> m_cols;
    std::size_t m_visited = 0;
};

} // namespace hsui
