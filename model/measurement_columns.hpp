// The columns of a measured record (measurement_read.cpp's header, not an interface of the model):
// which quantity a header name stands for, and the factor from the file's numbers in its unit to
// nondimensional values. Quantities: t, the measured signals y, v, p1, p2 (Measured), and the spool
// command: z (the spool position) or u (the command before saturation), nondimensional, in a
// length (m, mm, um: Z_max is 1) or in % of the full travel (100 % = Z_max).
#pragma once

#include "measurement.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace hs::measurement_detail {

inline constexpr int kTimeQuantity = -1;
inline constexpr int kIgnoredQuantity = -2;
inline constexpr int kSpoolQuantity = static_cast<int>(measuredCount);       // z
inline constexpr int kCommandQuantity = static_cast<int>(measuredCount) + 1; // u
// One slot per quantity, t first: slot = quantity + 1.
inline constexpr std::size_t kQuantitySlots = measuredCount + 3;

struct Column {
    int quantity = kIgnoredQuantity;
    double factor = 1.0;
};

std::string quantityName(int quantity);

// The column a header name and its unit (none: nondimensional) stand for; an unknown unit sets
// `error` to the reason naming the known ones.
Column resolveColumn(std::string_view name, std::optional<std::string_view> unit, const Scales& scales,
                     std::string& error);

} // namespace hs::measurement_detail
