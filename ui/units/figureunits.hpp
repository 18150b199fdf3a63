// The display units as the headless renderer takes them (render/figurerenderer.hpp FigureUnits):
// what the GUI's figures, exported slides, animations and the animated servo's labels show.
#pragma once

#include "figurerenderer.hpp"

namespace hsui {

class DisplayUnits;

// The factors and unit names of `units`; they refer to it, which must outlive them.
FigureUnits figureUnits(const DisplayUnits& units);

} // namespace hsui
