// Issue 14: a pick-and-place programmed and replayed on the simulated arm by speech and
// pointing, every service its own process under `pbi up` (pbi-robot with deploy/arm.yaml,
// pbi-gesture, pbi-speech with the arm's grammar, pbi-interpret with the arm's semantics,
// pbi-arbiter, pbi-user performing deploy/scenarios/arm-pick-place.yaml). Checked: the
// stored program (Goto at the cup, Grasp close, Goto at the place point, Grasp open), that
// the program ran, and that its replay put the cup down at the program's place point.
#include <unistd.h>

#include <cmath>
#include <cstdio>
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

constexpr double kCupX = 1.2, kCupY = 0.6, kPlaceX = 0.5, kPlaceY = -1.0;  // the scenario's pointing targets

struct Release {
    std::string command_id;
    double x = 0, y = 0;
};

TEST(ArmPickPlace, ProgrammedBySpeechAndPointingThenReplayed)
{
    const fs::path dir = fs::temp_directory_path() / ("pbi-arm-pick-place-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path library = dir / "programs.pb";
    std::ofstream(dir / "arm.launch") << "pbi-robot --config deploy/arm.yaml\n"
                                      << "pbi-gesture --config deploy/gesture.yaml --log-level warn\n"
                                      << "pbi-speech --config deploy/speech-arm.yaml --log-level warn\n"
                                      << "pbi-interpret --config deploy/interpret-arm.yaml --library " << library.string() << "\n"
                                      << "pbi-arbiter --config deploy/arbiter.yaml --log-level warn\n"
                                      << "pbi-user --config deploy/arm-user.yaml\n";
    const std::string part = unique_partition();
    ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);

    bus::Participant participant(bus::BusConfig::from_env("arm-pick-place-test"));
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

    Process up({"/bin/sh", "-c",
                std::string("cd ") + PBI_SOURCE_DIR + " && exec " + bin_dir() + "/pbi up " + (dir / "arm.launch").string() + " 2>&1"},
               {part});
    std::string log, steps;
    while (auto line = up.read_line(300s)) {
        log += *line + "\n";
        if (line->rfind("STEP ", 0) == 0) steps += *line + "\n";
    }
    const auto code = up.wait(30s);
    std::string grasp_log;
    {
        std::lock_guard lock(m);
        for (const auto& g : grasps) grasp_log += g + "\n";
    }
    ASSERT_EQ(code, std::optional<int>(0)) << "pbi up (pbi-user's exit ends it):\n"
                                           << steps << grasp_log << log.substr(log.size() > 6000 ? log.size() - 6000 : 0);
    ASSERT_NE(log.find("\nDONE\n"), std::string::npos) << steps;

    // The stored program: what was done while programming, with the pointed targets.
    const auto programs = store::ProgramLibrary::read(library);
    ASSERT_EQ(programs.count("one"), 1u) << "no program 'one' in " << library << "\n" << steps << grasp_log;
    const msg::Program& one = programs.at("one");
    EXPECT_EQ(one.robot_kind(), "arm");
    ASSERT_EQ(one.primitives().size(), 4u) << steps << grasp_log;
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
    fs::remove_all(dir);
}

}  // namespace
}  // namespace pbi::testing
