// Scenario files (JSON), read strictly and written so that a read gives back the same scenario.
//
//   {"format": "hydroservo-scenario", "version": 1, "name": ..., "description": ...,
//    "duration": ..., "cycles": ..., "output_step": ..., "parameters": {key: value, ...},
//    "family": {"parameter": key, "values": [v1, v2, ...]},        (family optional)
//    "physical": {key: SI value, ...}}                              (physical optional)
//
// Every key of parameterTable() may appear in "parameters" (missing ones keep their defaults; the
// writer writes all). Every key of physicalKeys() may appear in "physical": the base constants
// (missing ones keep the default base) and the load, valve and leakage in SI, each converted once
// (applyPhysical) into its parameter. A quantity given both ways (physical.mass and
// parameters.mass, physical.bulk_modulus and parameters.k1, physical.total_volume and
// parameters.k2, physical.rod_diameter and parameters.area_ratio), the spool both as spool_diameter
// and port_width or the bore both as piston_area and bore_diameter is refused. With a physical
// section and no parameters.k1, K1 = beta / P_s (beta: the given or the default bulk modulus). The
// writer writes the base's scale constants (C_d, D, rho, P_s, A_p, Z_max, and Q_N, dp_N of a valve given by
// its datasheet) and every parameter
// nondimensional, so that a read gives back the same scenario bit for bit. Errors are returned as one line naming the key, the value and the range.
#include "scenario.hpp"

#include "json_read.hpp"
#include "simulator.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

namespace hs {

namespace {

using OrderedJson = nlohmann::ordered_json;

constexpr std::string_view kFormat = "hydroservo-scenario";
constexpr int kVersion = 1;

constexpr std::size_t kMaxFamilyMembers = 64;

// "physical": {key: SI value}, converted once into the base and the parameters (units.hpp).
// `parameters` is the file's "parameters" object (or null), for the conflicts.
std::string readPhysical(const Json& object, const Json* parameters, Scenario& s)
{
    if (!object.is_object())
        return "physical must be an object of SI values {\"supply_pressure\": 7e6, \"mass\": 12, ...}, got " +
               typeName(object);
    std::vector<PhysicalValue> values;
    for (const auto& [key, value] : object.items()) {
        const PhysicalKey* k = findPhysicalKey(key);
        if (!k) {
            std::string known;
            for (const PhysicalKey& each : physicalKeys())
                known += (known.empty() ? "" : ", ") + std::string(each.key);
            return "unknown key 'physical." + excerptText(key) + "' (allowed: " + known + ")";
        }
        if (!value.is_number() || !std::isfinite(value.get<double>()))
            return "physical." + key + " must be a finite number in " + std::string(k->unit) + ", got " +
                   typeName(value) + " " + shown(value);
        if (k->parameter && parameters && parameters->contains(specOf(k->parameter).key))
            return "physical." + key + " and parameters." + std::string(specOf(k->parameter).key) + " both set " +
                   std::string(specOf(k->parameter).symbol) +
                   "; give it once (in SI in physical, or nondimensional in parameters)";
        values.push_back({k, value.get<double>()});
    }
    if (object.contains("spool_diameter") && object.contains("port_width"))
        return "physical.spool_diameter and physical.port_width both give the spool (W = pi D); give one of them";
    if (object.contains("piston_area") && object.contains("bore_diameter"))
        return "physical.piston_area and physical.bore_diameter both give the bore side's area (A_A = pi D_bore^2 / "
               "4); "
               "give one of them";
    // K1 follows the base's bulk modulus unless the parameters give it.
    const PhysicalKey* beta = findPhysicalKey("bulk_modulus");
    if (!object.contains("bulk_modulus") && !(parameters && parameters->contains("k1")))
        values.push_back({beta, PhysicalBase{}.bulkModulus});
    PhysicalBase base;
    if (std::string error = applyPhysical(values, base, s.parameters); !error.empty())
        return "physical." + error;
    s.physical = base;
    return {};
}

// "family": {"parameter": key, "values": [...]}; every member must be a valid parameter set.
std::string readFamily(const Json& object, const Parameters& base, Family& family)
{
    if (!object.is_object())
        return "family must be an object {\"parameter\": key, \"values\": [...]}, got " + typeName(object);
    for (const auto& [key, value] : object.items())
        if (key != "parameter" && key != "values")
            return "unknown key 'family." + excerptText(key) + "' (allowed: parameter, values)";
    const auto name = object.find("parameter");
    if (name == object.end() || !name->is_string())
        return "family.parameter must be a parameter key (see --list-params)";
    const ParamSpec* spec = findParameter(name->get<std::string>());
    if (!spec)
        return "family.parameter: unknown parameter '" + excerptText(name->get<std::string>()) + "'";
    const auto values = object.find("values");
    if (values == object.end() || !values->is_array() || values->empty() || values->size() > kMaxFamilyMembers)
        return "family.values must be an array of 1 to " + std::to_string(kMaxFamilyMembers) + " values of " +
               std::string(spec->key);
    family.parameter = spec->key;
    family.values.clear();
    for (const Json& v : *values) {
        Parameters member = base;
        const std::string error = readParameter(member, *spec, v);
        if (!error.empty())
            return "family.values: " + error;
        const std::vector<std::string> problems = validate(member);
        if (!problems.empty())
            return "family.values: " + std::string(spec->key) + " = " + shown(v) + ": " + problems.front();
        family.values.push_back(getValue(member, *spec));
    }
    return {};
}

// The whole document, already parsed.
std::string readDocument(const Json& doc, Scenario& s)
{
    if (!doc.is_object())
        return "a scenario must be a JSON object, got " + typeName(doc);

    // Format marker and version come first, so that another kind of file is named as such.
    const auto format = doc.find("format");
    if (format == doc.end() || !format->is_string() || format->get<std::string>() != kFormat)
        return "format must be \"" + std::string(kFormat) + "\"" +
               (format == doc.end() ? std::string(", missing") : ", got " + shown(*format));
    const auto version = doc.find("version");
    if (version == doc.end() || !version->is_number_integer() || version->get<long long>() != kVersion)
        return "version must be " + std::to_string(kVersion) +
               (version == doc.end() ? std::string(", missing") : ", got " + shown(*version));

    for (const auto& [key, value] : doc.items()) {
        std::string error;
        if (key == "format" || key == "version") {
            continue;
        } else if (key == "name" || key == "description") {
            if (!value.is_string())
                return key + " must be a string, got " + typeName(value);
            (key == "name" ? s.name : s.description) = value.get<std::string>();
        } else if (key == "duration") {
            error = readNumber(value, key, 0.0, kMaxDuration, "T_c", s.duration);
        } else if (key == "cycles") {
            error = readNumber(value, key, 0.0, kMaxCycles, "input periods", s.cycles);
        } else if (key == "output_step") {
            error = readNumber(value, key, 0.0, kMaxOutputStep, "T_c", s.outputStep);
        } else if (key == "parameters") {
            error = readParameters(value, s.parameters);
        } else if (key == "family" || key == "physical") {
            continue; // read after the parameters, which they vary or convert into
        } else {
            return "unknown key '" + excerptText(key) +
                   "' (allowed: format, version, name, description, duration, cycles, "
                   "output_step, physical, parameters, family)";
        }
        if (!error.empty())
            return error;
    }
    if (const auto physical = doc.find("physical"); physical != doc.end()) {
        const auto parameters = doc.find("parameters");
        if (std::string error = readPhysical(*physical, parameters != doc.end() ? &*parameters : nullptr, s);
            !error.empty())
            return error;
    }
    if (std::string error = validateParameters(s.parameters); !error.empty())
        return error;
    if (std::string error = checkDuration(s); !error.empty())
        return error;
    if (const auto family = doc.find("family"); family != doc.end())
        return readFamily(*family, s.parameters, s.family);
    return {};
}

} // namespace

std::string checkDuration(const Scenario& s)
{
    const double length = s.effectiveDuration();
    if (s.duration == 0 && s.cycles > 0 && length > kMaxDuration)
        return "cycles " + formatNumber(s.cycles) + " at w = " + formatNumber(s.parameters.omega) + " last " +
               formatNumber(length) + " time units, more than the limit of " + formatNumber(kMaxDuration) +
               "; give fewer cycles (at most " +
               formatNumber(std::floor(kMaxDuration * s.parameters.omega / (2 * std::numbers::pi))) +
               ") or a --duration";
    if (length > kMaxDuration)
        return "duration " + formatNumber(length) + " is more than the limit of " + formatNumber(kMaxDuration);
    return {};
}

std::string checkRunLength(const Scenario& s)
{
    const double length = s.effectiveDuration();
    const double step = s.effectiveOutputStep();
    if (!(length > 0))
        return "no duration (give --duration T or --cycles N)";
    if (std::string error = checkDuration(s); !error.empty())
        return error;
    if (!(step > 0) || length / step > kMaxSamples)
        return "duration " + formatNumber(length) + " / output step " + formatNumber(step) + " gives more than " +
               formatNumber(kMaxSamples) + " samples; raise --output-step to at least " +
               formatNumber(length / kMaxSamples);
    return {};
}

Scenario Scenario::member(std::size_t i) const
{
    Scenario m = *this;
    m.family = {};
    if (const ParamSpec* spec = findParameter(family.parameter); spec && i < family.values.size())
        setValue(m.parameters, *spec, family.values[i]);
    return m;
}

PhysicalBase Scenario::base() const
{
    PhysicalBase b = physical.value_or(PhysicalBase{});
    b.bulkModulus = parameters.k1 * b.supplyPressure;
    return b;
}

double Scenario::effectiveDuration() const
{
    if (duration > 0)
        return duration;
    if (cycles > 0 && parameters.omega > 0)
        return cycles * 2.0 * std::numbers::pi / parameters.omega;
    return 0.0;
}

double Scenario::effectiveOutputStep() const
{
    return outputStep > 0 ? outputStep : defaultOutputStep(parameters);
}

namespace {

ScenarioResult parseScenarioText(std::string_view jsonText, std::string_view sourceName)
{
    ScenarioResult result;
    const std::string prefix = std::string(sourceName) + ": ";

    JsonDocument parsed = parseStrictJson(jsonText, kMaxScenarioBytes, kMaxScenarioNesting, "a scenario file",
                                          "a scenario is an object of objects, three levels deep");
    if (!parsed.error.empty()) {
        result.error = prefix + parsed.error;
        return result;
    }
    const Json& doc = parsed.doc;

    std::string error;
    try {
        error = readDocument(doc, result.scenario);
    } catch (const Json::exception& e) {
        error = e.what();
    }
    if (!error.empty()) {
        result.error = prefix + error;
        result.scenario = Scenario{};
    }
    return result;
}

} // namespace

ScenarioResult parseScenario(std::string_view jsonText, std::string_view sourceName)
{
    ScenarioResult result = parseScenarioText(jsonText, sourceName);
    // Whatever of the file a message quotes is escaped.
    result.error = printableText(result.error);
    return result;
}

std::string serializeScenario(const Scenario& s)
{
    // Object keys keep insertion order; doubles are dumped shortest round-trip by nlohmann.
    OrderedJson doc;
    doc["format"] = kFormat;
    doc["version"] = kVersion;
    doc["name"] = s.name;
    doc["description"] = s.description;
    doc["duration"] = s.duration;
    doc["cycles"] = s.cycles;
    doc["output_step"] = s.outputStep;
    // The base's scale constants; beta and V_t are K1 and K2 among the parameters.
    if (s.physical) {
        OrderedJson physical = OrderedJson::object();
        for (const PhysicalKey& key : physicalKeys())
            if (key.isBase() && key.perMember == 1.0 && !key.fromMember && !key.parameter &&
                (s.physical->ratedFlow > 0 ||
                 (key.base != &PhysicalBase::ratedFlow && key.base != &PhysicalBase::ratedPressureDrop)))
                physical[std::string(key.key)] = *s.physical.*key.base; // the datasheet's keys only when given
        doc["physical"] = std::move(physical);
    }
    OrderedJson params = OrderedJson::object();
    for (const ParamSpec& spec : parameterTable()) {
        if (spec.isChoice())
            params[std::string(spec.key)] = formatValue(s.parameters, spec);
        else
            params[std::string(spec.key)] = getValue(s.parameters, spec);
    }
    doc["parameters"] = std::move(params);
    if (!s.family.empty()) {
        const ParamSpec* spec = findParameter(s.family.parameter);
        OrderedJson values = OrderedJson::array();
        for (double v : s.family.values) {
            if (spec && spec->isChoice()) {
                Parameters p;
                setValue(p, *spec, v);
                values.push_back(formatValue(p, *spec));
            } else {
                values.push_back(v);
            }
        }
        doc["family"] = {{"parameter", s.family.parameter}, {"values", std::move(values)}};
    }
    return doc.dump(2, ' ', false, OrderedJson::error_handler_t::replace) + "\n";
}

} // namespace hs
