// Guided lessons: the strict reader and the choices' order. The chain of step setups and the
// verification of every check and seek are in lesson_verify.cpp. See lesson.hpp for the format.
#include "lesson.hpp"

#include "json_read.hpp"
#include "presets.hpp"
#include "simulator.hpp"
#include "study.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

namespace hs {

namespace {

constexpr std::string_view kFormat = "hydroservo-lesson";
constexpr int kVersion = 1;

// A reading error: the place ("step 2: check[1]") and the reason.
struct Refusal {
    std::string text;
};

[[noreturn]] void refuse(const std::string& where, const std::string& reason)
{
    throw Refusal{where.empty() ? reason : where + ": " + reason};
}

void allowOnly(const Json& object, const std::string& where, std::initializer_list<std::string_view> keys)
{
    for (const auto& [key, value] : object.items()) {
        if (std::find(keys.begin(), keys.end(), key) != keys.end())
            continue;
        std::string allowed;
        for (std::string_view k : keys)
            allowed += (allowed.empty() ? "" : ", ") + std::string(k);
        refuse(where, "unknown key '" + excerptText(key) + "' (allowed: " + allowed + ")");
    }
}

std::string readString(const Json& object, std::string_view key, const std::string& where, bool required)
{
    const auto it = object.find(key);
    if (it == object.end()) {
        if (required)
            refuse(where, std::string(key) + " is missing (a string)");
        return {};
    }
    if (!it->is_string())
        refuse(where, std::string(key) + " must be a string, got " + typeName(*it) + " " + shown(*it));
    return it->get<std::string>();
}

double readNumberIn(const Json& value, const std::string& where, std::string_view key, double lo, double hi,
                    std::string_view unit)
{
    double out = 0;
    if (std::string error = readNumber(value, key, lo, hi, unit, out); !error.empty())
        refuse(where, error);
    return out;
}

std::string eventKindList()
{
    return eventKindNames(", ");
}

// The names of the event kinds a check's "at" takes: the short ones, then the full ones.
struct KindAlias {
    std::string_view name;
    EventKind kind;
};
constexpr KindAlias kKindAliases[] = {
    {"stick", EventKind::Stick},  {"breakaway", EventKind::Breakaway},        {"reversal", EventKind::Reversal},
    {"stop", EventKind::StopHit}, {"cavitation", EventKind::CavitationStart},
};
constexpr std::string_view kDrivingForceSymbol = "F_d"; // docs/model.md (2.10): the signal driving_force
constexpr std::string_view kDwell = kDwellQuantity;

std::string eventAliasList()
{
    std::string list;
    for (const KindAlias& a : kKindAliases)
        list += (list.empty() ? "" : ", ") + std::string(a.name);
    return list + " (or a full event kind: " + eventKindList() + ")";
}

std::string joined(const std::vector<std::string>& items)
{
    std::string out;
    for (const std::string& i : items)
        out += (out.empty() ? "" : ", ") + i;
    return out;
}

LessonEventRef readEventRef(const Json& at, const std::string& where)
{
    const std::string form = "at must be \"KIND:N\" (KIND one of " + eventAliasList() + ", N a whole number from 1)";
    if (!at.is_string())
        refuse(where, form + ", got " + shown(at));
    const std::string text = at.get<std::string>();
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos)
        refuse(where, form + ", got \"" + excerptText(text) + "\"");
    const std::string kind = text.substr(0, colon);
    const std::string number = text.substr(colon + 1);
    const std::optional<EventKind> k = findEventKindAlias(kind);
    if (!k)
        refuse(where, "at: '" + excerptText(kind) + "' is no event kind (one of " + eventAliasList() + ")");
    if (number.empty() || number.size() > 7 ||
        !std::all_of(number.begin(), number.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        std::stoll(number) < 1 || std::stoll(number) > 1'000'000)
        refuse(where, "at: N must be a whole number from 1 (the first " + kind + ") to 1000000, got \"" +
                          excerptText(number) + "\"");
    return {*k, static_cast<int>(std::stoll(number))};
}

const ParamSpec& readNumericParameter(const std::string& key, const std::string& where)
{
    const ParamSpec* spec = findParameter(key);
    if (!spec)
        refuse(where, "than: '" + excerptText(key) +
                          "' is neither \"previous\" nor a parameter (see hydroservo-cli --list-params)");
    if (spec->isChoice())
        refuse(where, "than: '" + excerptText(key) + "' is a choice parameter, not a number to compare with");
    return *spec;
}

// "from": T or {"cycles": N}.
void readFrom(const Json& from, const std::string& where, double& time, double& cycles)
{
    if (from.is_object()) {
        allowOnly(from, where + ": from", {"cycles"});
        if (!from.contains("cycles"))
            refuse(where, "from must be a time T or {\"cycles\": N}, got " + shown(from));
        cycles = readNumberIn(from.at("cycles"), where, "from.cycles", 0.0, kMaxCycles, "input periods");
    } else if (from.is_number()) {
        time = readNumberIn(from, where, "from", 0.0, kMaxDuration, "T_c");
    } else {
        refuse(where, "from must be a time T or {\"cycles\": N}, got " + shown(from));
    }
}

LessonCheck readCheck(const Json& j, const std::string& where, bool hasPrevious)
{
    if (!j.is_object())
        refuse(where,
               "a check must be an object {\"measure\", \"compare\", \"than\", \"tolerance\"}, got " + typeName(j));
    allowOnly(j, where, {"measure", "at", "abs", "from", "compare", "than", "tolerance", "claim"});
    LessonCheck c;
    c.measure = readString(j, "measure", where, true);
    if (const auto at = j.find("at"); at != j.end()) {
        c.at = readEventRef(*at, where);
        if (!isEventQuantity(c.measure))
            refuse(where, "measure '" + excerptText(c.measure) + "' cannot be read at an event (" +
                              (findAnalysisMeasure(c.measure) ? "it is a measure of the whole run; " : "") +
                              "at an event: " + joined(eventQuantities()) + ")");
    } else if (!findAnalysisMeasure(c.measure)) {
        if (isEventQuantity(c.measure))
            refuse(where, "measure '" + excerptText(c.measure) + "' is read at an event: give \"at\": \"KIND:N\"");
        std::string known;
        for (const AnalysisMeasure& m : analysisMeasures())
            known += (known.empty() ? "" : ", ") + std::string(m.path);
        refuse(where, "measure '" + excerptText(c.measure) + "' does not exist (the analysis has: " + known +
                          "; with \"at\": " + joined(eventQuantities()) + ")");
    }
    if (const auto from = j.find("from"); from != j.end()) {
        if (c.at)
            refuse(where, "from is for a measure of the run; a check with \"at\" reads one instant");
        readFrom(*from, where, c.fromTime, c.fromCycles);
    }
    if (const auto abs = j.find("abs"); abs != j.end()) {
        if (!abs->is_boolean())
            refuse(where, "abs must be true or false, got " + shown(*abs));
        c.absolute = abs->get<bool>();
    }
    const std::string compare = readString(j, "compare", where, true);
    if (compare == "greater")
        c.compare = LessonCompare::Greater;
    else if (compare == "less")
        c.compare = LessonCompare::Less;
    else if (compare == "about")
        c.compare = LessonCompare::About;
    else
        refuse(where, "compare must be \"greater\", \"less\" or \"about\", got \"" + excerptText(compare) + "\"");
    const auto than = j.find("than");
    if (than == j.end())
        refuse(where, "than is missing (\"previous\", a number, a parameter or {\"param\", \"times\"})");
    if (than->is_string() && than->get<std::string>() == "previous") {
        if (!hasPrevious)
            refuse(where, "than \"previous\" in the first step: there is no step before to compare with");
        c.thanPrevious = true;
    } else if (than->is_string()) {
        c.thanParam = std::string(readNumericParameter(than->get<std::string>(), where).key);
    } else if (than->is_object() && than->contains("from")) {
        allowOnly(*than, where + ": than", {"from"});
        if (c.at)
            refuse(where, "than {\"from\": ...} compares a measure of the run over another window; a check with \"at\" "
                          "reads one instant");
        c.thanWindow = true;
        readFrom(than->at("from"), where + ": than", c.thanFromTime, c.thanFromCycles);
    } else if (than->is_object() && than->contains("at")) {
        allowOnly(*than, where + ": than", {"at"});
        if (!c.at)
            refuse(where, "than {\"at\": ...} compares with another event: the check needs its own \"at\"");
        c.thanAt = readEventRef(than->at("at"), where + ": than");
    } else if (than->is_object()) {
        allowOnly(*than, where + ": than", {"param", "times"});
        c.thanParam = std::string(readNumericParameter(readString(*than, "param", where + ": than", true), where).key);
        if (const auto times = than->find("times"); times != than->end())
            c.thanTimes = readNumberIn(*times, where, "than.times", -1e6, 1e6, "");
    } else if (than->is_number()) {
        c.than = readNumberIn(*than, where, "than", -1e300, 1e300, "");
    } else {
        refuse(where, "than must be \"previous\", a number, a parameter, {\"param\": KEY, \"times\": X} or {\"at\": "
                      "\"KIND:N\"}, got " +
                          shown(*than));
    }
    if (const auto tol = j.find("tolerance"); tol != j.end())
        c.tolerance = readNumberIn(*tol, where, "tolerance", 0.0, 1e300, "");
    if (c.compare == LessonCompare::About && !(c.tolerance > 0))
        refuse(where, "compare \"about\" needs a tolerance > 0 (|value - than| <= tolerance)");
    c.claim = readString(j, "claim", where, false);
    return c;
}

LessonStep readStep(const Json& j, std::size_t index)
{
    const std::string where = "step " + std::to_string(index + 1);
    if (!j.is_object())
        refuse(where, "a step must be an object, got " + typeName(j));
    allowOnly(j, where, {"title", "text", "preset", "set", "run", "predict", "check", "explain", "seek"});
    LessonStep s;
    s.title = readString(j, "title", where, false);
    s.text = readString(j, "text", where, true);
    s.preset = readString(j, "preset", where, false);
    s.explain = readString(j, "explain", where, false);
    if (const auto set = j.find("set"); set != j.end()) {
        if (!set->is_object())
            refuse(where,
                   "set must be an object {key: value} of parameters (see --list-params), got " + typeName(*set));
        for (const auto& [key, value] : set->items()) {
            const ParamSpec* spec = findParameter(key);
            if (!spec)
                refuse(where, "set: unknown parameter '" + excerptText(key) + "' (see hydroservo-cli --list-params)");
            Parameters probe;
            if (std::string error = readParameter(probe, *spec, value); !error.empty())
                refuse(where, "set: " + error);
            s.set.push_back({key, getValue(probe, *spec)});
        }
    }
    if (const auto run = j.find("run"); run != j.end()) {
        if (!run->is_object() || run->size() != 1 || (!run->contains("duration") && !run->contains("cycles")))
            refuse(where, "run must be {\"cycles\": N} or {\"duration\": T}, got " + shown(*run));
        if (run->contains("duration"))
            s.duration = readNumberIn(run->at("duration"), where, "run.duration", 0.0, kMaxDuration, "T_c");
        else
            s.cycles = readNumberIn(run->at("cycles"), where, "run.cycles", 0.0, kMaxCycles, "input periods");
        if (!(s.duration > 0) && !(s.cycles > 0))
            refuse(where, "run must be longer than 0");
    }
    if (const auto p = j.find("predict"); p != j.end()) {
        const std::string pw = where + ": predict";
        if (!p->is_object())
            refuse(pw, "must be an object {\"question\", \"choices\", \"answer\"}, got " + typeName(*p));
        allowOnly(*p, pw, {"question", "choices", "answer"});
        LessonPredict predict;
        predict.question = readString(*p, "question", pw, true);
        const auto choices = p->find("choices");
        if (choices == p->end() || !choices->is_array() || choices->size() < 2 || choices->size() > 8)
            refuse(pw, "choices must be an array of 2 to 8 strings or {\"text\", \"because\"} objects");
        for (const Json& c : *choices) {
            if (c.is_string()) {
                predict.choices.push_back({c.get<std::string>(), {}});
            } else if (c.is_object()) {
                const std::string cw = pw + ": choice " + std::to_string(predict.choices.size());
                allowOnly(c, cw, {"text", "because"});
                predict.choices.push_back({readString(c, "text", cw, true), readString(c, "because", cw, false)});
            } else {
                refuse(pw, "choices must be strings or {\"text\", \"because\"} objects, got " + shown(c));
            }
        }
        const auto answer = p->find("answer");
        if (answer == p->end() || !answer->is_number_integer() || answer->get<long long>() < 0 ||
            answer->get<long long>() >= static_cast<long long>(predict.choices.size()))
            refuse(pw, "answer must be the index of the right choice, 0 to " +
                           std::to_string(predict.choices.size() - 1) +
                           (answer == p->end() ? std::string(", missing") : ", got " + shown(*answer)));
        predict.answer = static_cast<int>(answer->get<long long>());
        s.predict = std::move(predict);
    }
    if (const auto c = j.find("check"); c != j.end()) {
        if (c->is_array()) {
            if (c->empty())
                refuse(where, "check must be a check object or a non-empty array of them");
            for (std::size_t k = 0; k < c->size(); ++k)
                s.checks.push_back(readCheck((*c)[k], where + ": check[" + std::to_string(k + 1) + "]", index > 0));
        } else {
            s.checks.push_back(readCheck(*c, where + ": check", index > 0));
        }
    }
    if (const auto seek = j.find("seek"); seek != j.end()) {
        const std::string sw = where + ": seek";
        if (!seek->is_object())
            refuse(sw, "must be {\"event\": KIND, \"number\": N} or {\"time\": T}, got " + shown(*seek));
        LessonSeek target;
        if (seek->contains("time")) {
            allowOnly(*seek, sw, {"time"});
            target.byEvent = false;
            target.time = readNumberIn(seek->at("time"), sw, "time", 0.0, kMaxDuration, "T_c");
        } else {
            allowOnly(*seek, sw, {"event", "number"});
            const std::string kind = readString(*seek, "event", sw, true);
            const std::optional<EventKind> k = findEventKind(kind);
            if (!k)
                refuse(sw, "event '" + excerptText(kind) + "' is no event kind (one of " + eventKindList() + ")");
            target.kind = *k;
            if (const auto n = seek->find("number"); n != seek->end()) {
                if (!n->is_number_integer() || n->get<long long>() < 1 || n->get<long long>() > 1'000'000)
                    refuse(sw, "number must be a whole number from 1 (the first " + kind + "), got " + shown(*n));
                target.number = static_cast<int>(n->get<long long>());
            }
        }
        s.seek = target;
    }
    return s;
}

Lesson readLesson(const Json& doc)
{
    if (!doc.is_object())
        refuse("", "a lesson must be a JSON object, got " + typeName(doc));
    const auto format = doc.find("format");
    if (format == doc.end() || !format->is_string() || format->get<std::string>() != kFormat)
        refuse("", "format must be \"" + std::string(kFormat) + "\"" +
                       (format == doc.end() ? std::string(", missing") : ", got " + shown(*format)));
    const auto version = doc.find("version");
    if (version == doc.end() || !version->is_number_integer() || version->get<long long>() != kVersion)
        refuse("", "version must be " + std::to_string(kVersion) +
                       (version == doc.end() ? std::string(", missing") : ", got " + shown(*version)));
    allowOnly(doc, "", {"format", "version", "title", "summary", "author", "steps"});
    Lesson lesson;
    lesson.title = readString(doc, "title", "", true);
    lesson.summary = readString(doc, "summary", "", false);
    lesson.author = readString(doc, "author", "", false);
    const auto steps = doc.find("steps");
    if (steps == doc.end() || !steps->is_array() || steps->empty() || steps->size() > kMaxLessonSteps)
        refuse("", "steps must be an array of 1 to " + std::to_string(kMaxLessonSteps) + " steps");
    for (std::size_t i = 0; i < steps->size(); ++i)
        lesson.steps.push_back(readStep((*steps)[i], i));
    return lesson;
}

} // namespace

std::vector<std::string> eventQuantities()
{
    std::vector<std::string> out;
    for (const SignalSpec& s : signalTable()) {
        out.emplace_back(s.key);
        if (s.key == "driving_force")
            out.emplace_back(kDrivingForceSymbol);
    }
    out.emplace_back(kDwell);
    return out;
}

const SignalSpec* eventQuantitySignal(std::string_view quantity)
{
    return findSignal(quantity == kDrivingForceSymbol ? std::string_view("driving_force") : quantity);
}

bool isEventQuantity(std::string_view quantity)
{
    return quantity == kDwell || eventQuantitySignal(quantity);
}

std::optional<EventKind> findEventKind(std::string_view name)
{
    for (int k = 0; k < static_cast<int>(EventKind::Count); ++k)
        if (eventKindName(static_cast<EventKind>(k)) == name)
            return static_cast<EventKind>(k);
    return std::nullopt;
}

std::string eventKindNames(std::string_view separator)
{
    std::string list;
    for (int k = 0; k < static_cast<int>(EventKind::Count); ++k)
        list += (list.empty() ? "" : std::string(separator)) + std::string(eventKindName(static_cast<EventKind>(k)));
    return list;
}

std::optional<EventKind> findEventKindAlias(std::string_view name)
{
    for (const KindAlias& a : kKindAliases)
        if (a.name == name)
            return a.kind;
    return findEventKind(name);
}

std::string eventRefText(const LessonEventRef& at)
{
    return std::string(eventKindName(at.kind)) + " " + std::to_string(at.number);
}

std::string checkQuantityText(const LessonCheck& check)
{
    std::string text = check.absolute ? "|" + check.measure + "|" : check.measure;
    if (check.at)
        text += " at " + eventRefText(*check.at);
    if (check.fromCycles > 0)
        text += " after " + formatReadable(check.fromCycles) + " cycle(s)";
    else if (check.fromTime > 0)
        text += " from t = " + formatReadable(check.fromTime);
    return text;
}

std::string_view lessonCompareName(LessonCompare c)
{
    switch (c) {
    case LessonCompare::Greater: return "greater";
    case LessonCompare::Less: return "less";
    case LessonCompare::About: return "about";
    }
    return "?";
}

LessonResult parseLesson(std::string_view jsonText, std::string_view sourceName)
{
    LessonResult result;
    const std::string prefix = std::string(sourceName) + ": ";
    JsonDocument parsed = parseStrictJson(jsonText, kMaxLessonBytes, 16, "a lesson file",
                                          "a lesson is an object of steps, four levels deep");
    if (!parsed.error.empty()) {
        result.error = printableText(prefix + parsed.error);
        return result;
    }
    try {
        result.lesson = readLesson(parsed.doc);
        // FNV-1a, 64 bits, of the file's bytes.
        std::uint64_t h = 14695981039346656037ull;
        for (const unsigned char c : jsonText)
            h = (h ^ c) * 1099511628211ull;
        result.lesson.seed = h;
    } catch (const Refusal& r) {
        result.error = printableText(prefix + r.text);
    } catch (const Json::exception& e) {
        result.error = printableText(prefix + e.what());
    }
    if (!result.error.empty())
        result.lesson = Lesson{};
    return result;
}

LessonResult loadLessonFile(const std::filesystem::path& file)
{
    LessonResult result;
    std::error_code ec;
    const auto size = std::filesystem::file_size(file, ec);
    if (ec) {
        result.error = printableText(file.string() + ": cannot read: " + ec.message());
        return result;
    }
    if (size > kMaxLessonBytes) {
        result.error =
            printableText(file.string() + ": is " + std::to_string(size) + " bytes; a lesson file is at most " +
                          std::to_string(kMaxLessonBytes) + " bytes (1 MiB)");
        return result;
    }
    // Read at most one byte past the limit, whatever the file claims its size is (/proc, a file
    // that grows): parseLesson then refuses it by its size.
    std::ifstream in(file, std::ios::binary);
    if (!in.is_open()) {
        result.error = printableText(file.string() + ": cannot read");
        return result;
    }
    std::string text;
    char chunk[1 << 14];
    while (text.size() <= kMaxLessonBytes && (in.read(chunk, sizeof chunk), in.gcount() > 0))
        text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (in.bad()) {
        result.error = printableText(file.string() + ": cannot read");
        return result;
    }
    return parseLesson(text, file.string());
}

std::vector<std::filesystem::path> lessonDirectories(const std::filesystem::path& exeDir)
{
    std::vector<std::filesystem::path> dirs;
    if (const char* overridden = std::getenv("HYDROSERVO_LESSON_DIR"); overridden && *overridden)
        dirs.emplace_back(overridden);
    if (const char* data = std::getenv("XDG_DATA_HOME"); data && *data)
        dirs.push_back(std::filesystem::path(data) / "hydroservo" / "lessons");
    else if (const char* home = std::getenv("HOME"); home && *home)
        dirs.push_back(std::filesystem::path(home) / ".local" / "share" / "hydroservo" / "lessons");
    dirs.push_back((exeDir / ".." / "share" / "hydroservo" / "lessons").lexically_normal());
    return dirs;
}

std::vector<LessonInfo> listLessons(const std::vector<std::filesystem::path>& dirs)
{
    std::map<std::string, LessonInfo> found;
    for (const std::filesystem::path& dir : dirs) {
        std::error_code ec;
        for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
            const std::filesystem::path& file = it->path();
            if (file.extension() != ".json" || !it->is_regular_file(ec) || found.contains(file.stem().string()))
                continue;
            LessonInfo info;
            info.name = file.stem().string();
            info.file = file;
            const LessonResult r = loadLessonFile(file);
            info.title = r.lesson.title;
            info.error = r.error;
            found.emplace(info.name, std::move(info));
        }
    }
    std::vector<LessonInfo> out;
    for (auto& [name, info] : found)
        out.push_back(std::move(info));
    return out;
}

std::vector<std::size_t> choiceOrder(const Lesson& lesson, std::size_t step)
{
    std::vector<std::size_t> order;
    if (step >= lesson.steps.size() || !lesson.steps[step].predict)
        return order;
    const std::size_t n = lesson.steps[step].predict->choices.size();
    for (std::size_t k = 0; k < n; ++k)
        order.push_back(k);
    // splitmix64 from the seed and the step.
    std::uint64_t state = lesson.seed ^ (0x9e3779b97f4a7c15ull * (step + 1));
    const auto next = [&state] {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    };
    for (std::size_t k = n; k > 1; --k)
        std::swap(order[k - 1], order[static_cast<std::size_t>(next() % k)]);
    return order;
}

} // namespace hs
