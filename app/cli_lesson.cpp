// hydroservo-cli lesson: lists the lessons found, and verifies lessons headless: every step is set
// up and run as the GUI would, and each check is evaluated on that run (model/lesson.hpp).
//
//   hydroservo-cli lesson --list
//   hydroservo-cli lesson --verify FILE|NAME... | --verify --all
//
// Per check it prints the measure, the value, the comparison and "held" or "did not hold"; per
// seek, where it lands. Exit 0 when every check holds and every seek finds its event, 1 when one
// does not (naming it), 2 for a malformed lesson (also a check at an event the run does not have:
// found only once the step has run) or a usage error, 130 on Ctrl+C.
#include "cli_commands.hpp"

#include "lesson.hpp"
#include "parameters.hpp"
#include "presets.hpp"
#include "simulator.hpp"
#include "text.hpp"

#include <QCommandLineParser>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace hs::cli {

namespace {

std::string setupText(const Lesson& lesson, std::size_t i, const Scenario& s)
{
    std::size_t first = i;
    while (first > 0 && lesson.steps[first].preset.empty())
        --first;
    const std::string preset =
        lesson.steps[first].preset.empty() ? std::string(kDefaultPreset) : lesson.steps[first].preset;
    std::string text = "preset " + printableText(preset);
    std::vector<std::string> keys; // each key set since the preset, once, with its value now
    for (std::size_t k = first; k <= i; ++k)
        for (const LessonSetting& setting : lesson.steps[k].set)
            if (std::find(keys.begin(), keys.end(), setting.key) == keys.end())
                keys.push_back(setting.key);
    for (const std::string& key : keys)
        if (const ParamSpec* spec = findParameter(key))
            text += ", " + key + " = " + formatValue(s.parameters, *spec);
    text += s.duration > 0 ? ", duration " + formatReadable(s.duration) : ", " + formatReadable(s.cycles) + " cycles";
    return text;
}

} // namespace

std::optional<Failure> lessonCommand(const QStringList& arguments, const std::filesystem::path& exeDir,
                                     std::ostream& out, std::ostream& err)
{
    (void)err;
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("hydroservo-cli lesson: lists the lessons, or verifies lessons: runs every step and evaluates "
                       "each check on that run. Exit 0 when all hold, 1 when one does not, 2 for a malformed lesson."));
    const QCommandLineOption help = parser.addHelpOption();
    const QCommandLineOption list(QStringLiteral("list"), QStringLiteral("List the lessons found, and where."));
    const QCommandLineOption verify(QStringLiteral("verify"),
                                    QStringLiteral("Verify the lessons given as files or names (or --all)."));
    const QCommandLineOption all(QStringLiteral("all"), QStringLiteral("With --verify: every lesson found."));
    parser.addOptions({list, verify, all});
    parser.addPositionalArgument(QStringLiteral("FILE|NAME"),
                                 QStringLiteral("Lesson files, or names of lessons found."));
    if (!parser.parse(arguments))
        return Failure{kExitUsage, "lesson: " + str(parser.errorText()) + " (see lesson --help)"};
    if (parser.isSet(help)) {
        out << str(parser.helpText());
        return std::nullopt;
    }
    const std::vector<std::filesystem::path> dirs = lessonDirectories(exeDir);
    const std::vector<LessonInfo> found = listLessons(dirs);
    if (parser.isSet(list)) {
        if (parser.isSet(verify) || !parser.positionalArguments().isEmpty())
            return Failure{kExitUsage, "lesson: --list takes no lessons and no --verify"};
        out << "Lessons (searched in order:";
        for (const auto& d : dirs)
            out << ' ' << d.string();
        out << "):\n";
        std::size_t width = 4;
        for (const LessonInfo& l : found)
            width = std::max(width, l.name.size());
        for (const LessonInfo& l : found)
            out << "  " << printableText(l.name) << std::string(width - l.name.size() + 2, ' ')
                << (l.error.empty() ? printableText(l.title) : "(does not read: " + l.error + ")") << '\n';
        if (found.empty())
            out << "  (none)\n";
        return std::nullopt;
    }
    if (!parser.isSet(verify))
        return Failure{kExitUsage, "lesson: give --list, or --verify with lesson files or names (see lesson --help)"};

    // The lessons: files, names of lessons found, or all of them. All are read before any runs.
    std::vector<std::filesystem::path> files;
    if (parser.isSet(all)) {
        if (!parser.positionalArguments().isEmpty())
            return Failure{kExitUsage, "lesson: --all takes no lesson names"};
        for (const LessonInfo& l : found)
            files.push_back(l.file);
        if (files.empty())
            return Failure{kExitUsage, "lesson: no lessons found in any lesson folder (see lesson --list)"};
    } else {
        for (const QString& arg : parser.positionalArguments()) {
            const std::filesystem::path asFile(str(arg));
            std::error_code ec;
            if (std::filesystem::is_regular_file(asFile, ec)) {
                files.push_back(asFile);
                continue;
            }
            const auto named =
                std::find_if(found.begin(), found.end(), [&](const LessonInfo& l) { return l.name == str(arg); });
            if (named == found.end())
                return Failure{kExitUsage,
                               "lesson: '" + str(arg) + "' is neither a file nor a lesson found (see lesson --list)"};
            files.push_back(named->file);
        }
        if (files.empty())
            return Failure{kExitUsage, "lesson: --verify needs lesson files or names, or --all"};
    }
    // A lesson that does not read, or whose steps cannot be set up (an unknown preset, settings
    // that make an invalid set, a run too long), is malformed: refused before any runs.
    const std::filesystem::path presetDir = presetDirectory(exeDir);
    std::vector<Lesson> lessons;
    for (const auto& file : files) {
        LessonResult r = loadLessonFile(file);
        if (!r.error.empty())
            return Failure{kExitUsage, "lesson: " + r.error};
        if (std::string e = checkLessonSetups(r.lesson, presetDir); !e.empty())
            return Failure{kExitUsage, "lesson: " + printableText(file.string()) + ": " + e +
                                           " (the lesson is malformed; nothing was run)"};
        lessons.push_back(std::move(r.lesson));
    }

    InterruptScope interrupts;
    std::vector<std::string> failed;
    std::vector<std::string> malformed; // checks that name an event the run does not have
    std::size_t checks = 0, held = 0;
    for (std::size_t n = 0; n < lessons.size(); ++n) {
        const Lesson& lesson = lessons[n];
        out << printableText(files[n].string()) << ": \"" << printableText(lesson.title) << "\" ("
            << lesson.steps.size() << " steps)\n";
        const LessonVerification v = verifyLesson(lesson, presetDir, {}, &InterruptScope::flag());
        if (auto f = InterruptScope::failure("lesson"))
            return f;
        for (std::size_t i = 0; i < v.steps.size(); ++i) {
            const LessonStep& step = lesson.steps[i];
            const StepVerification& sv = v.steps[i];
            const std::string where = printableText(files[n].string()) + " step " + std::to_string(i + 1);
            out << "  step " << (i + 1) << (step.title.empty() ? "" : " \"" + printableText(step.title) + "\"");
            if (!sv.error.empty()) {
                out << ": " << printableText(sv.error) << '\n';
                failed.push_back(where + ": " + sv.error);
            } else {
                out << " (" << setupText(lesson, i, lessonStepScenario(lesson, i, presetDir).scenario) << ")\n";
            }
            for (const CheckOutcome& c : sv.checks) {
                ++checks;
                held += c.held ? 1 : 0;
                if (!c.problem.empty()) {
                    out << "    check " << printableText(checkQuantityText(*c.check)) << ": "
                        << printableText(c.problem) << ", cannot be evaluated\n";
                    malformed.push_back(where + ": check " + checkQuantityText(*c.check) + ": " + c.problem);
                    continue;
                }
                out << "    check " << printableText(describeCheck(*c.check, c.than)) << ": "
                    << printableText(checkQuantityText(*c.check)) << " = " << formatReadable(c.value)
                    << (c.check->compare == LessonCompare::About
                            ? " (off by " + formatReadable(std::abs(c.value - c.than)) + ")"
                            : "")
                    << ", " << (c.held ? "held" : "did not hold") << '\n';
                if (!c.held)
                    failed.push_back(where + ": " + describeCheck(*c.check, c.than) + " (measured " +
                                     formatReadable(c.value) + ")");
            }
            if (step.seek) {
                if (sv.seekTime)
                    out << "    seek "
                        << (step.seek->byEvent
                                ? std::string(eventKindName(step.seek->kind)) + " " + std::to_string(step.seek->number)
                                : "time")
                        << ": t = " << formatReadable(*sv.seekTime) << '\n';
                else if (!sv.seekProblem.empty()) {
                    out << "    " << sv.seekProblem << ", did not hold\n";
                    failed.push_back(where + ": " + sv.seekProblem);
                }
            }
        }
    }
    out << held << " of " << checks << " checks held in " << lessons.size() << " lesson(s)\n";
    if (!malformed.empty()) {
        std::string message = "lesson: " + printableText(malformed.front()) + " (the lesson is malformed)";
        if (malformed.size() > 1)
            message += " (and " + std::to_string(malformed.size() - 1) + " more above)";
        return Failure{kExitUsage, message};
    }
    if (!failed.empty()) {
        std::string message = "lesson: " + std::to_string(failed.size()) + " claim(s) did not hold: " + failed.front();
        if (failed.size() > 1)
            message += " (and " + std::to_string(failed.size() - 1) + " more above)";
        return Failure{1, message};
    }
    return std::nullopt;
}

} // namespace hs::cli
