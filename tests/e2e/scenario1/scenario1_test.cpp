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

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "process.hpp"
#include "scenario1_checks.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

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
    scenario1::Observer observer(participant);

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

    observer.expect_scenario1(library);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace pbi::testing
