// What hydroservo-figures' two commands (figures and animate) share: the size option, and the
// options of a slide (views, title, caption, units, time range; render/slide.hpp).
#pragma once

#include "cli_commands.hpp"

#include "figurerenderer.hpp"
#include "figurewindow.hpp"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QSize>

namespace hs::cli {

// --size WxH in pixels, each side in [hsui::minSlideSide, hsui::maxSlideSide].
std::optional<Failure> parseSize(const QString& text, QSize& size);

struct FigureOptions {
    FigureOptions();
    QCommandLineOption views, title, caption, physical, from, to;
    // The figure units: nondimensional, or physical with --physical.
    hsui::FigureUnits units(const QCommandLineParser& parser) const;
    // --from/--to inside [start, end]; `fallback` when neither is given.
    std::optional<Failure> range(const QCommandLineParser& parser, double start, double end, hsui::TimeWindow fallback,
                                 hsui::TimeWindow& window) const;
};

} // namespace hs::cli
