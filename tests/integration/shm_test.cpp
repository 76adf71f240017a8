// A service that exits on SIGTERM or SIGINT leaves nothing in /dev/shm. Runs alone
// (RUN_SERIAL), since other tests' participants create segments of their own. With Fast
// DDS, the shared-memory segment is the large one fastdds_backend.cpp asks for, unless a
// vendor profile names its own transports.
#include <signal.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "process.hpp"
#include "temp_dir.hpp"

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

#ifdef PBI_FASTDDS
// The sizes of the Fast DDS shared-memory segments (/dev/shm/fastrtps_<id>) process `pid`
// has mapped, as the file system reports them.
std::vector<long> mapped_segment_sizes(int pid)
{
    std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
    std::set<std::string> paths;
    for (std::string line; std::getline(maps, line);) {
        const auto at = line.find("/dev/shm/fastrtps_");
        if (at != std::string::npos && line.find("_el", at) == std::string::npos && line.find("port", at) == std::string::npos) {
            paths.insert(line.substr(at));
        }
    }
    std::vector<long> sizes;
    for (const auto& p : paths) {
        struct stat st {};
        if (::stat(p.c_str(), &st) == 0) sizes.push_back(static_cast<long>(st.st_size));
    }
    return sizes;
}

TEST(SharedMemory, TheSegmentHoldsSixteenLargeStatusesAndAProfileKeepsItsOwn)
{
    constexpr long kMiB = 1 << 20;
    // A domain of its own: a peer maps the segment of every participant that sends to it,
    // discovery included, and other tests run beside this one.
    const std::string domain = "PBI_DOMAIN=211";
    {
        Process peer({bin_dir() + "/pbi-test-bus-peer", "idle"}, {unique_partition(), domain});
        ASSERT_TRUE(peer.wait_for_line("ready", 20s));
        const auto sizes = mapped_segment_sizes(peer.pid());
        ASSERT_EQ(sizes.size(), 1u) << "segments mapped by the peer";
        // 16 x 450 KB: the status listing 10,000 queued tasks (ArbiterProcess.BurstOf...).
        EXPECT_GE(sizes[0], 8 * kMiB) << "Fast DDS's built-in 512 KB segment";
    }
    TempDir dir("shm-profile");
    const std::string profile = dir.write("one-mib.xml", R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor><transport_id>shm</transport_id><type>SHM</type><segment_size>1048576</segment_size></transport_descriptor>
  </transport_descriptors>
  <participant profile_name="one_mib" is_default_profile="true">
    <rtps><userTransports><transport_id>shm</transport_id></userTransports><useBuiltinTransports>false</useBuiltinTransports></rtps>
  </participant>
</profiles>
)");
    Process peer({bin_dir() + "/pbi-test-bus-peer", "idle"}, {unique_partition(), domain, "FASTRTPS_DEFAULT_PROFILES_FILE=" + profile});
    ASSERT_TRUE(peer.wait_for_line("ready", 20s));
    const auto sizes = mapped_segment_sizes(peer.pid());
    ASSERT_EQ(sizes.size(), 1u) << "segments mapped by the peer under " << profile;
    EXPECT_GE(sizes[0], kMiB);
    EXPECT_LT(sizes[0], 2 * kMiB) << "the profile's 1 MiB segment was replaced";
}
#endif

}  // namespace
}  // namespace pbi::testing
