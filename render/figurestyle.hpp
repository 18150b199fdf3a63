// The look of HydroServo's plots, declared once: the colours of the four signals, the bands (stuck,
// end stop, cavitation), the family palette, the axis and grid colours and the font sizes. The live
// plots (ui/plot/) and the headless figures (figurerenderer.cpp) both take them from here; the grid
// and text colours are those of the Qt Charts light theme the live plots use.
#pragma once

#include <QColor>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

namespace hsui::style {

// The plotted signals, top to bottom, as in the GUI.
inline constexpr std::array<const char*, 4> plottedKeys = {"v", "y", "p1", "p2"};

// Curve colours of the signals.
inline const std::array<QColor, 4> signalColors = {QColor(20, 90, 200), QColor(20, 140, 60), QColor(200, 40, 40),
                                                   QColor(130, 40, 170)};

// The friction view's forces: the friction force F_f and the driving force F_d (as in the GUI's
// friction views) against the stiction threshold +-f_s.
inline const QColor frictionColor(150, 90, 20);
inline const QColor drivingForceColor(20, 120, 120);
inline const QColor thresholdColor(230, 120, 0);

// The curve colour of a plotted signal (dark grey for one without a colour of its own).
inline QColor signalColor(std::string_view key)
{
    for (std::size_t i = 0; i < plottedKeys.size(); ++i)
        if (key == plottedKeys[i])
            return signalColors[i];
    return key == "friction" ? frictionColor : key == "driving_force" ? drivingForceColor : QColor(60, 60, 60);
}

// The colour of the stuck state, declared once for every view that shows it, each at its own
// opacity: the stuck bands (stuckColor), a family figure's legend, the live legend's swatch and the
// timeline's state strip (opaque).
inline constexpr QColor stuckShade(int alpha = 255)
{
    return QColor(90, 140, 255, alpha);
}

// Bands: stuck shading over the full height, end stop as a strip at the top, cavitation as a
// strip at the bottom of the pressure plots.
inline const QColor stuckColor = stuckShade(55);
inline const QColor stopColor(255, 140, 0, 200);
inline const QColor cavitationColor(230, 0, 0, 200);

// Members of a family, in the order of their values: a sequence from dark blue through green and
// orange to dark red, so that the order of the values reads from the colours. A family of n members
// takes n colours spread over the whole sequence.
inline const std::array<QColor, 8> familyColors = {QColor(0, 60, 150),  QColor(0, 130, 200), QColor(0, 150, 110),
                                                   QColor(110, 165, 0), QColor(225, 160, 0), QColor(235, 100, 0),
                                                   QColor(205, 30, 40), QColor(130, 0, 50)};
inline QColor familyColor(std::size_t i, std::size_t n)
{
    const std::size_t last = familyColors.size() - 1;
    if (n <= 1)
        return familyColors[0];
    if (n > familyColors.size())
        return familyColors[i % familyColors.size()];
    return familyColors[(i * last + (n - 1) / 2) / (n - 1)];
}

// The live run drawn over a family (the GUI's plots and an exported family figure): near-black,
// a colour the family palette never takes (its darkest members are a blue and a wine red), so that
// the live run cannot be mistaken for a member. Its stuck lane is the last one, under the members'.
inline const QColor liveOverFamilyColor(25, 25, 25);

// The frame around a plot, the grid and the text (Qt Charts light theme).
// The time cursor's two marks (the timeline, the plots, the friction views, slides).
inline const QColor markColor(120, 40, 160);
inline const QColor background(255, 255, 255);
inline const QColor plotFrame(180, 180, 186);
inline const QColor gridColor(226, 226, 230);
inline const QColor textColor(64, 64, 68);
inline const QColor titleColor(30, 30, 34);

// Line widths (pixels at a 1000 pixel high figure; the GUI draws 1.5 px curves).
inline constexpr double curveWidth = 1.5;
inline constexpr double familyCurveWidth = 1.6;
inline constexpr double bandStrip = 8.0;

// Stuck lanes of a family, one per member (and the live run's): thin strips under the end-stop
// strip at the top of each plot, each in its member's colour at laneAlpha. The height of one lane
// in a plot area of `height` pixels, for `lanes` lanes, at a figure scale (1 in the GUI).
inline constexpr int laneAlpha = 170;
inline double laneHeight(double scale, double height, std::size_t lanes)
{
    return std::min(5.0 * scale, height / 3 / static_cast<double>(std::max<std::size_t>(1, lanes)));
}
inline double bandStripHeight(double scale, double height)
{
    return std::min(bandStrip * scale, height / 6);
}

// Font pixel sizes at a 1000 pixel high figure, scaled with the figure height.
inline constexpr double titleFontPx = 24.0;
inline constexpr double subtitleFontPx = 15.0;
inline constexpr double axisTitleFontPx = 16.0;
inline constexpr double tickFontPx = 14.0;
inline constexpr double legendFontPx = 15.0;

// Value ticks per plot and time ticks (the GUI asks for about 4 and 10 intervals).
inline constexpr int valueTicks = 4;
inline constexpr int timeTicks = 10;

// A round tick interval (1, 2 or 5 times a power of ten) giving about `ticks` intervals over span:
// the rule of both the live plots' axes and the rendered figures'.
inline double niceInterval(double span, int ticks)
{
    const double raw = span / std::max(1, ticks);
    if (!(raw > 0) || !std::isfinite(raw))
        return 1.0;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    const double fraction = raw / magnitude;
    const double nice = fraction < 1.5 ? 1.0 : fraction < 3.5 ? 2.0 : fraction < 7.5 ? 5.0 : 10.0;
    return nice * magnitude;
}

// Multiples of interval inside [min, max].
inline int ticksInside(double min, double max, double interval)
{
    if (!(interval > 0) || !(max >= min))
        return 0;
    return static_cast<int>(std::floor(max / interval + 1e-9) - std::ceil(min / interval - 1e-9)) + 1;
}

// The tick interval of an axis from min to max with about `ticks` intervals, and at least two
// labelled ticks inside the range: a nice interval a little over half the span would leave only
// one (v from -480 to 480 mm/s with interval 500 showed nothing but "0").
inline double tickInterval(double min, double max, int ticks)
{
    double interval = niceInterval(max - min, ticks);
    for (int k = 0; k < 6 && ticksInside(min, max, interval) < 2; ++k) {
        // The next smaller nice value, in small steps so that the labels stay few: 10 -> 5 -> 2.5
        // -> 2 -> 1 (-480..480 gets -250, 0, 250, not five labels at 200).
        const double magnitude = std::pow(10.0, std::floor(std::log10(interval) + 1e-9));
        const double mantissa = interval / magnitude;
        interval = mantissa > 4     ? 2.5 * magnitude
                   : mantissa > 2.2 ? 2 * magnitude
                   : mantissa > 1.5 ? magnitude
                                    : 0.5 * magnitude;
    }
    return interval;
}

// Decimals a tick label needs at this interval (0.05 -> 2, 20 -> 0), never an exponent.
inline int tickDecimals(double interval)
{
    if (!(interval > 0) || !std::isfinite(interval))
        return 0;
    // The fewest decimals that write the interval exactly (0.25 -> 2, 0.5 -> 1, 250 -> 0).
    for (int d = 0; d < 12; ++d) {
        const double scaled = interval * std::pow(10.0, d);
        if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled))
            return d;
    }
    return 12;
}

} // namespace hsui::style
