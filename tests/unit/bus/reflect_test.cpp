// The generated JSON conversion: every type round-trips, and bad input is refused with
// a message naming the field and the value.
#include <fstream>

#include <gtest/gtest.h>

#include <pbi_idl/json_support.hpp>
#include <pbi_idl/pbi_reflect.hpp>

namespace pbi::msg {
namespace {

TEST(Reflect, EveryTypeRoundTripsThroughJsonWithEveryFieldSet)
{
    int types = 0;
    for_each_type([&]<class T>(const char* name) {
        const T original = make_example<T>(7);
        EXPECT_FALSE(original == T{}) << name << ": the example must differ from the default";
        T back;
        from_json(to_json(original), back, "");
        EXPECT_EQ(back, original) << name << "\n" << to_json(original).dump();
        EXPECT_STREQ(TypeName<T>::value, name);
        ++types;
    });
    // As many as the IDL file declares, counted without the generator's parser.
    std::ifstream idl(PBI_IDL_FILE);
    int declared = 0;
    for (std::string line; std::getline(idl, line);) {
        declared += line.rfind("struct ", 0) == 0;
    }
    EXPECT_GT(declared, 20);
    EXPECT_EQ(types, declared);
}

// Fast DDS 2.9 and Cyclone DDS 0.10 agree on the wire only for @final types (RECIPES.md),
// and the Cyclone backend finds keys in key-only payloads because key fields come first.
TEST(Reflect, EveryIdlStructIsFinalWithItsKeyFieldsFirst)
{
    std::ifstream idl(PBI_IDL_FILE);
    std::string previous;
    std::string line;
    int structs = 0;
    while (std::getline(idl, line)) {
        if (line.rfind("struct ", 0) == 0) {
            ++structs;
            EXPECT_EQ(previous, "@final") << line;
            const std::string name = line.substr(7, line.find(' ', 7) - 7);
            bool seen_plain_field = false;
            while (std::getline(idl, line) && line.rfind("};", 0) != 0) {
                const auto text = line.substr(0, line.find("//"));
                if (text.find(';') == std::string::npos) {
                    continue;
                }
                if (text.find("@key") != std::string::npos) {
                    EXPECT_FALSE(seen_plain_field) << name << ": key field after another field: " << line;
                } else {
                    seen_plain_field = true;
                }
            }
        }
        EXPECT_EQ(line.find("@appendable"), std::string::npos) << line;
        EXPECT_EQ(line.find("@mutable"), std::string::npos) << line;
        if (line.find_first_not_of(" ") != std::string::npos) {
            previous = line;
        }
    }
    EXPECT_GT(structs, 20);
}

TEST(Reflect, JsonUsesFieldNamesAndEnumNames)
{
    RobotState s;
    s.robot_id("cye");
    s.pose().x(1.5);
    const auto j = to_json(s);
    EXPECT_EQ(j["robot_id"], "cye");
    EXPECT_EQ(j["pose"]["x"], 1.5);
    GloveSample g;
    g.hand(HAND_RIGHT);
    EXPECT_EQ(to_json(g)["hand"], "HAND_RIGHT");
    EXPECT_EQ(to_json(g)["joint_angles"].size(), 22u);
}

TEST(Reflect, NonFiniteNumbersSurviveTheRoundTrip)
{
    RobotState s;
    s.pose().x(std::numeric_limits<double>::quiet_NaN());
    s.pose().y(-std::numeric_limits<double>::infinity());
    RobotState back;
    from_json(to_json(s), back, "");
    EXPECT_TRUE(std::isnan(back.pose().x()));
    EXPECT_EQ(back.pose().y(), -std::numeric_limits<double>::infinity());
}

std::string error_of(const char* json)
{
    PrimitiveCommand c;
    try {
        from_json(nlohmann::ordered_json::parse(json), c, "");
    } catch (const json_support::FieldError& e) {
        return e.what();
    }
    return "no error";
}

TEST(Reflect, BadFieldsAreNamedWithTheirValue)
{
    EXPECT_EQ(error_of(R"({"robot":"x"})"),
              "unknown field 'robot' (PrimitiveCommand has: robot_id, command_id, request_id, stamp, call)");
    EXPECT_EQ(error_of(R"({"robot_id":3})"), "field 'robot_id': expected a string, got 3");
    EXPECT_EQ(error_of(R"({"stamp":1.5})"), "field 'stamp': expected an integer, got 1.5");
    EXPECT_EQ(error_of(R"({"call":{"parameters":[{"kind":"PARAMETER_FOO"}]}})"),
              "field 'call.parameters[0].kind': unknown value \"PARAMETER_FOO\" (expected one of "
              "PARAMETER_SCALAR, PARAMETER_VECTOR, PARAMETER_POINT, PARAMETER_POINTS, PARAMETER_WORD)");
    EXPECT_EQ(error_of(R"({"call":{"parameters":[{"values":[1,"a"]}]}})"),
              "field 'call.parameters[0].values[1]': expected a number, got \"a\"");
    EXPECT_EQ(error_of(R"([1])"), "field '<sample>': expected an object (PrimitiveCommand), got [1]");
}

TEST(Reflect, IntegersOutOfRangeAndWrongArraySizesAreRefused)
{
    GloveSample g;
    EXPECT_THROW(from_json(nlohmann::ordered_json::parse(R"({"seq":-1})"), g, ""), json_support::FieldError);
    EXPECT_THROW(from_json(nlohmann::ordered_json::parse(R"({"seq":4294967296})"), g, ""), json_support::FieldError);
    EXPECT_NO_THROW(from_json(nlohmann::ordered_json::parse(R"({"seq":4294967295})"), g, ""));
    EXPECT_EQ(g.seq(), 4294967295u);
    try {
        from_json(nlohmann::ordered_json::parse(R"({"joint_angles":[1,2]})"), g, "");
        FAIL();
    } catch (const json_support::FieldError& e) {
        EXPECT_STREQ(e.what(), "field 'joint_angles': expected an array of 22 values, got [1,2]");
    }
}

TEST(Reflect, MissingFieldsKeepTheirDefaults)
{
    TaskRequest t;
    from_json(nlohmann::ordered_json::parse(R"({"robot_id":"cye","priority":5})"), t, "");
    EXPECT_EQ(t.robot_id(), "cye");
    EXPECT_EQ(t.priority(), 5);
    EXPECT_EQ(t.action(), TASK_EXECUTE);
    EXPECT_TRUE(t.primitives().empty());
}

}  // namespace
}  // namespace pbi::msg
