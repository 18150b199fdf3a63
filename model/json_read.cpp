// Strict reading of the project's JSON files (scenarios, lessons): see json_read.hpp.
#include "json_read.hpp"

#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace hs {

// The text of a JSON value for a message, shortened.
std::string shown(const Json& value)
{
    std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (text.size() > 60)
        text = text.substr(0, 57) + "...";
    return text;
}

std::string typeName(const Json& value)
{
    return std::string(value.type_name());
}

// Line and column (1-based) of the byte at zero-based offset `index`.
std::pair<std::size_t, std::size_t> lineColumn(std::string_view text, std::size_t index)
{
    index = std::min(index, text.size());
    std::size_t line = 1;
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < index; ++i) {
        if (text[i] == '\n') {
            ++line;
            lineStart = i + 1;
        }
    }
    return {line, index - lineStart + 1};
}

namespace {

// Where the text first nests deeper than maxDepth ('[' and '{' outside strings), or npos.
std::size_t excessNesting(std::string_view text, int maxDepth)
{
    int depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > maxDepth)
                return i;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return std::string_view::npos;
}

// The part of nlohmann's message after its own position prefix ("...: syntax error ...").
std::string parseErrorDetail(const char* what)
{
    std::string text = what;
    const auto pos = text.find(": ");
    return pos == std::string::npos ? text : text.substr(pos + 2);
}

// A number too large for a double ("1e999") stops the JSON parser itself: find the number in
// the text to name its key, line and column.
std::string overflowMessage(std::string_view text, const char* what)
{
    const std::string message = what;
    const auto open = message.find('\'');
    const auto close = message.rfind('\'');
    if (open == std::string::npos || close <= open)
        return "number out of range: " + excerptText(message, 200);
    const std::string number = message.substr(open + 1, close - open - 1);
    const auto at = text.find(number);
    if (at == std::string_view::npos)
        return excerptText(number) + " is not a finite number";
    // The key is the last string literal before the ':' in front of the number.
    std::string key = "value";
    const auto colon = text.rfind(':', at);
    if (colon != std::string_view::npos) {
        const auto keyEnd = text.rfind('"', colon);
        const auto keyStart =
            keyEnd == std::string_view::npos || keyEnd == 0 ? std::string_view::npos : text.rfind('"', keyEnd - 1);
        if (keyStart != std::string_view::npos)
            key = std::string(text.substr(keyStart + 1, keyEnd - keyStart - 1));
    }
    const auto [line, column] = lineColumn(text, at);
    return excerptText(key) + " must be a finite number, got " + excerptText(number) + " (line " +
           std::to_string(line) + ", column " + std::to_string(column) + ")";
}

} // namespace

JsonDocument parseStrictJson(std::string_view text, std::size_t maxBytes, int maxNesting, std::string_view what,
                             std::string_view shapeHint)
{
    JsonDocument result;
    // Size and nesting first, so that a hostile text costs neither time nor memory.
    if (text.size() > maxBytes) {
        result.error = "is " + std::to_string(text.size()) + " bytes; " + std::string(what) + " is at most " +
                       std::to_string(maxBytes) + " bytes" + (maxBytes == (1u << 20) ? " (1 MiB)" : "");
        return result;
    }
    if (const std::size_t at = excessNesting(text, maxNesting); at != std::string_view::npos) {
        const auto [line, column] = lineColumn(text, at);
        result.error = "nested deeper than " + std::to_string(maxNesting) + " levels at line " + std::to_string(line) +
                       ", column " + std::to_string(column) + " (" + std::string(shapeHint) + ")";
        return result;
    }

    // Parse, noting the first key that appears twice in one object (JSON allows it; we do not).
    std::vector<std::set<std::string>> keysSeen;
    std::string duplicate;
    const Json::parser_callback_t callback = [&](int, Json::parse_event_t event, Json& parsed) {
        switch (event) {
        case Json::parse_event_t::object_start: keysSeen.emplace_back(); break;
        case Json::parse_event_t::object_end:
            if (!keysSeen.empty())
                keysSeen.pop_back();
            break;
        case Json::parse_event_t::key:
            if (!keysSeen.empty() && !keysSeen.back().insert(parsed.get<std::string>()).second && duplicate.empty())
                duplicate = parsed.get<std::string>();
            break;
        default: break;
        }
        return true;
    };

    Json& doc = result.doc;
    try {
        doc = Json::parse(text.begin(), text.end(), callback, true, false);
    } catch (const Json::parse_error& e) {
        // e.byte is the 1-based index of the last byte read: the one that broke the syntax.
        const std::size_t index = e.byte > 0 ? e.byte - 1 : 0;
        const auto [line, column] = lineColumn(text, index);
        result.error = "JSON syntax error at line " + std::to_string(line) + ", column " + std::to_string(column) +
                       ": " + excerptText(parseErrorDetail(e.what()), 200);
        return result;
    } catch (const Json::out_of_range& e) {
        result.error = overflowMessage(text, e.what());
        return result;
    } catch (const Json::exception& e) {
        result.error = std::string("cannot read JSON: ") + e.what();
        return result;
    }
    if (!duplicate.empty()) {
        result.error = "duplicate key '" + excerptText(duplicate) + "'";
        return result;
    }

    return result;
}

// A finite number in [lo, hi], or an error naming the key.
std::string readNumber(const Json& value, std::string_view key, double lo, double hi, std::string_view unit,
                       double& out)
{
    const std::string range = rangeText(lo, hi, unit);
    if (!value.is_number())
        return std::string(key) + " must be a number in " + range + ", got " + typeName(value) + " " + shown(value);
    const double v = value.get<double>();
    if (!std::isfinite(v) || v < lo || v > hi)
        return std::string(key) + " must be in " + range + ", got " + shown(value);
    out = v;
    return {};
}

// One entry of "parameters" through the table.
std::string readParameter(Parameters& p, const ParamSpec& spec, const Json& value)
{
    if (spec.isChoice()) {
        if (!value.is_string())
            return std::string(spec.key) + " must be " + rangeText(spec) + ", got " + typeName(value) + " " +
                   shown(value);
        const ParseResult r = parseValue(spec, value.get<std::string>());
        if (!r.error.empty())
            return r.error;
        setValue(p, spec, r.value);
        return {};
    }
    if (!value.is_number())
        return std::string(spec.key) + " must be a number in " + rangeText(spec) + ", got " + typeName(value) + " " +
               shown(value);
    const double v = value.get<double>();
    std::string error = checkRange(spec, v);
    if (!error.empty())
        return error;
    setValue(p, spec, v);
    return {};
}

std::string readParameters(const Json& object, Parameters& p)
{
    if (!object.is_object())
        return "parameters must be an object, got " + typeName(object);
    for (const auto& [key, value] : object.items()) {
        const ParamSpec* spec = findParameter(key);
        if (!spec)
            return "unknown parameter '" + excerptText(key) + "'";
        std::string error = readParameter(p, *spec, value);
        if (!error.empty())
            return error;
    }
    return {};
}

std::string validateParameters(const Parameters& p)
{
    const std::vector<std::string> problems = validate(p);
    std::string joined;
    for (const auto& problem : problems)
        joined += (joined.empty() ? "" : "; ") + problem;
    return joined;
}

} // namespace hs
