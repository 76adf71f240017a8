// A pick-and-place programmed and replayed on the simulated arm by speech and pointing,
// every service its own process under `pbi up` (pbi-robot with deploy/arm.yaml,
// pbi-gesture, pbi-speech with the arm's grammar, pbi-interpret with the arm's semantics,
// pbi-arbiter, pbi-user performing deploy/scenarios/arm-pick-place.yaml). Checked: the
// stored program (Goto at the cup, Grasp close, Goto at the place point, Grasp open), that
// the program ran, and that its replay put the cup down at the program's place point.
#include <cmath>
#include <cstdio>
#include <mutex>

#include <gtest/gtest.h>

#include "e2e_run.hpp"
#include "service_rig.hpp"
#include "store/library.hpp"

namespace pbi::testing {
namespace {

constexpr double kCupX = 1.2, kCupY = 0.6, kPlaceX = 0.5, kPlaceY = -1.0;  // the scenario's pointing targets

struct Release {
    std::string command_id;
    double x = 0, y = 0;
};

TEST(ArmPickPlace, ProgrammedBySpeechAndPointingThenReplayed)
{
    ServiceRig rig("arm-pick-place");
    const auto library = e2e::scenario_library(rig);
    bus::Participant& participant = rig.bus();
    std::mutex m;
    std::vector<Release> releases;
    std::vector<std::string> program_requests, grasps;
    auto primitive = participant.subscriber(bus::topics::kPrimitiveStatus, [&](const msg::PrimitiveStatus& s, const bus::SampleInfo& i) {
        if (!i.valid_data || s.robot_id() != "arm" || s.primitive() != "Grasp") return;
        std::lock_guard lock(m);
        if (s.state() != msg::PRIMITIVE_RUNNING && s.state() != msg::PRIMITIVE_ACCEPTED) {
            grasps.push_back(s.command_id() + " " + std::to_string(s.state()) + " " + s.message());
        }
        Release r{s.command_id()};
        if (s.state() == msg::PRIMITIVE_SUCCEEDED && std::sscanf(s.message().c_str(), "released cup at (%lf, %lf)", &r.x, &r.y) == 2) {
            releases.push_back(r);
        }
    });
    auto status = participant.subscriber(bus::topics::kTaskStatus, [&](const msg::ArbitrationStatus& s, const bus::SampleInfo& i) {
        if (!i.valid_data || s.robot_id() != "arm" || s.running().empty() || s.running()[0].program_name() != "one") return;
        std::lock_guard lock(m);
        if (program_requests.empty() || program_requests.back() != s.running()[0].request_id()) {
            program_requests.push_back(s.running()[0].request_id());
        }
    });

    const e2e::LaunchRun run = e2e::run_scenario(rig, {.robot = "--config deploy/arm.yaml",
                                                       .speech = "--config deploy/speech-arm.yaml --log-level warn",
                                                       .interpret = "--config deploy/interpret-arm.yaml",
                                                       .user = "--config deploy/arm-user.yaml"});
    std::string grasp_log;
    {
        std::lock_guard lock(m);
        for (const auto& g : grasps) grasp_log += g + "\n";
    }
    ASSERT_EQ(run.code, std::optional<int>(0)) << "pbi up (pbi-user's exit ends it):\n" << run.steps << grasp_log << run.tail();
    ASSERT_TRUE(run.done) << run.steps;

    // The stored program: what was done while programming, with the pointed targets.
    const auto programs = store::ProgramLibrary::read(library);
    ASSERT_EQ(programs.count("one"), 1u) << "no program 'one' in " << library << "\n" << run.steps << grasp_log;
    const msg::Program& one = programs.at("one");
    EXPECT_EQ(one.robot_kind(), "arm");
    ASSERT_EQ(one.primitives().size(), 4u) << run.steps << grasp_log;
    const char* names[] = {"Goto", "Grasp", "Goto", "Grasp"};
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(one.primitives()[k].primitive(), names[k]) << k;
    ASSERT_EQ(one.primitives()[1].parameters().size(), 1u);
    EXPECT_EQ(one.primitives()[1].parameters()[0].word(), "close");
    ASSERT_EQ(one.primitives()[3].parameters().size(), 1u);
    EXPECT_EQ(one.primitives()[3].parameters()[0].word(), "open");
    auto target = [&](std::size_t k) {
        const auto& p = one.primitives()[k].parameters().at(0).points().at(0);
        return std::pair{p.x(), p.y()};
    };
    const auto [cx, cy] = target(0);
    const auto [px, py] = target(2);
    EXPECT_LT(std::hypot(cx - kCupX, cy - kCupY), 0.25) << cx << ", " << cy;
    EXPECT_LT(std::hypot(px - kPlaceX, py - kPlaceY), 0.25) << px << ", " << py;

    // Three releases: taught at the place point, put back by hand, and the replay's last,
    // a command of the program's task, at the program's place point.
    std::lock_guard lock(m);
    ASSERT_EQ(program_requests.size(), 1u) << grasp_log;
    ASSERT_EQ(releases.size(), 3u) << grasp_log;
    const Release& last = releases.back();
    EXPECT_EQ(last.command_id.rfind(program_requests[0], 0), 0u) << last.command_id << " not of " << program_requests[0];
    EXPECT_LT(std::hypot(last.x - px, last.y - py), 0.01) << last.x << ", " << last.y;
    EXPECT_LT(std::hypot(last.x - kPlaceX, last.y - kPlaceY), 0.25) << last.x << ", " << last.y;
    EXPECT_GT(std::hypot(releases[1].x - kPlaceX, releases[1].y - kPlaceY), 1.0) << "the cup was not put back";
}

}  // namespace
}  // namespace pbi::testing
