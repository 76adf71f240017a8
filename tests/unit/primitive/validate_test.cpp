// primitive::check_call against a hand-written spec: each way a call can miss it, with the
// exact reason; the two omission rules (the arbiter's and an executor's) side by side.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "primitive/validate.hpp"

namespace pbi::primitive {
namespace {

msg::ParameterSpec spec(const std::string& name, msg::ParameterKind kind, const std::string& unit, double lo, double hi,
                        std::vector<std::string> words = {})
{
    msg::ParameterSpec s;
    s.name(name);
    s.kind(kind);
    s.unit(unit);
    s.min_value(lo);
    s.max_value(hi);
    s.words(std::move(words));
    return s;
}

// Goto(position: point in [-10, 10] m, speed: scalar in [0, 0.5] m/s), Vacuum(state: on|off).
std::vector<msg::PrimitiveSpec> specs()
{
    msg::PrimitiveSpec go, vac;
    go.name("Goto");
    go.parameters({spec("position", msg::PARAMETER_POINT, "m", -10, 10), spec("speed", msg::PARAMETER_SCALAR, "m/s", 0, 0.5)});
    vac.name("Vacuum");
    vac.parameters({spec("state", msg::PARAMETER_WORD, "", 0, 0, {"on", "off"})});
    return {go, vac};
}

bool speed_may_be_omitted(const std::string& p) { return p == "speed"; }

std::string why(const msg::PrimitiveCall& c, const MayOmit& may_omit = speed_may_be_omitted)
{
    return check_call(c, specs(), "mobile-vacuum", may_omit).value_or("fits");
}

TEST(CheckCall, ACallThatFitsHasNoReason)
{
    EXPECT_EQ(why(msg::primitive_call("Goto", {msg::point_parameter("position", 1, -2)})), "fits");
    EXPECT_EQ(why(msg::primitive_call("Goto", {msg::point_parameter("position", 10, -10), msg::scalar_parameter("speed", 0.5)})),
              "fits");  // the bounds are inclusive
    EXPECT_EQ(why(msg::primitive_call("Vacuum", {msg::word_parameter("state", "off")})), "fits");
}

TEST(CheckCall, EachWayToMissTheSpecIsNamedWithItsValue)
{
    using msg::point_parameter, msg::primitive_call, msg::scalar_parameter, msg::word_parameter;
    EXPECT_EQ(why(primitive_call("Fly", {})), "unknown primitive 'Fly': this robot (mobile-vacuum) runs Goto, Vacuum");
    EXPECT_EQ(why(primitive_call("Goto", {point_parameter("position", 11, 0)})),
              "Goto: parameter 'position' x = 11 m is outside [-10, 10]");
    EXPECT_EQ(why(primitive_call("Goto", {point_parameter("position", 0, -10.5)})),
              "Goto: parameter 'position' y = -10.5 m is outside [-10, 10]");
    EXPECT_EQ(why(primitive_call("Goto", {point_parameter("position", 0, 0), scalar_parameter("speed", 0.6)})),
              "Goto: parameter 'speed' = 0.6 m/s is outside [0, 0.5]");
    EXPECT_EQ(why(primitive_call("Goto", {scalar_parameter("position", 1)})),
              "Goto: parameter 'position' must be a point, got a scalar");
    EXPECT_EQ(why(primitive_call("Goto", {point_parameter("position", 0, 0), scalar_parameter("velocity", 1)})),
              "Goto: unknown parameter 'velocity'; it takes position, speed");
    EXPECT_EQ(why(primitive_call("Goto", {point_parameter("position", 0, 0), point_parameter("position", 1, 1)})),
              "Goto: parameter 'position' given twice");
    EXPECT_EQ(why(primitive_call("Vacuum", {word_parameter("state", "maybe")})),
              "Vacuum: parameter 'state' = 'maybe' is not one of 'on', 'off'");
    msg::Parameter nan_speed = scalar_parameter("speed", std::numeric_limits<double>::quiet_NaN());
    EXPECT_EQ(why(primitive_call("Goto", {point_parameter("position", 0, 0), nan_speed})),
              "Goto: parameter 'speed' = nan is not a finite number");
    msg::Parameter two = scalar_parameter("speed", 0.1);
    two.values({0.1, 0.2});
    EXPECT_EQ(why(primitive_call("Goto", {point_parameter("position", 0, 0), two})),
              "Goto: parameter 'speed' takes one value, got 2");
}

TEST(CheckCall, WhoMayOmitAParameterIsTheCallersRule)
{
    const auto only_speed = msg::primitive_call("Goto", {msg::scalar_parameter("speed", 0.2)});
    EXPECT_EQ(why(only_speed), "Goto: parameter 'position' (a point) is missing");  // an executor's rule
    EXPECT_EQ(why(only_speed, any_may_be_omitted), "fits");                        // the arbiter's
    EXPECT_EQ(why(msg::primitive_call("Goto", {msg::point_parameter("position", 0, 0)}),
                  [](const std::string&) { return false; }),
              "Goto: parameter 'speed' (a scalar) is missing");
}

}  // namespace
}  // namespace pbi::primitive
