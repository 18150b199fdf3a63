// Strict reading of the project's JSON files (scenarios, lessons): a document parsed with its size
// and nesting capped before parsing, duplicate keys refused, syntax errors at a line and column;
// and the readers of a number and of a "parameters" object through the parameter table, with
// messages naming the key, the value and the allowed range. Internal to model/: only .cpp files
// include it (nlohmann-json stays out of the public headers).
#pragma once

#include "parameters.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

namespace hs {

using Json = nlohmann::json;

// The text of a JSON value for a message, shortened; and the name of its type.
std::string shown(const Json& value);
std::string typeName(const Json& value);

// Line and column (1-based) of the byte at zero-based offset `index`.
std::pair<std::size_t, std::size_t> lineColumn(std::string_view text, std::size_t index);

struct JsonDocument {
    Json doc;
    std::string error; // empty on success; one line, without the source name
};
// Parse text of at most maxBytes, nested at most maxNesting deep. `what` names the kind of file in
// the size message ("a scenario file"), `shapeHint` says how deep such a file is.
JsonDocument parseStrictJson(std::string_view text, std::size_t maxBytes, int maxNesting, std::string_view what,
                             std::string_view shapeHint);

// A finite number in [lo, hi], or an error naming the key.
std::string readNumber(const Json& value, std::string_view key, double lo, double hi, std::string_view unit,
                       double& out);
// One entry of a "parameters" object through the table, and the whole object (every key known,
// every value in range, then the whole set validated).
std::string readParameter(Parameters& p, const ParamSpec& spec, const Json& value);
std::string readParameters(const Json& object, Parameters& p);

} // namespace hs
