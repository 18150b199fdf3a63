// hydroservo._core's regime maps (map.cpp): map, map_points, map_overlays, map_metrics.
#pragma once

#include <pybind11/pybind11.h>

namespace hs::python {

void bindMap(pybind11::module_& m);

} // namespace hs::python
