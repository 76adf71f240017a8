// Parameter validation against advertised specs, and the executor registry.
#include <gtest/gtest.h>

#include <limits>

#include "robot/executor.hpp"
#include "test_util.hpp"

namespace pbi::robot {
namespace {

using namespace test;  // the helpers of every robot test (test_util.hpp)

std::vector<PrimitiveDef> defs()
{
    msg::PrimitiveSpec grasp;
    grasp.name("Grasp");
    grasp.parameters({parameter_spec("width", msg::PARAMETER_SCALAR, "m", 0, 0.1, "opening"),
                      parameter_spec("joints", msg::PARAMETER_VECTOR, "rad", -3, 3, "configuration")});
    msg::PrimitiveSpec go;
    go.name("Go");
    go.parameters({parameter_spec("target", msg::PARAMETER_POINT, "m", -1, 1, "where"),
                   parameter_spec("mode", msg::PARAMETER_WORD, "", 0, 0, "how", {"fast", "slow"})});
    return {{grasp, {"joints"}}, {go, {}}};
}

std::string why(const msg::PrimitiveCall& c)
{
    return validate_call(c, defs(), "test-arm").value_or("ok");
}

TEST(Validation, AcceptsWellFormedCalls)
{
    EXPECT_EQ(why(call("Grasp", {scalar("width", 0.05)})), "ok");
    msg::Parameter joints;
    joints.name("joints");
    joints.kind(msg::PARAMETER_VECTOR);
    joints.values({0.1, -0.2, 3.0});
    EXPECT_EQ(why(call("Grasp", {scalar("width", 0.1), joints})), "ok");
    EXPECT_EQ(why(call("Go", {point("target", 0.5, -1), word("mode", "slow")})), "ok");
}

TEST(Validation, RefusesWithTheReason)
{
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(why(call("Fly")), "unknown primitive 'Fly': this robot (test-arm) runs Grasp, Go");
    EXPECT_EQ(why(call("Grasp")), "Grasp: parameter 'width' (a scalar) is missing");
    EXPECT_EQ(why(call("Grasp", {scalar("width", 0.2)})), "Grasp: parameter 'width' = 0.2 m is outside [0, 0.1]");
    EXPECT_EQ(why(call("Grasp", {scalar("width", -inf)})), "Grasp: parameter 'width' = -inf is not a finite number");
    EXPECT_EQ(why(call("Grasp", {scalar("width", 0.1), scalar("width", 0.1)})), "Grasp: parameter 'width' given twice");
    EXPECT_EQ(why(call("Grasp", {scalar("force", 1)})), "Grasp: unknown parameter 'force'; it takes width, joints");
    EXPECT_EQ(why(call("Grasp", {point("width", 0, 0)})), "Grasp: parameter 'width' must be a scalar, got a point");
    msg::Parameter two = scalar("width", 0.01);
    two.values({0.01, 0.02});
    EXPECT_EQ(why(call("Grasp", {two})), "Grasp: parameter 'width' takes one value, got 2");
    msg::Parameter joints;
    joints.name("joints");
    joints.kind(msg::PARAMETER_VECTOR);
    joints.values({0.1, 4.0});
    EXPECT_EQ(why(call("Grasp", {scalar("width", 0.1), joints})), "Grasp: parameter 'joints'[1] = 4 rad is outside [-3, 3]");
    EXPECT_EQ(why(call("Go", {point("target", 0, 2), word("mode", "fast")})),
              "Go: parameter 'target' y = 2 m is outside [-1, 1]");
    msg::Parameter pz = point("target", 0, 0);
    pz.points()[0].z(std::nan(""));
    EXPECT_EQ(why(call("Go", {pz, word("mode", "fast")})), "Go: parameter 'target' z = nan is not a finite number");
    EXPECT_EQ(why(call("Go", {point("target", 0, 0), word("mode", "warp")})),
              "Go: parameter 'mode' = 'warp' is not one of 'fast', 'slow'");
    msg::Parameter none = point("target", 0, 0);
    none.points({});
    EXPECT_EQ(why(call("Go", {none, word("mode", "fast")})), "Go: parameter 'target' takes one point, got 0");
}

TEST(Registry, MakesTheMobileVacuumAndNamesUnknownKinds)
{
    const auto kinds = executor_kinds();
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), "mobile-vacuum"), kinds.end());
    app::ConfigFile none;
    const std::string unknown = executor_error("hovercraft", none, ".");
    EXPECT_NE(unknown.find("unknown executor kind \"hovercraft\"; known: "), std::string::npos) << unknown;
    const std::string no_world = executor_error("mobile-vacuum", none, ".");
    EXPECT_NE(no_world.find("world"), std::string::npos) << no_world;
}

TEST(Registry, TheShippedConfigBuildsTheSimulatedCye)
{
    const std::string dir = std::string(PBI_SOURCE_DIR) + "/deploy";
    app::ConfigFile file(dir + "/robot.yaml");
    auto ex = make_executor("mobile-vacuum", file, dir);
    ASSERT_TRUE(ex);
    EXPECT_EQ(ex->kind(), "mobile-vacuum");
    EXPECT_EQ(ex->primitives().size(), 7u);
    msg::GridMap m;
    ASSERT_TRUE(ex->fill_map(m));
    EXPECT_EQ(m.occupancy().size(), static_cast<std::size_t>(m.width()) * m.height());
}

}  // namespace
}  // namespace pbi::robot
