// pbi-foxglove, beside pbi-robot and pbi-arbiter, through Foxglove's own WebSocket client
// and decoders (js/client.js): every topic is advertised with a schema that parses, the
// decoded robot states and task statuses are the samples `pbi topic echo` prints in the
// same run, field by field; a Goto published by a client with the token moves the robot
// and one without it is refused; the derived scene puts the robot where its state says
// and the grid is the map; malformed client messages each get a status error while
// another client is served; a topic whose publisher leaves is unadvertised; a recording
// is served by `pbi replay --foxglove` with its own time.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pbi_idl/parameters.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "capability.hpp"
#include "messages.hpp"
#include "service_rig.hpp"
#include "succeeded.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kToken = "foxglove-token-0123456789";

std::string goto_json(double x, double y)
{
    return json{{"robot_id", "cye"},
                {"action", "TASK_EXECUTE"},
                {"task", "Goto"},
                {"priority", 5},
                {"postcondition", "position"},
                {"primitives",
                 {{{"primitive", "Goto"},
                   {"parameters", {{{"name", "position"}, {"kind", "PARAMETER_POINT"}, {"points", {{{"x", x}, {"y", y}, {"z", 0}}}}}}}}}}}
        .dump();
}

class Foxglove : public ::testing::Test {
protected:
    void SetUp() override
    {
        PBI_REQUIRE_CAPABILITY(fs::exists(fs::path(PBI_FOXGLOVE_JS_DIR) / "node_modules" / "@foxglove" / "ws-protocol"))
            << "no @foxglove/ws-protocol in " << PBI_FOXGLOVE_JS_DIR << ": run deploy/install-deps.sh";
        rig_.write("test.world", "room -1 -2 4 2\nbox 2.6 -1.2 3.0 -0.8\n");
        rig_.write("token", std::string(kToken) + "\n");
        const std::string robot = rig_.write("robot.yaml", "robot_id: cye\nworld: " + (rig_.dir() / "test.world").string() +
                                                               "\ntime_scale: 2\nlog_level: warn\nmap:\n  extent: [-1.5, -2.5, 4.5, 2.5]\n");
        const std::string fox = rig_.write("foxglove.yaml", "port: 0\nlog_level: warn\naccess_token_file: " +
                                                                (rig_.dir() / "token").string() + "\n");
        auto& states = rig_.log(bus::topics::kRobotState);
        rig_.log(bus::topics::kTaskRequest);
        rig_.start("pbi-robot", {"--config", robot});
        arbiter_ = &rig_.start("pbi-arbiter", {"--log-level", "warn"});
        auto& bridge = rig_.start("pbi-foxglove", {"--config", fox});
        auto line = bridge.wait_for_line("ws://", 30s);
        ASSERT_TRUE(line) << "pbi-foxglove printed no URL";
        url_ = line->substr(line->find("ws://"));
        ASSERT_TRUE(states.next(60s)) << "no RobotState from pbi-robot";
    }

    // A Goto from this test to the arbiter, so that the robot moves while the client looks.
    void drive_to(double x, double y)
    {
        auto& requests = rig_.publisher(bus::topics::kTaskRequest);
        ASSERT_TRUE(requests.wait_for_matched(1, 20s)) << "pbi-arbiter's request reader";
        EXPECT_TRUE(succeeded(requests.write(
            task_request("fox-test", "Goto").primitives({msg::primitive_call("Goto", {msg::point_parameter("position", x, y)})}))));
    }

    // Runs the client to its DONE; its lines (each echoed), FAIL lines failing the test.
    std::vector<std::string> client(const std::vector<std::string>& args, const std::string& url = "")
    {
        std::vector<std::string> argv{"/usr/bin/env", "node", std::string(PBI_FOXGLOVE_JS_DIR) + "/client.js",
                                      url.empty() ? url_ : url};
        argv.insert(argv.end(), args.begin(), args.end());
        Process node(argv, rig_.env());
        std::vector<std::string> lines;
        while (auto l = node.read_line(120s)) {
            if (!l->starts_with("MSG ")) std::cout << "client: " << *l << std::endl;
            if (l->starts_with("FAIL")) ADD_FAILURE() << *l;
            if (*l == "DONE") return lines;
            lines.push_back(*l);
        }
        ADD_FAILURE() << "the client ended without DONE (" << args.at(0) << ")";
        return lines;
    }
    static std::vector<std::string> starting(const std::vector<std::string>& lines, const std::string& prefix)
    {
        std::vector<std::string> out;
        for (const auto& l : lines) {
            if (l.starts_with(prefix)) out.push_back(l.substr(prefix.size()));
        }
        return out;
    }
    // The number after `prefix` on its line, -1 when there is none.
    static long figure(const std::vector<std::string>& lines, const std::string& prefix)
    {
        auto f = starting(lines, prefix);
        return f.empty() ? -1 : std::stol(f.front());
    }

    ServiceRig rig_{"foxglove"};
    Process* arbiter_ = nullptr;
    std::string url_;
};

// `a` (decoded by Foxglove's CDR reader) equals `b` (pbi topic echo): the same fields, the
// same numbers, an int64 that the client gives as a decimal string.
::testing::AssertionResult same(const json& a, const json& b, const std::string& path)
{
    if (a.is_string() && b.is_number_integer()) {
        if (a.get<std::string>() == std::to_string(b.get<int64_t>())) return ::testing::AssertionSuccess();
    } else if (a.is_number() && b.is_number()) {
        if (a.get<double>() == b.get<double>()) return ::testing::AssertionSuccess();
    } else if (a.is_object() && b.is_object()) {
        if (a.size() != b.size()) return ::testing::AssertionFailure() << path << ": " << a.dump() << " against " << b.dump();
        for (const auto& [k, v] : b.items()) {
            if (!a.contains(k)) return ::testing::AssertionFailure() << path << "." << k << " is missing";
            if (auto r = same(a[k], v, path + "." + k); !r) return r;
        }
        return ::testing::AssertionSuccess();
    } else if (a.is_array() && b.is_array() && a.size() == b.size()) {
        for (std::size_t i = 0; i < a.size(); ++i) {
            if (auto r = same(a[i], b[i], path + "[" + std::to_string(i) + "]"); !r) return r;
        }
        return ::testing::AssertionSuccess();
    } else if (a == b) {
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << path << ": " << a.dump() << " against " << b.dump();
}

TEST_F(Foxglove, EveryTopicIsAdvertisedWithASchemaThatParsesAndDecodesToWhatTopicEchoPrints)
{
    const std::string pbi = bin_dir() + "/pbi";
    // Robot states come at 100 Hz, statuses at about 5 Hz: enough of each (10 s, 8 s) to
    // overlap the client's 3 s however late it starts on a busy machine.
    Process echo_states({pbi, "topic", "echo", "pbi/robot/state", "-n", "1000", "--timeout", "60"}, rig_.env());
    Process echo_status({pbi, "topic", "echo", "pbi/task/status", "-n", "40", "--timeout", "60"}, rig_.env());
    drive_to(1.2, 0.6);
    const auto lines = client({"watch", "3", "pbi/robot/state", "pbi/task/status", "pbi/robot/capabilities", "pbi/robot/map",
                               "pbi/primitive/command", "/pbi/scene", "/pbi/tf", "/pbi/map"});
    const auto channels = starting(lines, "CHANNEL ");
    for (const char* c : {"pbi/robot/state cdr pbi::msg::RobotState", "pbi/task/status cdr pbi::msg::ArbitrationStatus",
                          "/pbi/scene json foxglove.SceneUpdate", "/pbi/tf json foxglove.FrameTransforms",
                          "/pbi/map json foxglove.Grid"}) {
        EXPECT_NE(std::find(channels.begin(), channels.end(), c), channels.end()) << c;
    }
    // The committed layout shows only channels the bridge offers (a plot path's topic is
    // what comes before its first '.').
    std::set<std::string> offered;
    for (const auto& c : channels) offered.insert(c.substr(0, c.find(' ')));
    std::ifstream layout_file(std::string(PBI_SOURCE_DIR) + "/deploy/foxglove/pbi-layout.json");
    const json layout = json::parse(layout_file);
    std::vector<std::string> shown;
    for (const auto& [panel, config] : layout["configById"].items()) {
        if (config.contains("topicPath")) shown.push_back(config["topicPath"]);
        if (config.contains("topicName")) {
            EXPECT_EQ(config["topicName"], "pbi/task/request");  // the Publish panel's, the client's own channel
        }
        if (config.contains("topics")) {
            for (const auto& [t, v] : config["topics"].items()) shown.push_back(t);
        }
        for (const auto& p : config.value("paths", json::array())) {
            const std::string path = p["value"];
            shown.push_back(path.substr(0, path.find('.')));
        }
    }
    EXPECT_GE(shown.size(), 5u);
    for (const auto& t : shown) EXPECT_EQ(offered.count(t), 1u) << "the layout shows '" << t << "', which is not offered";

    std::map<std::pair<std::string, std::string>, json> decoded;  // (topic, stamp) -> sample
    for (const auto& m : starting(lines, "MSG ")) {
        const auto space = m.find(' ');
        json j = json::parse(m.substr(space + 1));
        decoded[{m.substr(0, space), j["stamp"].get<std::string>()}] = j;
    }
    std::map<std::string, int> compared;
    for (auto* echo : {&echo_states, &echo_status}) {
        const std::string topic = echo == &echo_states ? "pbi/robot/state" : "pbi/task/status";
        while (auto l = echo->read_line(60s)) {
            const json b = json::parse(*l);
            const auto it = decoded.find({topic, std::to_string(b["stamp"].get<int64_t>())});
            if (it == decoded.end()) continue;
            EXPECT_TRUE(same(it->second, b, topic));
            ++compared[topic];
        }
    }
    EXPECT_GE(compared["pbi/robot/state"], 50) << "robot states decoded by both";
    EXPECT_GE(compared["pbi/task/status"], 1) << "task statuses decoded by both";
}

TEST_F(Foxglove, AGotoFromAClientWithTheTokenMovesTheRobotAndOneWithoutItIsRefused)
{
    auto& requests = rig_.log(bus::topics::kTaskRequest);
    auto& states = rig_.log(bus::topics::kRobotState);
    auto near = [](double x, double y) {
        return [=](const msg::RobotState& s) { return std::hypot(s.pose().x() - x, s.pose().y() - y) < 0.15; };
    };
    auto from_foxglove = [](const msg::TaskRequest& r) { return r.source() == "foxglove"; };
    // The first request from a client with the token: the bridge's writer reaches this log.
    EXPECT_TRUE(starting(client({"publish", kToken, goto_json(1.0, 0.5)}), "STATUS ").empty());
    auto first = requests.wait(from_foxglove, 20s);
    ASSERT_TRUE(first) << "the Goto from the client with the token never reached the bus";
    EXPECT_EQ(first->robot_id(), "cye");
    ASSERT_TRUE(states.wait(near(1.0, 0.5), 60s)) << "the robot did not drive to (1.0, 0.5)";

    const auto refused = starting(client({"publish", "-", goto_json(-0.5, 1.0)}), "STATUS ");
    ASSERT_EQ(refused.size(), 2u);
    EXPECT_EQ(refused[0], "2 advertise: 'pbi/task/request': publishing needs the access token (connect with ?token=...)");
    EXPECT_TRUE(refused[1].starts_with("2 message data: client channel ")) << refused[1];

    EXPECT_TRUE(starting(client({"publish", kToken, goto_json(0.2, -0.5)}), "STATUS ").empty());
    auto next = requests.wait(from_foxglove, 20s);
    ASSERT_TRUE(next);
    const auto& goal = next->primitives().at(0).parameters().at(0).points().at(0);
    EXPECT_DOUBLE_EQ(goal.y(), -0.5) << "the request after the refused one is the token holder's, nothing between";
    EXPECT_TRUE(states.wait(near(0.2, -0.5), 60s)) << "the robot did not drive to (0.2, -0.5)";

    const auto bad = starting(client({"publish", kToken, R"({"robot_id":"cye","primitives":"far"})"}), "STATUS ");
    ASSERT_EQ(bad.size(), 1u);
    EXPECT_TRUE(bad[0].starts_with("2 pbi/task/request: field 'primitives'")) << bad[0];
    std::string nan_goal = goto_json(1.0, 0.5);
    nan_goal.replace(nan_goal.find("\"x\":1.0"), 7, "\"x\":\"nan\"");  // json_support's spelling
    const auto nan = starting(client({"publish", kToken, nan_goal}), "STATUS ");
    ASSERT_EQ(nan.size(), 1u) << nan_goal;
    EXPECT_NE(nan[0].find("is not a finite number"), std::string::npos) << nan[0];
    EXPECT_TRUE(starting(client({"publish", kToken, goto_json(0.3, 0.3)}), "STATUS ").empty());
    auto after = requests.wait(from_foxglove, 20s);
    ASSERT_TRUE(after);
    EXPECT_DOUBLE_EQ(after->primitives().at(0).parameters().at(0).points().at(0).y(), 0.3)
        << "the request after the refused ones is the good one, nothing between";
}

TEST_F(Foxglove, TheSceneShowsTheRobotWhereItsStateSaysAndTheGridIsItsMap)
{
    drive_to(1.5, -0.5);
    const auto lines = client({"scene", "3"});
    EXPECT_GE(figure(lines, "SCENE_MATCH "), 50);
    EXPECT_GE(figure(lines, "TF_MATCH "), 50);
    EXPECT_GE(figure(lines, "GRID_MATCH "), 1);
}

TEST_F(Foxglove, MalformedClientMessagesEachGetAStatusErrorAndAnotherClientIsServed)
{
    const auto lines = client({"malformed"});
    EXPECT_EQ(starting(lines, "STATUS "),
              (std::vector<std::string>{"2 not JSON at byte 3: {not json",
                                        "2 unknown op 'fly' (this server knows subscribe, unsubscribe, advertise, unadvertise)",
                                        "2 subscribe: no channel 999999 is advertised",
                                        "2 client message data of 2 bytes: the opcode and channel id need 5"}));
    EXPECT_EQ(starting(lines, "A_SERVED").size(), 1u) << "the client that sent them is served after";
    EXPECT_GE(figure(lines, "B_AFTER "), 1) << "the other client got robot states after the errors";
}

TEST_F(Foxglove, ATopicWhosePublisherLeavesIsUnadvertised)
{
    std::vector<std::string> argv{"/usr/bin/env", "node", std::string(PBI_FOXGLOVE_JS_DIR) + "/client.js", url_, "vanish",
                                  "pbi/task/status"};
    Process node(argv, rig_.env());
    ASSERT_TRUE(node.wait_for_line("ADVERTISED", 60s)) << "pbi/task/status was never advertised";
    arbiter_->signal(SIGTERM);  // its only publisher
    EXPECT_EQ(arbiter_->wait(10s), 0);
    EXPECT_TRUE(node.wait_for_line("UNADVERTISED", 30s)) << "pbi/task/status stayed advertised after pbi-arbiter left";
}

TEST_F(Foxglove, ARecordingIsServedWithItsTimeAndTheSamplesItHolds)
{
    auto& states = rig_.log(bus::topics::kRobotState);
    drive_to(1.0, -0.5);
    const std::string pbi = bin_dir() + "/pbi", file = (rig_.dir() / "session.mcap").string();
    Process record({pbi, "record", "-o", file, "-t", "pbi/robot/state", "-t", "pbi/robot/map", "-n", "300"}, rig_.env());
    ASSERT_EQ(record.wait(60s), 0) << "pbi record";
    Process replay({pbi, "replay", file, "--foxglove", "0"}, rig_.env());
    auto line = replay.wait_for_line("ws://", 30s);
    ASSERT_TRUE(line) << "pbi replay --foxglove printed no URL";
    const std::string url = line->substr(line->find("ws://"), line->find(' ', line->find("ws://")) - line->find("ws://"));
    const auto lines = client({"replay", "5"}, url);
    EXPECT_GE(figure(lines, "TIME "), 250) << "a time message before each replayed message";
    EXPECT_EQ(figure(lines, "TIME_BACKWARDS "), 0);
    const auto replayed = starting(lines, "MSG pbi/robot/state ");
    EXPECT_GE(replayed.size(), 250u);
    int64_t last_time = 0;
    for (const auto& m : replayed) {
        const auto space = m.find(' ');
        const int64_t time = std::stoll(m.substr(0, space));
        EXPECT_GE(time, last_time) << "message times in log-time order";
        last_time = time;
        const json j = json::parse(m.substr(space + 1));
        const int64_t stamp = std::stoll(j["stamp"].get<std::string>());
        auto original = states.find([&](const msg::RobotState& s) { return s.stamp() == stamp; }, 0s);
        ASSERT_TRUE(original) << "a replayed state this test never saw: " << stamp;
        EXPECT_TRUE(same(j, json::parse(msg::to_json(*original).dump()), "replayed"));
    }
    EXPECT_EQ(replay.wait(30s), 0) << "pbi replay ends at the recording's end";
}

}  // namespace
}  // namespace pbi::testing
