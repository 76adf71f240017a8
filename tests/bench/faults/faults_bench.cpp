// pbi-bench-faults [--quick] [--trials N] [--seed S] [--services a,b] [--udp]
// The services of thesis scenario 1 under pbi up with restart lines; N trials per service
// (default 10; --quick: 1, the arbiter 2), each a SIGKILL at a random moment while program
// "one" drives the robot (tests/e2e/faults/fault_rig.hpp says what a trial checks).
//   BENCH faults_arbiter_stop_delay_max N s    arbiter killed -> robot at zero velocity,
//   BENCH faults_arbiter_stop_delay_p50 N s    the trials where pbi-robot's deadman stopped it
//   BENCH faults_arbiter_orphaned_primitives N count  trials where the restarted arbiter's
//                                              heartbeat came first: the robot ended the primitive
//   BENCH faults_arbiter_orphan_stop_delay_max N s
//   BENCH faults_stop_needed N count           robot kills after which a Stop request was
//                                              needed (the arbiter awaited the dead primitive)
//   BENCH faults_recovery_max_<service> N s    kill -> the re-executed program moves the robot
//   BENCH faults_library_intact N count        trials after which the library file read
//                                              back exactly as saved (of faults_trials)
//   BENCH faults_trials N count                trials run
//   BENCH faults_failed N count                trials where something did not hold
//   BENCH faults_unexpected_deaths N count     deaths nobody injected (crashes)
// One line per trial on stderr. Exit 1 if a trial failed.
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "fault_rig.hpp"
#include "scratch.hpp"

using namespace pbi;

int main(int argc, char** argv)
{
    CLI::App app{"pbi-bench-faults: SIGKILL the services of scenario 1 at random moments under pbi up"};
    bool quick = false;
    int trials = 10;
    unsigned seed = 0;
    std::vector<std::string> services = faults::kServices;
    app.add_flag("--quick", quick, "one trial per service (two for the arbiter)");
    app.add_option("--trials", trials, "trials per service")->check(CLI::Range(1, 100));
    app.add_option("--seed", seed, "random seed (0: the pid)");
    app.add_option("--services", services, "only these services")->delimiter(',');
    bool udp = false;
    app.add_flag("--udp", udp, "every process on deploy/dds/fastdds-udp.xml (Fast DDS without shared memory)");
    CLI11_PARSE(app, argc, argv);

    const testing::Scratch scratch("bench-faults");  // the partition (pbi up inherits it) and the work folder
    std::mt19937 rng(seed ? seed : static_cast<unsigned>(::getpid()));
    std::vector<std::string> order;
    for (int i = 0; i < (quick ? 1 : trials); ++i) {
        for (const auto& s : services) order.push_back(s);
    }
    if (quick && std::find(services.begin(), services.end(), "pbi-arbiter") != services.end()) order.push_back("pbi-arbiter");
    std::shuffle(order.begin(), order.end(), rng);

    // pbi up restarts each service at most once per trial of it.
    std::vector<std::string> env;
    if (udp) {
        const std::string profile = std::string(PBI_SOURCE_DIR) + "/deploy/dds/fastdds-udp.xml";
        ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", profile.c_str(), 1);  // this process's participant too
        env.push_back("FASTRTPS_DEFAULT_PROFILES_FILE=" + profile);
    }
    faults::FaultRig rig(PBI_SOURCE_DIR, scratch.dir(), static_cast<int>(order.size()) + 1, env);
    if (const std::string error = rig.start(); !error.empty()) {
        std::fprintf(stderr, "pbi-bench-faults: %s\n%s", error.c_str(), rig.log().c_str());
        return 1;
    }
    std::vector<double> stops, orphaned;
    int needed_stop = 0;
    std::map<std::string, double> recovery;
    int failed = 0, run = 0, intact = 0;
    for (const auto& s : order) {
        const faults::Trial t = rig.run(s, rng);
        ++run;
        std::fprintf(stderr,
                     "trial %d %s: killed %.2f s into the drive, stop delay %.3f s (deadman %d), recovery %.2f s (%d requests, "
                     "stop needed %d), restarted %d, completed %d, library intact %d%s%s\n",
                     run, s.c_str(), t.kill_after_s, t.stop_delay_s, t.deadman, t.recovery_s, t.attempts, t.needed_stop, t.restarted, t.completed, t.library_intact,
                     t.error.empty() ? "" : ": ", t.error.c_str());
        if (!t.error.empty()) {
            ++failed;
            std::fprintf(stderr, "--- pbi up's log, the end:\n%s---\n", rig.log().c_str());
        }
        if (s == "pbi-arbiter") {
            if (t.stop_delay_s < 0) ++failed;
            else if (t.deadman) stops.push_back(t.stop_delay_s);
            else orphaned.push_back(t.stop_delay_s);
        }
        needed_stop += t.needed_stop ? 1 : 0;
        intact += t.library_intact ? 1 : 0;
        if (t.recovery_s >= 0) recovery[s] = std::max(recovery[s], t.recovery_s);
        if (!t.error.empty() && !t.restarted) break;  // the system is not there any more
    }
    const auto unexpected = rig.unexpected_deaths();
    for (const auto& d : unexpected) std::fprintf(stderr, "a death nobody injected: %s\n", d.c_str());
    rig.stop();
    std::sort(stops.begin(), stops.end());
    if (!stops.empty()) {
        std::printf("BENCH faults_arbiter_stop_delay_max %.3f s\n", stops.back());
        std::printf("BENCH faults_arbiter_stop_delay_p50 %.3f s\n", stops[stops.size() / 2]);
    }
    std::sort(orphaned.begin(), orphaned.end());
    std::printf("BENCH faults_arbiter_orphaned_primitives %zu count\n", orphaned.size());
    if (!orphaned.empty()) std::printf("BENCH faults_arbiter_orphan_stop_delay_max %.3f s\n", orphaned.back());
    std::printf("BENCH faults_stop_needed %d count\n", needed_stop);
    for (const auto& [s, r] : recovery) std::printf("BENCH faults_recovery_max_%s %.2f s\n", s.substr(4).c_str(), r);
    std::printf("BENCH faults_library_intact %d count\n", intact);
    std::printf("BENCH faults_trials %d count\nBENCH faults_failed %d count\nBENCH faults_unexpected_deaths %zu count\n", run,
                failed, unexpected.size());
    return failed || !unexpected.empty() ? 1 : 0;
}
