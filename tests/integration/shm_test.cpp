// A service that exits on SIGTERM or SIGINT leaves nothing in /dev/shm. Runs alone
// (RUN_SERIAL), since other tests' participants create segments of their own.
#include <signal.h>

#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "process.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

std::set<std::string> shm_files()
{
    std::set<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator("/dev/shm")) {
        files.insert(e.path().filename().string());
    }
    return files;
}

TEST(Shutdown, CleanExitLeavesNoSharedMemoryBehind)
{
    for (int sig : {SIGTERM, SIGINT}) {
        const auto before = shm_files();
        {
            Process a({bin_dir() + "/pbi-test-bus-peer", "idle"}, {unique_partition()});
            Process b({bin_dir() + "/pbi-test-bus-peer", "idle"}, {unique_partition()});
            ASSERT_TRUE(a.wait_for_line("ready", 20s));
            ASSERT_TRUE(b.wait_for_line("ready", 20s));
            a.signal(sig);
            b.signal(sig);
            EXPECT_EQ(a.wait(20s), 0) << "signal " << sig;
            EXPECT_EQ(b.wait(20s), 0) << "signal " << sig;
        }
        std::set<std::string> left;
        for (const auto& f : shm_files()) {
            if (!before.contains(f)) {
                left.insert(f);
            }
        }
        EXPECT_TRUE(left.empty()) << "left in /dev/shm after signal " << sig << ": " << *left.begin();
    }
}

}  // namespace
}  // namespace pbi::testing
