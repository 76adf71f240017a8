// pbi-glove with a simulated user following a script publishes
// pbi/glove, pbi-gesture in another process spots the scripted gestures and publishes them
// with their parameters on pbi/gesture (read here from its --echo lines).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "service_command.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

const std::string kModels = ServiceRig::deploy("models/gesture.hmm");

const json* param(const json& e, const std::string& name)
{
    for (const json& p : e["parameters"])
        if (p["name"] == name) return &p;
    return nullptr;
}

double distance(const json& point, double x, double y)
{
    return std::hypot(point["x"].get<double>() - x, point["y"].get<double>() - y);
}

TEST(GestureProcesses, ScriptedGesturesArriveWithTheirParameters)
{
    ServiceRig rig("gesture-processes");
    Process& gesture = rig.start("pbi-gesture", {"--models", kModels, "--echo", "--log-level", "warn"});
    ASSERT_TRUE(gesture.wait_for_line("ready", 30s));
    Process& glove = rig.start("pbi-glove", {"--once", "--wait-readers", "1", "--log-level", "warn",
                                             "--step", "pause 0.5", "--step", "right PTI at 2.0 1.5 hold 1.0", "--step", "pause 1.0",
                                             "--step", "both PTI at 1.0 0.5 and 3.0 2.0 hold 1.0", "--step", "pause 1.0",
                                             "--step", "right TNO cycles 2", "--step", "pause 1.0",
                                             "--step", "right WVF cycles 1", "--step", "pause 1.0"});
    std::vector<json> events;
    while (events.size() < 5) {
        auto line = gesture.read_line(30s);
        ASSERT_TRUE(line) << "after " << events.size() << " events";
        events.push_back(json::parse(*line));
    }
    EXPECT_EQ(glove.wait(30s), 0);
    std::vector<std::string> symbols;
    for (const json& e : events) symbols.push_back(e["symbol"]);
    ASSERT_EQ(symbols, (std::vector<std::string>{"PTI", "PT2", "TNO", "TNO", "WVF"}));

    // Pointing at (2.0, 1.5) with the right hand.
    EXPECT_EQ(events[0]["hand"], "HAND_RIGHT");
    EXPECT_EQ(events[0]["user_id"], "sim-user");
    const json* target = param(events[0], "target");
    ASSERT_NE(target, nullptr);
    EXPECT_EQ((*target)["kind"], "PARAMETER_POINT");
    EXPECT_LT(distance((*target)["points"][0], 2.0, 1.5), 0.25) << target->dump();
    EXPECT_LT(events[0]["start_time"].get<long long>(), events[0]["end_time"].get<long long>());
    // Both hands: the corners of an area, left hand's first.
    EXPECT_EQ(events[1]["hand"], "HAND_BOTH");
    const json* corners = param(events[1], "corners");
    ASSERT_NE(corners, nullptr);
    EXPECT_LT(distance((*corners)["points"][0], 1.0, 0.5), 0.25) << corners->dump();
    EXPECT_LT(distance((*corners)["points"][1], 3.0, 2.0), 0.35) << corners->dump();
    // Turning clockwise, twice.
    for (int i : {2, 3}) {
        EXPECT_EQ((*param(events[i], "direction"))["word"], "clockwise");
        EXPECT_LT((*param(events[i], "rate"))["values"][0].get<double>(), 0.0);
    }
    // Waiving forward.
    EXPECT_EQ((*param(events[4], "direction"))["word"], "forward");
    EXPECT_GT((*param(events[4], "speed"))["values"][0].get<double>(), 0.0);

    // Nothing else: the last rest is garbage.
    const auto extra = gesture.read_line(1500ms);
    EXPECT_FALSE(extra) << *extra;
}

TEST(GestureProcesses, BadConfigurationIsOneLineAndExitCodeTwo)
{
    const std::vector<std::string> env{unique_partition()};
    Process glove(service_command("pbi-glove", {"--step", "right PTQ"}), env);
    EXPECT_EQ(glove.wait(20s), 2);
    Process gesture(service_command("pbi-gesture", {"--models", "/nonexistent/gesture.hmm"}), env);
    EXPECT_EQ(gesture.wait(20s), 2);
}

}  // namespace
}  // namespace pbi::testing
