// The parameter table, generated from HS_PARAMETERS (parameters.hpp), and the generic access,
// parsing and validation that loop over it.
#include "parameters.hpp"

#include "text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <type_traits>
#include <system_error>

namespace hs {

namespace {

using P = Parameters;
using S = SliderScale;
using D = PhysicalDim;

// The texts of a choice list, in enumerator order.
#define HS_CHOICE_TEXT(name, text) std::string_view(text),
#define HS_CHOICE_COUNT(name, text) +1

// The binding of a choice member: its index, and an index clamped to the choices.
template <auto Member> int getChoice(const Parameters& p)
{
    return static_cast<int>(p.*Member);
}
template <auto Member, std::size_t Count> void setChoice(Parameters& p, int index)
{
    using E = std::remove_cvref_t<decltype(p.*Member)>;
    p.*Member = static_cast<E>(std::clamp(index, 0, static_cast<int>(Count) - 1));
}

// The physical key of a row: HS_SI_KEY_##physical makes SiKey(symbol, description) and NoSiKey its two fields.
#define HS_SI_KEY_SiKey(symbol, description) symbol, description
#define HS_SI_KEY_NoSiKey "", ""
#define HS_NUMBER_ROW(member, symbol, group, def, lo, hi, slider, dimension, physical, description)   \
    {#member,    symbol, "-",     group,   description,         def, lo, hi, S::slider, D::dimension, \
     &P::member, {},     nullptr, nullptr, HS_SI_KEY_##physical},
#define HS_CHOICE_ROW(member, type, list, symbol, group, def, description) \
    {#member,                                                              \
     symbol,                                                               \
     "-",                                                                  \
     group,                                                                \
     description,                                                          \
     static_cast<double>(static_cast<int>(type::def)),                     \
     0.0,                                                                  \
     (0 list(HS_CHOICE_COUNT)) - 1.0,                                      \
     S::Linear,                                                            \
     D::None,                                                              \
     nullptr,                                                              \
     {list(HS_CHOICE_TEXT)},                                               \
     &getChoice<&P::member>,                                               \
     &setChoice<&P::member, (0 list(HS_CHOICE_COUNT))>,                    \
     "",                                                                   \
     ""},

const std::vector<ParamSpec>& table()
{
    static const std::vector<ParamSpec> specs = {HS_PARAMETERS(HS_NUMBER_ROW, HS_CHOICE_ROW)};
    return specs;
}

#undef HS_NUMBER_ROW
#undef HS_CHOICE_ROW
#undef HS_SI_KEY_SiKey
#undef HS_SI_KEY_NoSiKey
#undef HS_CHOICE_TEXT
#undef HS_CHOICE_COUNT

} // namespace

std::span<const ParamSpec> parameterTable()
{
    return table();
}

const ParamSpec* findParameter(std::string_view key)
{
    for (const auto& s : table())
        if (s.key == key)
            return &s;
    return nullptr;
}

const ParamSpec& specOf(double Parameters::*member)
{
    for (const auto& s : table())
        if (s.member == member)
            return s;
    // Unreachable: Parameters and the table are generated from the same list.
    std::abort();
}

std::string rangeText(double minimum, double maximum, std::string_view unit)
{
    return "[" + formatNumber(minimum) + ", " + formatNumber(maximum) + "] (" + std::string(unit) + ")";
}

std::string rangeText(const ParamSpec& spec, RangeForm form)
{
    if (spec.isChoice()) {
        std::string s = form == RangeForm::Message ? "one of " : "";
        for (size_t i = 0; i < spec.choices.size(); ++i)
            s += (i ? "|" : "") + std::string(spec.choices[i]);
        return s;
    }
    if (form == RangeForm::Listing)
        return "[" + formatNumber(spec.minimum) + ", " + formatNumber(spec.maximum) + "]";
    return rangeText(spec.minimum, spec.maximum, spec.unit);
}

double getValue(const Parameters& p, const ParamSpec& spec)
{
    if (spec.isChoice())
        return static_cast<double>(spec.getChoice(p));
    return p.*spec.member;
}

void setValue(Parameters& p, const ParamSpec& spec, double value)
{
    if (spec.isChoice()) {
        // The nearest choice (a family's numeric value: 0.5 and above is the second of two).
        spec.setChoice(p, value >= 0.0 ? static_cast<int>(std::min(std::floor(value + 0.5), 1e9)) : 0);
        return;
    }
    p.*spec.member = value;
}

std::string formatNumber(double value)
{
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
    if (ec != std::errc())
        return "nan";
    return std::string(buf, end);
}

std::string formatReadable(double value)
{
    // std::to_chars, not printf: the GUI runs under the user's locale, a message keeps its '.'.
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value == 0.0 ? 0.0 : value, std::chars_format::general, 6);
    return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

std::string formatValue(const Parameters& p, const ParamSpec& spec)
{
    if (spec.isChoice())
        return std::string(spec.choices[static_cast<size_t>(getValue(p, spec))]);
    return formatNumber(getValue(p, spec));
}

std::string checkRange(const ParamSpec& spec, double value)
{
    return checkRange(spec, value, ShownUnits{1.0, spec.unit});
}

namespace {
// A range end as a view shows it: exact in table units, 6 significant digits after a conversion.
std::string shownNumber(double tableValue, const ShownUnits& shown)
{
    if (shown.factor == 1.0)
        return formatNumber(tableValue);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", tableValue * shown.factor);
    return buf;
}

std::string shownRange(const ParamSpec& spec, const ShownUnits& shown)
{
    return "[" + shownNumber(spec.minimum, shown) + ", " + shownNumber(spec.maximum, shown) + "] (" +
           std::string(shown.unit) + ")";
}
} // namespace

std::string checkRange(const ParamSpec& spec, double value, const ShownUnits& shown)
{
    if (!std::isfinite(value))
        return std::string(spec.key) + " must be a finite number in " + shownRange(spec, shown) + ", got " +
               formatNumber(value);
    if (value < spec.minimum * shown.factor || value > spec.maximum * shown.factor)
        return std::string(spec.key) + " must be in " + shownRange(spec, shown) + ", got " + formatNumber(value);
    return {};
}

ParseResult parseShown(const ParamSpec& spec, std::string_view text, const ShownUnits& shown)
{
    ParseResult r;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), r.value);
    if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) {
        r.error = std::string(spec.key) + " must be a number in " + shownRange(spec, shown) + ", got '" +
                  excerptText(text) + "'";
        return r;
    }
    r.error = checkRange(spec, r.value, shown);
    return r;
}

ParseResult parseValue(const ParamSpec& spec, std::string_view text)
{
    ParseResult r;
    if (spec.isChoice()) {
        for (size_t i = 0; i < spec.choices.size(); ++i)
            if (spec.choices[i] == text) {
                r.value = static_cast<double>(i);
                return r;
            }
        r.error = std::string(spec.key) + " must be " + rangeText(spec) + ", got '" + excerptText(text) + "'";
        return r;
    }
    return parseShown(spec, text, ShownUnits{1.0, spec.unit});
}

std::string setFromText(Parameters& p, std::string_view key, std::string_view text)
{
    const ParamSpec* spec = findParameter(key);
    if (!spec) {
        std::string known;
        for (const auto& s : table())
            known += (known.empty() ? "" : ", ") + std::string(s.key);
        return "unknown parameter '" + excerptText(key) + "' (known: " + known + ")";
    }
    ParseResult r = parseValue(*spec, text);
    if (!r.error.empty())
        return r.error;
    setValue(p, *spec, r.value);
    return {};
}

void keepFrictionOrder(Parameters& p, double Parameters::*edited)
{
    if (frictionOrdered(p))
        return;
    if (edited == &Parameters::stiction)
        p.coulomb = p.stiction;
    else
        p.stiction = p.coulomb;
}

std::vector<std::string> validate(const Parameters& p, const ValueFormat& format)
{
    const auto shown = [&format](double Parameters::*member, double value) {
        return format ? format(specOf(member), value) : formatNumber(value);
    };
    std::vector<std::string> problems;
    for (const auto& spec : table()) {
        if (spec.isChoice())
            continue;
        if (std::string e = checkRange(spec, getValue(p, spec)); !e.empty())
            problems.push_back(e);
    }
    if (!problems.empty())
        return problems;
    // Cross-parameter constraints (docs/model.md section 5.1: (3.5), section 7.3, (4.4)).
    if (!frictionOrdered(p))
        problems.push_back("stiction must be >= coulomb (" + shown(&P::coulomb, p.coulomb) + "), got " +
                           shown(&P::stiction, p.stiction) +
                           ": the static friction force cannot be below the sliding one");
    if (p.friction_model == FrictionModel::LuGre && p.coulomb <= 0.0)
        problems.push_back("friction_model = lugre needs coulomb > 0, got " + shown(&P::coulomb, p.coulomb) +
                           ": g(v) >= f_c divides the bristle rate dz/dt = v - sigma0 |v| z / g(v)");
    // Chamber 2 holds K2 (volume_ratio - alpha y / K2): it must keep oil at the upper stop (13.1).
    if (p.volume_ratio <= p.area_ratio * p.stroke)
        problems.push_back("volume_ratio must be > area_ratio * stroke = " + formatNumber(p.area_ratio * p.stroke) +
                           ", got " + formatNumber(p.volume_ratio) +
                           ": chamber 2 (volume K2 volume_ratio - area_ratio y) would empty before the upper end stop");
    const double yStop = p.stroke * p.k2;
    if (std::abs(p.y_initial) > yStop)
        problems.push_back("y_initial must be inside the end stops [" + shown(&P::y_initial, -yStop) + ", " +
                           shown(&P::y_initial, yStop) + "] (stroke * k2), got " + shown(&P::y_initial, p.y_initial));
    return problems;
}

} // namespace hs
