// Thesis scenario 1 (Figure 25) with every service in its own process, as the main job
// runs it (deploy/embedded.launch without the GUI): the person says "program one", points
// and says "go there" twice, "complete", sends the robot home and says "execute program
// one"; a box appears between the two points, the robot bumps into it, the person waves it
// back (a Move preempts the program) and when the waving stops the program resumes and
// arrives at the second point. Then the person drives the start of the program by hand,
// pbi-interpret suggests the rest and "yes" runs it. Checked: the stored program (two
// Gotos at the pointed targets), the arbiter's decisions (a preemption of the program,
// its resumption and completion; the accepted suggestion's task completed), the bump and
// where the robot ends.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>

#include <gtest/gtest.h>

#include "bus/bus.hpp"
#include "process.hpp"
#include "store/library.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr double kP1x = 1.5, kP1y = -0.5, kP2x = 3.2, kP2y = 0.2;  // deploy/scenarios/scenario1.yaml

TEST(Scenario1, TeachExecuteObstacleWaiveResumeArriveThenSuggestion)
{
    const fs::path dir = fs::temp_directory_path() / ("pbi-scenario1-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path library = dir / "programs.pb";
    std::ofstream(dir / "scenario1.launch")
        << "pbi-robot --config deploy/robot.yaml\n"
        << "pbi-gesture --config deploy/gesture.yaml --log-level warn\n"
        << "pbi-speech --config deploy/speech.yaml --log-level warn\n"
        << "pbi-interpret --config deploy/interpret.yaml --library " << library.string() << "\n"
        << "pbi-arbiter --config deploy/arbiter.yaml --log-level warn\n"
        << "pbi-user --config deploy/user.yaml\n";
    const std::string part = unique_partition();
    ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);

    bus::Participant participant(bus::BusConfig::from_env("scenario1-test"));
    std::mutex m;
    std::vector<msg::ArbitrationStatus> decisions;
    msg::RobotState last;
    int bumps = 0;
    bool touching = false;
    auto status = participant.subscriber(bus::topics::kTaskStatus, [&](const msg::ArbitrationStatus& s, const bus::SampleInfo& i) {
        std::lock_guard lock(m);
        if (i.valid_data && (decisions.empty() || decisions.back().last_outcome() != s.last_outcome() ||
                             decisions.back().last_request_id() != s.last_request_id())) {
            decisions.push_back(s);
        }
    });
    auto states = participant.subscriber(bus::topics::kRobotState, [&](const msg::RobotState& s, const bus::SampleInfo& i) {
        std::lock_guard lock(m);
        if (!i.valid_data) return;
        last = s;
        bumps += s.bumper() && !touching;
        touching = s.bumper();
    });

    Process up({"/bin/sh", "-c",
                std::string("cd ") + PBI_SOURCE_DIR + " && exec " + bin_dir() + "/pbi up " + (dir / "scenario1.launch").string() +
                    " 2>&1"},
               {part});
    std::string log, steps;
    while (auto line = up.read_line(300s)) {
        log += *line + "\n";
        if (line->rfind("STEP ", 0) == 0) steps += *line + "\n";
    }
    const auto code = up.wait(30s);
    ASSERT_EQ(code, std::optional<int>(0)) << "pbi up (pbi-user's exit ends it):\n" << steps << log.substr(log.size() > 6000 ? log.size() - 6000 : 0);
    ASSERT_NE(log.find("\nDONE\n"), std::string::npos) << steps;

    // The stored program: two Gotos at the pointed targets (the glove's pointing is
    // accurate to a few cm at 2-3 m).
    const auto programs = store::ProgramLibrary::read(library);
    ASSERT_EQ(programs.count("one"), 1u) << "no program 'one' in " << library;
    const msg::Program& one = programs.at("one");
    ASSERT_EQ(one.primitives().size(), 2u);
    const double targets[2][2] = {{kP1x, kP1y}, {kP2x, kP2y}};
    for (int k = 0; k < 2; ++k) {
        const auto& call = one.primitives()[static_cast<std::size_t>(k)];
        EXPECT_EQ(call.primitive(), "Goto");
        ASSERT_FALSE(call.parameters().empty());
        ASSERT_FALSE(call.parameters()[0].points().empty());
        const auto& p = call.parameters()[0].points()[0];
        EXPECT_LT(std::hypot(p.x() - targets[k][0], p.y() - targets[k][1]), 0.25) << "Goto " << k << " at " << p.x() << ", " << p.y();
    }

    std::lock_guard lock(m);
    // The arbiter: the program's task started, was preempted (the waive's Move, higher
    // priority), resumed and completed.
    std::string program_request, trace;
    bool preempted = false, resumed = false, completed = false, suggestion_ran = false;
    for (const auto& d : decisions) {
        trace += std::to_string(d.last_outcome()) + " " + d.last_request_id() + " " + d.last_reason() + "\n";
        if (!d.running().empty() && d.running()[0].program_name() == "one") program_request = d.running()[0].request_id();
        if (d.last_outcome() == msg::ARBITRATION_PREEMPTION && !d.suspended().empty() &&
            d.suspended()[0].program_name() == "one") {
            preempted = true;
        }
        if (d.last_outcome() == msg::ARBITRATION_COMPLETE && d.last_reason().find("'Suggestion' completed") != std::string::npos) {
            suggestion_ran = true;
        }
        if (!program_request.empty() && d.last_request_id() == program_request) {
            resumed |= d.last_outcome() == msg::ARBITRATION_RESUME;
            completed |= d.last_outcome() == msg::ARBITRATION_COMPLETE && resumed;
        }
    }
    EXPECT_TRUE(preempted) << trace;
    EXPECT_TRUE(resumed) << trace;
    EXPECT_TRUE(completed) << trace;
    EXPECT_TRUE(suggestion_ran) << "the accepted suggestion's task did not complete\n" << trace;
    EXPECT_GE(bumps, 1) << "the robot never touched the box";
    EXPECT_LT(std::hypot(last.pose().x() - kP2x, last.pose().y() - kP2y), 0.35)
        << "the robot ended at " << last.pose().x() << ", " << last.pose().y();
    fs::remove_all(dir);
}

}  // namespace
}  // namespace pbi::testing
