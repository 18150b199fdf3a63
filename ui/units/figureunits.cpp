// The display units as figure units (see figureunits.hpp).
#include "units/figureunits.hpp"

#include "qtext.hpp"
#include "units/displayunits.hpp"

namespace hsui {

FigureUnits figureUnits(const DisplayUnits& units)
{
    FigureUnits out;
    out.factorOf = [&units](hs::PhysicalDim dim) { return units.factor(dim); };
    out.unitOf = [&units](hs::PhysicalDim dim) {
        return units.physical() && dim != hs::PhysicalDim::None ? qs(hs::physicalUnit(dim)) : QString();
    };
    return out;
}

} // namespace hsui
