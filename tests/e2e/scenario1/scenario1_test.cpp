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
#include <gtest/gtest.h>

#include "e2e_run.hpp"
#include "scenario1_checks.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

TEST(Scenario1, TeachExecuteObstacleWaiveResumeArriveThenSuggestion)
{
    ServiceRig rig("scenario1");
    scenario1::Observer observer(rig.bus());
    e2e::DecisionObserver decisions(rig.bus());  // a failure names why each task started, ended or was refused

    e2e::Scenario scenario;
    scenario.arbiter = "--config deploy/arbiter.yaml";  // info: its exit line shows it was alive to the end
    const e2e::LaunchRun run = e2e::run_scenario(rig, scenario);
    ASSERT_EQ(run.code, std::optional<int>(0)) << "pbi up (pbi-user's exit ends it):\n" << run.steps << run.tail()
                                               << "\nthe arbiter's decisions as the test saw them:\n"
                                               << decisions.report("cye");
    ASSERT_TRUE(run.done) << run.steps;

    observer.expect_scenario1(e2e::scenario_library(rig));
}

}  // namespace
}  // namespace pbi::testing
