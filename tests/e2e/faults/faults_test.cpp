// Faults (short form; `pbi bench faults` runs >= 10 trials per service): the
// services of scenario 1 under pbi up with restart lines (fault_rig.hpp). One trial per
// service, two for the arbiter: the program "one" runs, the service is SIGKILLed at a
// random moment while the robot drives, pbi up restarts it, "one" is executed again and
// completes, and the library file holds "one" exactly as saved. For arbiter kills the
// robot must stand still; when the deadman stopped it, within pbi-robot's deadman
// (deploy/robot.yaml: 1 s), its braking to rest (0.5 m/s at 1 m/s^2: 0.5 s), a control
// tick and the delivery of the state (the bound checked is loose, 2.5 s; the delays are
// printed). When the restarted arbiter's heartbeat
// came first, the robot ends the dead arbiter's primitive (a finding, fault_rig.hpp).
#include <unistd.h>

#include <cstdio>

#include <gtest/gtest.h>

#include "fault_rig.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

TEST(Faults, KilledServicesAreRestartedTheRobotStopsAndTheLibraryIsIntact)
{
    ServiceRig folder("faults");  // the partition (pbi up inherits it) and the work folder
    // UDP only (Fast DDS without shared memory): with the default transports, a pbi-arbiter
    // restarted after a SIGKILL once never published a status for the robot (it did not
    // get the robot's capabilities); `pbi-bench-faults` without --udp runs that setup.
    const std::string profile = ServiceRig::deploy("dds/fastdds-udp.xml");
    ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", profile.c_str(), 1);
    faults::FaultRig rig(PBI_SOURCE_DIR, folder.dir() / "work", 20, {"FASTRTPS_DEFAULT_PROFILES_FILE=" + profile});
    const std::string error = rig.start();
    ASSERT_EQ(error, "") << rig.log();
    std::mt19937 rng(static_cast<unsigned>(::getpid()));
    for (const std::string service : {"pbi-arbiter", "pbi-gesture", "pbi-speech", "pbi-interpret", "pbi-robot", "pbi-arbiter"}) {
        const faults::Trial t = rig.run(service, rng);
        std::printf("trial %s: killed %.2f s into the drive, stop delay %.3f s (deadman %d), recovery %.2f s (%d requests, "
                    "stop needed %d), restarted %d, completed %d, library %d %s\n",
                    service.c_str(), t.kill_after_s, t.stop_delay_s, t.deadman, t.recovery_s, t.attempts, t.needed_stop,
                    t.restarted, t.completed, t.library_intact,
                    t.error.c_str());
        std::fflush(stdout);
        EXPECT_EQ(t.error, "") << service << "\n" << rig.log();
        if (service == "pbi-robot") {
            EXPECT_FALSE(t.needed_stop) << "pbi-arbiter still ran the task whose primitive died with pbi-robot";
        }
        if (service == "pbi-arbiter") {
            EXPECT_GE(t.stop_delay_s, 0.0) << "the robot did not stop after the arbiter died";
            // The deadman's bound holds when the deadman stopped it; otherwise the restarted
            // arbiter's heartbeat came first and the robot ended the orphaned primitive.
            if (t.deadman) {
                EXPECT_LE(t.stop_delay_s, 2.5);
            }
        }
        if (!t.error.empty()) break;
    }
    const auto unexpected = rig.unexpected_deaths();
    for (const auto& d : unexpected) ADD_FAILURE() << "a death nobody injected: " << d;
    rig.stop();
}

}  // namespace
}  // namespace pbi::testing
