// The bus between separate processes, one test per QoS intent, and the `pbi topic` verbs.
#include <signal.h>

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "process.hpp"
#include "service_command.hpp"
#include "temp_dir.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

class BusProcesses : public ::testing::Test {
protected:
    static std::vector<std::string> peer(const std::vector<std::string>& args)
    {
        return service_command("pbi-test-bus-peer", args);
    }
    static std::vector<std::string> pbi(const std::vector<std::string>& args) { return service_command("pbi", args); }
    const std::vector<std::string> env_{unique_partition()};
};

TEST_F(BusProcesses, LateJoinerGetsTheNewestStatePerRobot)
{
    Process writer(peer({"state-writer"}), env_);
    ASSERT_TRUE(writer.wait_for_line("written", 20s));
    Process reader(peer({"state-reader"}), env_);
    int newest = 0;
    for (int i = 0; i < 2; ++i) {
        auto line = reader.wait_for_line("state", 20s);
        ASSERT_TRUE(line);
        newest += line->find("newest") != std::string::npos;
    }
    EXPECT_EQ(newest, 2);
    EXPECT_EQ(reader.wait(20s), 0);
    writer.signal(SIGTERM);
    EXPECT_EQ(writer.wait(20s), 0);
}

TEST_F(BusProcesses, CommandBurstOfTenThousandArrivesCompleteAndInOrder)
{
    Process reader(peer({"command-reader", "10000"}), env_);
    ASSERT_TRUE(reader.wait_for_line("ready", 20s));
    Process writer(peer({"command-writer", "10000"}), env_);
    EXPECT_EQ(reader.wait_for_line("received", 60s).value_or("timeout"), "received 10000 in order");
    EXPECT_EQ(writer.wait(60s), 0);
    EXPECT_EQ(reader.wait(20s), 0);
}

TEST_F(BusProcesses, SensorStreamKeepsTheNewestForASlowReader)
{
    Process reader(peer({"sensor-reader"}), env_);
    Process writer(peer({"sensor-writer", "2000"}), env_);
    ASSERT_TRUE(reader.wait_for_line("ready", 20s));
    ASSERT_TRUE(writer.wait_for_line("done", 20s));
    reader.write("go\n");
    auto line = reader.wait_for_line("kept", 20s);
    ASSERT_TRUE(line);
    unsigned kept = 0;
    unsigned last = 0;
    ASSERT_EQ(std::sscanf(line->c_str(), "kept %u last %u", &kept, &last), 2) << *line;
    EXPECT_LE(kept, 8u) << "the reader must keep only the sensor history depth";
    // The writer ends with 8 samples at 50 ms after the 2000 (bus_peer.cpp): the newest
    // kept is one of them. Best effort may drop the end of the fast stream for a starved
    // reader, so nothing is asserted about it.
    EXPECT_GT(last, 2000u) << "the newest sample kept was written before the writer's slow tail";
    EXPECT_LE(last, 2008u);
    writer.signal(SIGTERM);
    EXPECT_EQ(writer.wait(20s), 0);
}

TEST_F(BusProcesses, TopicPubInOneProcessIsSeenByTopicEchoInAnother)
{
    Process echo(pbi({"topic", "echo", "pbi/task/request", "-n", "1", "--timeout", "30"}), env_);
    Process pub(pbi({"topic", "pub", "pbi/task/request",
                     R"({"robot_id":"cye","task":"Goto","priority":5,"primitives":[{"primitive":"Goto",)"
                     R"("parameters":[{"name":"position","kind":"PARAMETER_POINT","points":[{"x":1.5,"y":-2,"z":0}]}]}]})",
                     "--wait", "20"}),
                env_);
    EXPECT_EQ(pub.wait(30s), 0);
    auto line = echo.read_line(30s);
    ASSERT_TRUE(line);
    EXPECT_NE(line->find(R"("robot_id":"cye")"), std::string::npos) << *line;
    EXPECT_NE(line->find(R"("points":[{"x":1.5,"y":-2.0,"z":0.0}])"), std::string::npos) << *line;
    EXPECT_NE(line->find(R"("stamp":17)"), std::string::npos) << "a missing stamp is stamped now: " << *line;
    EXPECT_EQ(echo.wait(10s), 0);
}

TEST_F(BusProcesses, TopicListShowsWhoPublishesWhat)
{
    Process idle(peer({"idle"}), env_);
    ASSERT_TRUE(idle.wait_for_line("ready", 20s));
    Process list(pbi({"topic", "list", "--wait", "2"}), env_);
    std::string out;
    while (auto line = list.read_line(20s)) {
        out += *line + "\n";
    }
    EXPECT_EQ(list.wait(10s), 0);
    EXPECT_NE(out.find("pbi/robot/state"), std::string::npos) << out;
    EXPECT_NE(out.find("pbi::msg::RobotState"), std::string::npos) << out;
    EXPECT_NE(out.find("pbi-test-bus-peer@"), std::string::npos) << out;
    idle.signal(SIGINT);
    EXPECT_EQ(idle.wait(20s), 0);
}

// Two peers, each with a writer and a reader of pbi/robot/state: every pair, across the two
// processes and within each, is listed as matched on both sides, and the tool exits 0.
TEST_F(BusProcesses, TopicMatchesListsEveryPairMatchedOnBothSides)
{
    Process a(peer({"idle"}), env_);
    Process b(peer({"idle"}), env_);
    ASSERT_TRUE(a.wait_for_line("ready", 20s));
    ASSERT_TRUE(b.wait_for_line("ready", 20s));
    Process matches(pbi({"topic", "matches", "--wait", "10"}), env_);
    std::vector<std::string> lines;
    while (auto line = matches.read_line(30s)) {
        lines.push_back(*line);
    }
    EXPECT_EQ(matches.wait(10s), 0);
    auto name = [](const Process& p) {
        std::string n = std::to_string(p.pid());  // appended, not "a" + b: GCC 12 warns wrongly (-Wrestrict)
        return n.insert(0, 1, ':').append(1, ' ');
    };
    int state_pairs = 0;
    for (const auto& l : lines) {
        if (l.rfind("pbi/robot/state ", 0) != 0) continue;
        ++state_pairs;
        EXPECT_TRUE(l.ends_with(" both")) << l;
    }
    EXPECT_EQ(state_pairs, 4) << "a->a, a->b, b->a, b->b";
    std::string all;
    for (const auto& l : lines) all += l + "\n";
    EXPECT_NE(all.find(name(a)), std::string::npos) << all;
    EXPECT_NE(all.find(name(b)), std::string::npos) << all;
    for (Process* p : {&a, &b}) {
        p->signal(SIGINT);
        EXPECT_EQ(p->wait(20s), 0);
    }
}

// Bad input: one line naming what is wrong, exit 2.
TEST_F(BusProcesses, TopicPubRefusesBadInputWithExitTwo)
{
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{"topic", "pub", "pbi/nope", "{}"}, "pbi topic: unknown topic 'pbi/nope' (known: pbi/glove, "},
        {{"topic", "pub", "pbi/robot/state", R"({"pose":{"x":"far"}})"},
         "pbi topic pub: pbi/robot/state (pbi::msg::RobotState): field 'pose.x': expected a number, got \"far\""},
        {{"topic", "pub", "pbi/robot/state", R"({"speed":1})"},
         "pbi topic pub: pbi/robot/state (pbi::msg::RobotState): unknown field 'speed' (RobotState has: robot_id,"},
        {{"topic", "pub", "pbi/robot/state", R"({"pose":)"}, "pbi topic pub: pbi/robot/state: fields are not JSON"},
        {{"topic", "pub", "pbi/robot/state", R"({"battery":4e544})"},
         "pbi topic pub: pbi/robot/state: fields are not JSON: [json.exception.out_of_range.406] number overflow"},
        {{"topic", "echo", "pbi/nope"}, "pbi topic: unknown topic 'pbi/nope'"},
    };
    const TempDir tmp("bus-processes");
    for (const auto& c : cases) {
        const std::string log = tmp.file("stderr.txt");
        std::vector<std::string> argv = {"/bin/sh", "-c", "\"$0\" \"$@\" 2>" + log, bin_dir() + "/pbi"};
        argv.insert(argv.end(), c.args.begin(), c.args.end());
        Process p(argv, env_);
        EXPECT_EQ(p.wait(20s), 2) << c.message;
        std::ifstream f(log);
        std::string first;
        std::getline(f, first);
        EXPECT_EQ(first.rfind(c.message, 0), 0u) << "got: " << first;
        std::string second;
        EXPECT_FALSE(std::getline(f, second)) << "one line only, got also: " << second;
    }
}

}  // namespace
}  // namespace pbi::testing
