// The columns of a measured record (measurement_columns.hpp).
#include "measurement_columns.hpp"

#include "text.hpp"

#include <span>

namespace hs::measurement_detail {

namespace {

// A unit a column may carry, as the factor from the unit to the SI base unit of its quantity.
struct UnitSpec {
    std::string_view name;
    double toSi;
};
constexpr UnitSpec kTimeUnits[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}};
constexpr UnitSpec kLengthUnits[] = {{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}};
constexpr UnitSpec kVelocityUnits[] = {{"m/s", 1.0}, {"mm/s", 1e-3}};
constexpr UnitSpec kPressureUnits[] = {{"Pa", 1.0}, {"kPa", 1e3}, {"bar", 1e5}, {"MPa", 1e6}};

std::string unitList(std::span<const UnitSpec> units)
{
    std::string list;
    for (const UnitSpec& u : units)
        list += (list.empty() ? "" : ", ") + std::string(u.name);
    return list;
}

} // namespace

std::string quantityName(int quantity)
{
    if (quantity == kTimeQuantity)
        return "t";
    if (quantity == kSpoolQuantity || quantity == kCommandQuantity)
        return quantity == kSpoolQuantity ? "z" : "u";
    return std::string(measuredKey(static_cast<Measured>(quantity)));
}

Column resolveColumn(std::string_view name, std::optional<std::string_view> unit, const Scales& scales,
                     std::string& error)
{
    Column c;
    std::span<const UnitSpec> units;
    double siScale = 1.0; // SI value of one nondimensional unit
    const bool spool = name == "z" || name == "u";
    if (name == "t") {
        c.quantity = kTimeQuantity;
        units = kTimeUnits;
        siScale = scales.tc;
    } else if (spool) {
        c.quantity = name == "z" ? kSpoolQuantity : kCommandQuantity;
        units = kLengthUnits;
        siScale = scales.length;
    } else if (const std::optional<Measured> m = findMeasured(name)) {
        c.quantity = static_cast<int>(*m);
        switch (*m) {
        case Measured::Y:
            units = kLengthUnits;
            siScale = scales.length;
            break;
        case Measured::V:
            units = kVelocityUnits;
            siScale = scales.velocity;
            break;
        case Measured::P1:
        case Measured::P2:
            units = kPressureUnits;
            siScale = scales.pressure;
            break;
        }
    } else {
        return c; // another column (friction, ... of a hydroservo-cli CSV): ignored
    }
    if (!unit || unit->empty() || *unit == "-")
        return c; // nondimensional
    if (spool && *unit == "%") {
        c.factor = 0.01; // of the full travel Z_max
        return c;
    }
    for (const UnitSpec& u : units)
        if (*unit == u.name) {
            c.factor = u.toSi / siScale;
            return c;
        }
    error = "unknown unit \"" + excerptText(*unit) + "\" for " + std::string(name) + " (known: " + unitList(units) +
            (spool ? ", % of the full spool travel" : "") + ", or no unit for nondimensional values)";
    return c;
}

} // namespace hs::measurement_detail
