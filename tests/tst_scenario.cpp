// Scenario files: write then read gives back the same scenario bit for bit (random valid
// parameter sets), every kind of rejection names its key, a syntax error gives line and column,
// and every preset file loads.
#include "presets.hpp"
#include "scenario.hpp"

#include <QDir>
#include <QTemporaryDir>
#include <QTest>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <random>

using namespace hs;

namespace {

bool contains(const std::string& text, std::string_view part)
{
    return text.find(part) != std::string::npos;
}

// A random valid parameter set: each value drawn in its table range (log-uniform for log
// sliders), then stiction >= coulomb and y_initial inside the stops.
Parameters randomParameters(std::mt19937_64& rng)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Parameters p;
    for (const ParamSpec& spec : parameterTable()) {
        if (spec.isChoice()) {
            setValue(p, spec, static_cast<double>(rng() % spec.choices.size()));
            continue;
        }
        const double r = unit(rng);
        double v = spec.minimum + r * (spec.maximum - spec.minimum);
        if (spec.scale == SliderScale::Log && spec.minimum > 0)
            v = spec.minimum * std::pow(spec.maximum / spec.minimum, r);
        setValue(p, spec, std::clamp(v, spec.minimum, spec.maximum));
    }
    const ParamSpec& stiction = specOf(&Parameters::stiction);
    p.stiction = p.coulomb + unit(rng) * (stiction.maximum - p.coulomb);
    // Chamber 2 must keep oil at the upper stop: volume_ratio > area_ratio * stroke.
    if (p.volume_ratio <= p.area_ratio * p.stroke)
        p.volume_ratio = 2 * p.area_ratio * p.stroke;
    const double yStop = p.stroke * p.k2;
    const ParamSpec& y0 = specOf(&Parameters::y_initial);
    p.y_initial = std::clamp((2 * unit(rng) - 1) * yStop, std::max(-yStop, y0.minimum), std::min(yStop, y0.maximum));
    return p;
}

bool bitEqual(double a, double b)
{
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// A scenario document with the given "parameters" body and extra top-level members.
std::string document(const std::string& parameters, const std::string& extra = {})
{
    return "{\"format\": \"hydroservo-scenario\", \"version\": 1, \"name\": \"n\", " + extra +
           "\"duration\": 10, \"parameters\": {" + parameters + "}}";
}

} // namespace

class TestScenario : public QObject {
    Q_OBJECT
private slots:
    void roundTrip_data();
    void roundTrip();
    void familyRoundTrip();
    void choicesRoundTripGenerically();
    void defaultsWhenMissing();
    void rejections_data();
    void rejections();
    void syntaxError_data();
    void syntaxError();
    void effectiveValues();
    void presetsLoad();
    void presetLookup();
};

void TestScenario::roundTrip_data()
{
    QTest::addColumn<unsigned>("seed");
    for (unsigned seed = 1; seed <= 40; ++seed)
        QTest::newRow(qPrintable(QString("seed %1").arg(seed))) << seed;
}

void TestScenario::roundTrip()
{
    QFETCH(unsigned, seed);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Scenario s;
    s.name = "Scénario \"" + std::to_string(seed) + "\"\tµ";
    s.description = "line one\nline two \\ slash";
    s.parameters = randomParameters(rng);
    QVERIFY(validate(s.parameters).empty());
    s.duration = seed % 2 ? unit(rng) * 1000 : 0;
    s.cycles = seed % 2 ? 0 : unit(rng) * 50;
    s.outputStep = seed % 3 ? unit(rng) : 0;

    const std::string text = serializeScenario(s);
    const ScenarioResult back = parseScenario(text);
    QVERIFY2(back.error.empty(), back.error.c_str());
    QVERIFY(back.scenario == s);
    for (const ParamSpec& spec : parameterTable())
        QVERIFY2(bitEqual(getValue(back.scenario.parameters, spec), getValue(s.parameters, spec)), spec.key.data());
    QVERIFY(bitEqual(back.scenario.duration, s.duration));
    QVERIFY(bitEqual(back.scenario.cycles, s.cycles));
    QVERIFY(bitEqual(back.scenario.outputStep, s.outputStep));
    // Writing again gives the same text.
    QCOMPARE(serializeScenario(back.scenario), text);
    // Every table key is written.
    for (const ParamSpec& spec : parameterTable())
        QVERIFY2(contains(text, "\"" + std::string(spec.key) + "\":"), spec.key.data());
}

// A family (numbers, and a choice parameter written by name) survives write and read, and each
// member is the base scenario with that one parameter changed.
void TestScenario::familyRoundTrip()
{
    Scenario s;
    s.name = "family";
    s.cycles = 3;
    s.family = {"mass", {0.1, 1.0 / 3.0, 5}};
    ScenarioResult back = parseScenario(serializeScenario(s));
    QVERIFY2(back.error.empty(), back.error.c_str());
    QVERIFY(back.scenario == s);
    QCOMPARE(back.scenario.member(1).parameters.mass, 1.0 / 3.0);
    QVERIFY(back.scenario.member(1).family.empty());
    Scenario expected = s;
    expected.family = {};
    expected.parameters.mass = 5;
    QVERIFY(back.scenario.member(2) == expected);

    s.family = {"input", {0, 1}};
    const std::string text = serializeScenario(s);
    QVERIFY(contains(text, "\"step\""));
    back = parseScenario(text);
    QVERIFY2(back.error.empty(), back.error.c_str());
    QCOMPARE(back.scenario.member(1).parameters.input, InputKind::Step);
}

// Every choice of every choice parameter, found through the table and not by name, is written as
// its text and read back; an unknown text is refused naming the key and every choice.
void TestScenario::choicesRoundTripGenerically()
{
    int choiceParameters = 0;
    for (const ParamSpec& spec : parameterTable()) {
        if (!spec.isChoice())
            continue;
        ++choiceParameters;
        for (std::size_t i = 0; i < spec.choices.size(); ++i) {
            Scenario s;
            s.cycles = 2;
            setValue(s.parameters, spec, static_cast<double>(i));
            QCOMPARE(getValue(s.parameters, spec), static_cast<double>(i));
            const std::string text = serializeScenario(s);
            const std::string entry = "\"" + std::string(spec.key) + "\": \"" + std::string(spec.choices[i]) + "\"";
            QVERIFY2(contains(text, entry), entry.c_str());
            const ScenarioResult back = parseScenario(text);
            QVERIFY2(back.error.empty(), back.error.c_str());
            QVERIFY(back.scenario == s);
        }
        const ScenarioResult bad = parseScenario(document("\"" + std::string(spec.key) + "\": \"no such choice\""));
        QVERIFY(contains(bad.error, spec.key));
        for (std::string_view choice : spec.choices)
            QVERIFY2(contains(bad.error, choice), bad.error.c_str());
        const ScenarioResult number = parseScenario(document("\"" + std::string(spec.key) + "\": 1"));
        QVERIFY2(contains(number.error, rangeText(spec)), number.error.c_str());
    }
    QVERIFY(choiceParameters >= 1);
}

void TestScenario::defaultsWhenMissing()
{
    const ScenarioResult r = parseScenario(document("\"mass\": 2"));
    QVERIFY2(r.error.empty(), r.error.c_str());
    Parameters expected;
    expected.mass = 2;
    QVERIFY(r.scenario.parameters == expected);
    QCOMPARE(r.scenario.duration, 10.0);
}

void TestScenario::rejections_data()
{
    QTest::addColumn<QString>("json");
    QTest::addColumn<QStringList>("mustContain");
    const auto row = [](const char* name, const std::string& json, QStringList parts) {
        QTest::newRow(name) << QString::fromStdString(json) << parts;
    };
    const QString massRange = QString::fromStdString(rangeText(specOf(&Parameters::mass), RangeForm::Listing));
    row("unknown top-level key", document("", "\"colour\": 3, "), {"colour"});
    row("unknown parameter", document("\"mas\": 1"), {"mas"});
    row("number as string", document("\"mass\": \"1\""), {"mass", massRange});
    row("bool as number", document("\"coulomb\": true"), {"coulomb"});
    row("null value", document("\"k1\": null"), {"k1"});
    row("input as number", document("\"input\": 1"), {"input", "sine", "step"});
    row("unknown input", document("\"input\": \"ramp\""), {"input", "ramp"});
    row("below range", document("\"mass\": -1"), {"mass", "-1", massRange});
    row("above range", document("\"mass\": 1e6"), {"mass", massRange});
    row("non-finite", document("\"mass\": 1e999"), {"mass", "1e999", "finite"});
    row("stiction below coulomb", document("\"coulomb\": 0.3, \"stiction\": 0.2"), {"stiction", "coulomb", "0.2"});
    row("y_initial outside stops", document("\"y_initial\": 190"), {"y_initial", "190"});
    row("parameters not an object", "{\"format\": \"hydroservo-scenario\", \"version\": 1, \"parameters\": [1]}",
        {"parameters"});
    row("negative duration", document("", "\"output_step\": -0.5, "), {"output_step", "-0.5"});
    row("duration as string", "{\"format\": \"hydroservo-scenario\", \"version\": 1, \"duration\": \"10\"}",
        {"duration"});
    row("name not a string", "{\"format\": \"hydroservo-scenario\", \"version\": 1, \"name\": 7}", {"name"});
    row("wrong format", "{\"format\": \"other\", \"version\": 1}", {"format", "other"});
    row("missing format", "{\"version\": 1}", {"format", "missing"});
    row("wrong version", "{\"format\": \"hydroservo-scenario\", \"version\": 2}", {"version", "2"});
    row("duplicate key", document("\"mass\": 1, \"mass\": 2"), {"duplicate", "mass"});
    row("not an object", "[1, 2]", {"object"});
    row("family of unknown parameter", document("", "\"family\": {\"parameter\": \"masss\", \"values\": [1]}, "),
        {"family.parameter", "masss"});
    row("family value out of range", document("", "\"family\": {\"parameter\": \"mass\", \"values\": [1, -2]}, "),
        {"family.values", "mass", "-2", massRange});
    row("family breaking stiction >= coulomb",
        document("\"stiction\": 0.2", "\"family\": {\"parameter\": \"coulomb\", \"values\": [0.1, 0.3]}, "),
        {"family.values", "coulomb", "0.3", "stiction"});
    row("family without values", document("", "\"family\": {\"parameter\": \"mass\", \"values\": []}, "),
        {"family.values"});
    row("family with unknown key", document("", "\"family\": {\"parameter\": \"mass\", \"vals\": [1]}, "),
        {"family.vals"});
}

void TestScenario::rejections()
{
    QFETCH(QString, json);
    QFETCH(QStringList, mustContain);
    const ScenarioResult r = parseScenario(json.toStdString(), "file.json");
    QVERIFY(!r.error.empty());
    QVERIFY2(r.error.starts_with("file.json: "), r.error.c_str());
    QVERIFY2(!contains(r.error, "\n"), r.error.c_str());
    for (const QString& part : mustContain)
        QVERIFY2(contains(r.error, part.toStdString()), qPrintable(QString::fromStdString(r.error) + " lacks " + part));
}

// Line and column of the first byte that breaks the syntax, counted by hand (1-based).
void TestScenario::syntaxError_data()
{
    QTest::addColumn<QString>("json");
    QTest::addColumn<int>("line");
    QTest::addColumn<int>("column");
    QTest::newRow("bare word") << "{\n  \"format\": \"hydroservo-scenario\",\n  \"version\": 1,\n  x\n}" << 4 << 3;
    QTest::newRow("trailing comma") << "{\"version\": 1,}" << 1 << 15;
    QTest::newRow("end of input") << "{\n\"name\":" << 2 << 8;
    QTest::newRow("bad literal on line 3") << "{\n\"a\": 1,\n\"b\": @\n}" << 3 << 6;
}

void TestScenario::syntaxError()
{
    QFETCH(QString, json);
    QFETCH(int, line);
    QFETCH(int, column);
    const ScenarioResult r = parseScenario(json.toStdString(), "s.json");
    QVERIFY(!r.error.empty());
    const std::string expected = "line " + std::to_string(line) + ", column " + std::to_string(column);
    QVERIFY2(contains(r.error, expected),
             qPrintable(QString::fromStdString(r.error) + " / expected " + QString::fromStdString(expected)));
    QVERIFY(r.error.starts_with("s.json: "));
}

// cycles * 2 pi / omega when no duration; the default output step is 1/200 period (sine).
void TestScenario::effectiveValues()
{
    Scenario s;
    s.cycles = 10;
    QCOMPARE(s.effectiveDuration(), 10 * 2 * std::numbers::pi / 0.2);
    QCOMPARE(s.effectiveOutputStep(), 2 * std::numbers::pi / 0.2 / 200);
    s.duration = 7;
    s.outputStep = 0.25;
    QCOMPARE(s.effectiveDuration(), 7.0);
    QCOMPARE(s.effectiveOutputStep(), 0.25);
}

// Every file in the preset directory (and in the source tree) loads, with a name and a description.
void TestScenario::presetsLoad()
{
    const QDir dir(QStringLiteral(HS_PRESET_DIR));
    const QStringList files = dir.entryList({"*.json"}, QDir::Files);
    QVERIFY(files.contains("default.json"));
    QVERIFY(files.contains("step-hunting.json"));
    for (const QString& file : files) {
        const ScenarioResult r = loadScenarioFile(dir.filePath(file).toStdString());
        QVERIFY2(r.error.empty(), r.error.c_str());
        QVERIFY(!r.scenario.name.empty());
        QVERIFY(!r.scenario.description.empty());
        QVERIFY(r.scenario.effectiveDuration() > 0);
    }

    // default: the stick-slip regime of docs/model.md section 6.7, 10 input periods.
    const ScenarioResult def = loadPreset(HS_PRESET_DIR, "default");
    QVERIFY2(def.error.empty(), def.error.c_str());
    const Parameters& p = def.scenario.parameters;
    QCOMPARE(p.input, InputKind::Sine);
    QCOMPARE(p.amplitude, 1.0);
    QCOMPARE(p.omega, 0.2);
    QCOMPARE(p.mass, 0.5);
    QCOMPARE(p.coulomb, 0.18);
    QCOMPARE(p.stiction, 0.18);
    QCOMPARE(p.k1, 95.3);
    QCOMPARE(p.k2, 200.0);
    QCOMPARE(p.viscous + p.spring + p.underlap + p.leak_internal + p.leak_external, 0.0);
    QCOMPARE(def.scenario.effectiveDuration(), 10 * 2 * std::numbers::pi / 0.2);

    const ScenarioResult step = loadPreset(HS_PRESET_DIR, "step-hunting");
    QVERIFY2(step.error.empty(), step.error.c_str());
    QCOMPARE(step.scenario.parameters.input, InputKind::Step);
    QCOMPARE(step.scenario.parameters.step, 20.0);
    QCOMPARE(step.scenario.parameters.feedback_gain, 1.0);
}

void TestScenario::presetLookup()
{
    const auto presets = listPresets(HS_PRESET_DIR);
    QVERIFY(presets.size() >= 2);
    for (std::size_t i = 1; i < presets.size(); ++i)
        QVERIFY(presets[i - 1].name < presets[i].name);
    for (const auto& info : presets)
        QVERIFY2(info.title != "(invalid)", info.description.c_str());

    const ScenarioResult missing = loadPreset(HS_PRESET_DIR, "no-such-preset");
    QVERIFY(contains(missing.error, "no-such-preset"));
    QVERIFY(contains(missing.error, "default"));
    QVERIFY(!loadPreset(HS_PRESET_DIR, "../presets/default").error.empty());

    const ScenarioResult noFile = loadScenarioFile("/nonexistent/x.json");
    QVERIFY(contains(noFile.error, "/nonexistent/x.json"));

    // The environment variable overrides the directory next to the executable.
    qputenv("HYDROSERVO_PRESET_DIR", "/some/where");
    QCOMPARE(presetDirectory("/opt/hs/bin"), std::filesystem::path("/some/where"));
    qunsetenv("HYDROSERVO_PRESET_DIR");
    QCOMPARE(presetDirectory("/opt/hs/bin"), std::filesystem::path("/opt/hs/share/hydroservo/presets"));

    // A broken file in a directory is listed as invalid, with its error.
    QTemporaryDir tmp;
    std::ofstream(tmp.filePath("broken.json").toStdString()) << "{";
    const auto listed = listPresets(tmp.path().toStdString());
    QCOMPARE(listed.size(), std::size_t(1));
    QCOMPARE(listed[0].title, std::string("(invalid)"));
}

QTEST_GUILESS_MAIN(TestScenario)
#include "tst_scenario.moc"
