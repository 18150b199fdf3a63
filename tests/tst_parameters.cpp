// The parameter table: the exact key list of the foundation issue, defaults inside their ranges,
// text parsing and the messages that name key, value and range, and whole-set validation.
#include "parameters.hpp"

#include <QtTest>

#include <cmath>
#include <limits>

using namespace hs;

class TestParameters : public QObject {
    Q_OBJECT
private slots:
    void keysSpelledExactly();
    void defaultsInsideRanges();
    void defaultsMatchStruct();
    void logScaleNeedsPositiveMinimum();
    void rejections_data();
    void rejections();
    void stictionBelowCoulombRefused();
    void initialPositionInsideStroke();
    void numbersRoundTrip();
    void readableNumbers();
    void choiceParameter();
    void choiceBindingGeneric();
    void lookUpByMember();
    void rangeTexts();
};

void TestParameters::keysSpelledExactly()
{
    const QStringList expected = {"mass",
                                  "viscous",
                                  "spring",
                                  "coulomb",
                                  "stiction",
                                  "friction_model",
                                  "stribeck_velocity",
                                  "stribeck_exponent",
                                  "lugre_stiffness",
                                  "lugre_damping",
                                  "seal_friction",
                                  "underlap",
                                  "flow_gain",
                                  "valve_dynamics",
                                  "valve_time_constant",
                                  "valve_frequency",
                                  "valve_damping",
                                  "k1",
                                  "k2",
                                  "stroke",
                                  "area_ratio",
                                  "volume_ratio",
                                  "leak_internal",
                                  "leak_external",
                                  "input",
                                  "amplitude",
                                  "omega",
                                  "step",
                                  "feedback_gain",
                                  "dither_amplitude",
                                  "dither_omega",
                                  "p1_initial",
                                  "p2_initial",
                                  "y_initial",
                                  "rtol",
                                  "atol"};
    QStringList keys;
    for (const auto& s : parameterTable())
        keys << QString::fromUtf8(s.key.data(), static_cast<int>(s.key.size()));
    QCOMPARE(keys, expected);
}

void TestParameters::defaultsInsideRanges()
{
    for (const auto& s : parameterTable()) {
        QVERIFY2(s.minimum <= s.defaultValue && s.defaultValue <= s.maximum, s.key.data());
        QVERIFY2(!s.description.empty() && !s.symbol.empty() && !s.group.empty(), s.key.data());
        QVERIFY2(checkRange(s, s.defaultValue).empty(), s.key.data());
    }
    QVERIFY(validate(Parameters{}).empty());
}

// The struct's initialisers and the table's defaults are the same numbers: both are generated
// from the one row of HS_PARAMETERS (no hand-kept copy); this checks the generation, and that
// every member of the struct has its row under its own name.
void TestParameters::defaultsMatchStruct()
{
    const Parameters p;
    for (const auto& s : parameterTable())
        QVERIFY2(getValue(p, s) == s.defaultValue, s.key.data());
#define HS_COUNT_ROW(...) +1
    constexpr int rows = 0 HS_PARAMETERS(HS_COUNT_ROW, HS_COUNT_ROW);
#undef HS_COUNT_ROW
    QCOMPARE(static_cast<int>(parameterTable().size()), rows);
#define HS_CHECK_NUMBER(member, ...) QCOMPARE(specOf(&Parameters::member).key, std::string_view(#member));
#define HS_CHECK_CHOICE(member, ...) QVERIFY(findParameter(#member) && findParameter(#member)->isChoice());
    HS_PARAMETERS(HS_CHECK_NUMBER, HS_CHECK_CHOICE)
#undef HS_CHECK_NUMBER
#undef HS_CHECK_CHOICE
}

void TestParameters::logScaleNeedsPositiveMinimum()
{
    for (const auto& s : parameterTable())
        if (s.scale == SliderScale::Log)
            QVERIFY2(s.minimum > 0, s.key.data());
}

void TestParameters::rejections_data()
{
    QTest::addColumn<QString>("key");
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("mustContain");
    QTest::newRow("below range") << "mass"
                                 << "-1"
                                 << "mass must be in [0.01, 100]";
    QTest::newRow("above range") << "coulomb"
                                 << "2"
                                 << "coulomb must be in [0, 1]";
    QTest::newRow("not a number") << "omega"
                                  << "fast"
                                  << "omega must be a number";
    QTest::newRow("trailing junk") << "omega"
                                   << "0.2x"
                                   << "got '0.2x'";
    QTest::newRow("nan") << "k1"
                         << "nan"
                         << "finite";
    QTest::newRow("inf") << "k2"
                         << "inf"
                         << "finite";
    QTest::newRow("unknown key") << "masss"
                                 << "1"
                                 << "unknown parameter 'masss'";
    QTest::newRow("bad choice") << "input"
                                << "ramp"
                                << "one of sine|step";
}

void TestParameters::rejections()
{
    QFETCH(QString, key);
    QFETCH(QString, text);
    QFETCH(QString, mustContain);
    Parameters p;
    const Parameters before = p;
    const std::string err = setFromText(p, key.toStdString(), text.toStdString());
    QVERIFY2(QString::fromStdString(err).contains(mustContain), err.c_str());
    QVERIFY(p == before); // nothing changed
}

void TestParameters::stictionBelowCoulombRefused()
{
    Parameters p;
    p.coulomb = 0.3;
    p.stiction = 0.2;
    const auto problems = validate(p);
    QCOMPARE(problems.size(), size_t(1));
    QVERIFY(QString::fromStdString(problems[0]).contains("stiction must be >= coulomb"));
}

void TestParameters::initialPositionInsideStroke()
{
    Parameters p;
    p.y_initial = 0.9 * p.k2 + 1; // past the default stop at 0.9 K2
    const auto problems = validate(p);
    QCOMPARE(problems.size(), size_t(1));
    QVERIFY(QString::fromStdString(problems[0]).contains("y_initial"));
}

void TestParameters::numbersRoundTrip()
{
    for (double v : {0.1, 1.0 / 3.0, 95.3, 1e-10, -2.5e-300, 6.02214076e23, std::nextafter(1.0, 2.0)}) {
        const std::string t = formatNumber(v);
        QCOMPARE(std::strtod(t.c_str(), nullptr), v);
        QVERIFY(t.find(',') == std::string::npos);
    }
}

void TestParameters::readableNumbers()
{
    // Six significant digits, the C locale's '.', no negative zero: what a message shows.
    QCOMPARE(formatReadable(2904.2880645319156), std::string("2904.29"));
    QCOMPARE(formatReadable(0.18), std::string("0.18"));
    QCOMPARE(formatReadable(-0.0), std::string("0"));
    QCOMPARE(formatReadable(1.23456789e-7), std::string("1.23457e-07"));
    QCOMPARE(formatReadable(250000.0), std::string("250000"));
}

void TestParameters::choiceParameter()
{
    Parameters p;
    QVERIFY(setFromText(p, "input", "step").empty());
    QCOMPARE(p.input, InputKind::Step);
    const ParamSpec* input = findParameter("input");
    QVERIFY(input && input->isChoice());
    QCOMPARE(formatValue(p, *input), std::string("step"));
    QVERIFY(setFromText(p, "input", "sine").empty());
    QCOMPARE(p.input, InputKind::Sine);
}

// Every choice parameter through the generic binding: each index and its text both ways, a
// numeric value rounds to the nearest choice and is clamped to the list, the range is the list.
void TestParameters::choiceBindingGeneric()
{
    for (const ParamSpec& spec : parameterTable()) {
        if (!spec.isChoice()) {
            QVERIFY(spec.member && !spec.getChoice && !spec.setChoice);
            continue;
        }
        QVERIFY(!spec.member && spec.getChoice && spec.setChoice);
        QCOMPARE(spec.minimum, 0.0);
        QCOMPARE(spec.maximum, static_cast<double>(spec.choices.size() - 1));
        for (std::size_t i = 0; i < spec.choices.size(); ++i) {
            Parameters p;
            QVERIFY(setFromText(p, spec.key, spec.choices[i]).empty());
            QCOMPARE(getValue(p, spec), static_cast<double>(i));
            QCOMPARE(formatValue(p, spec), std::string(spec.choices[i]));
            const ParseResult r = parseValue(spec, spec.choices[i]);
            QVERIFY(r.error.empty());
            QCOMPARE(r.value, static_cast<double>(i));
            Parameters q;
            setValue(q, spec, static_cast<double>(i) + 0.25);
            QCOMPARE(getValue(q, spec), static_cast<double>(i));
        }
        Parameters p;
        setValue(p, spec, 1e9);
        QCOMPARE(getValue(p, spec), spec.maximum);
        setValue(p, spec, -3.0);
        QCOMPARE(getValue(p, spec), 0.0);
        QCOMPARE(setFromText(p, spec.key, "no such choice").find(rangeText(spec)) != std::string::npos, true);
    }
}

// The checked look-up: every numeric row is found from its member.
void TestParameters::lookUpByMember()
{
    for (const ParamSpec& spec : parameterTable())
        if (!spec.isChoice())
            QCOMPARE(&specOf(spec.member), &spec);
    QCOMPARE(specOf(&Parameters::omega).key, std::string_view("omega"));
}

void TestParameters::rangeTexts()
{
    const ParamSpec& mass = specOf(&Parameters::mass);
    QCOMPARE(rangeText(mass), std::string("[0.01, 100] (-)"));
    QCOMPARE(rangeText(mass, RangeForm::Listing), std::string("[0.01, 100]"));
    const ParamSpec* input = findParameter("input");
    QVERIFY(input);
    QCOMPARE(rangeText(*input), std::string("one of sine|step|measured"));
    QCOMPARE(rangeText(*input, RangeForm::Listing), std::string("sine|step|measured"));
    QCOMPARE(rangeText(0, 2.5, "input periods"), std::string("[0, 2.5] (input periods)"));
}

QTEST_APPLESS_MAIN(TestParameters)
#include "tst_parameters.moc"
