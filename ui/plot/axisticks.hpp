// The one rule for the ticks of every live value axis (time plots, friction views, frequency
// charts): round multiples (style::tickInterval: about `ticks` intervals, never fewer than two
// labelled ticks inside the range), as many decimals as the interval needs and never an exponent,
// and a tick count that suits the axis length in pixels so that Qt Charts never elides a label.
#pragma once

class QValueAxis;

namespace hsui {

// Set the range and the dynamic ticks of axis together, in the order that never asks Qt Charts
// for more ticks than either the old or the new state has.
void setAxisTicks(QValueAxis* axis, double min, double max, int ticks);

// About how many intervals fit along an axis of this many pixels: one per minSpacing, 2 to maxTicks.
int ticksForLength(double pixels, double minSpacing, int maxTicks);

} // namespace hsui
