// The one rule for the ticks of every live value axis (time plots, friction views, frequency
// charts): round multiples (style::tickInterval: about `ticks` intervals, never fewer than two
// labelled ticks inside the range), as many decimals as the interval needs and never an exponent,
// and a tick count that suits the axis length in pixels so that Qt Charts never elides a label.
#pragma once

class QChart;
class QFontMetricsF;
class QValueAxis;

namespace hsui {

// Set the range and the dynamic ticks of axis together, in the order that never asks Qt Charts
// for more ticks than either the old or the new state has. When anything changed, the chart's
// layout is run at once (relayoutAxes): Qt Charts 6.4 lays an axis out against the labels it had
// at its last layout pass, so labels that grew since ("0" -> "-2500") were elided to "-2..." until
// some later event asked for a layout, which on a slow or loaded machine could be never before the
// user (or a test) looked. Returns whether anything changed.
bool setAxisTicks(QChart* chart, QValueAxis* axis, double min, double max, int ticks);
// The same with the interval given (a multiple of it labelled from 0).
bool setAxisTicksEvery(QChart* chart, QValueAxis* axis, double min, double max, double interval);

// A horizontal axis whose labels must not run into each other ("-2500 250" for -250, 0, 250 on
// a narrow friction view): from the interval of about `ticks` intervals, the next nice intervals
// up (1, 2, 5 x 10^k) until the widest label, 1.3 times over, fits between two ticks, the range
// widened to whole intervals so that two labelled ticks stay inside. Returns the interval; min and
// max come back widened (never narrowed).
double fitHorizontalLabels(double& min, double& max, int ticks, double pixels, const QFontMetricsF& labels);

// Lay the chart's axes out now against their current labels, title and plot area.
void relayoutAxes(QChart* chart);

// About how many intervals fit along an axis of this many pixels: one per minSpacing, 2 to maxTicks.
int ticksForLength(double pixels, double minSpacing, int maxTicks);

} // namespace hsui
