// Thesis scenario 1 across several hosts: network namespaces joined by veth links to a
// bridge (hosts.sh), one `pbi up` per host with its own launch file, DDS over UDP only
// (deploy/dds/). h1 runs the robot and the arbiter (and the test's observer, and the
// discovery server), h2 the interpretation and the recognizers, h3 the simulated person.
// Once with multicast discovery, once with a Fast DDS discovery server (skipped on
// Cyclone DDS, which has none). The checks are scenario1_test's (tests/e2e/scenario1/scenario1_checks.hpp).
#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "bus/bus.hpp"
#include "capability.hpp"
#include "process.hpp"
#include "scenario1_checks.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kScript = std::string(PBI_SOURCE_DIR) + "/tests/e2e/multihost/hosts.sh";
constexpr bool kFastDds = std::string_view(PBI_MULTIHOST_DDS) == "fastdds";

int run(const std::string& command) { return std::system(command.c_str()); }

// The namespaces of one run, removed at the end (and by hosts.sh's watcher if the test
// is killed); the calling thread joins h1 while it lives, so the test's participant is a
// process on h1.
class Hosts {
public:
    explicit Hosts(const std::string& tag) : tag_(tag)
    {
        up_ = run(kScript + " up " + tag_ + " " + std::to_string(::getpid())) == 0;
        if (!up_) return;
        home_ = ::open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
        const int h1 = ::open(("/run/netns/" + ns(1)).c_str(), O_RDONLY | O_CLOEXEC);
        joined_ = home_ >= 0 && h1 >= 0 && ::setns(h1, CLONE_NEWNET) == 0;
        if (h1 >= 0) ::close(h1);
    }
    ~Hosts()
    {
        if (home_ >= 0) {
            if (joined_) ::setns(home_, CLONE_NEWNET);
            ::close(home_);
        }
        run(kScript + " down " + tag_);
    }
    Hosts(const Hosts&) = delete;
    Hosts& operator=(const Hosts&) = delete;

    bool ok() const { return up_ && joined_; }
    // Bytes host n has sent onto the LAN (received by its port on the bridge).
    long long sent(int n) const
    {
        const std::string cmd = "ip netns exec pbi-" + tag_ + "-lan cat /sys/class/net/h" + std::to_string(n) +
                                "/statistics/rx_bytes";
        FILE* p = ::popen(cmd.c_str(), "r");
        long long bytes = -1;
        if (p != nullptr) {
            if (std::fscanf(p, "%lld", &bytes) != 1) bytes = -1;
            ::pclose(p);
        }
        return bytes;
    }
    std::string ns(int n) const { return "pbi-" + tag_ + "-h" + std::to_string(n); }

private:
    std::string tag_;
    bool up_ = false;
    bool joined_ = false;
    int home_ = -1;
};

std::string tail(const fs::path& file, std::size_t n = 4000)
{
    std::ifstream in(file);
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return file.filename().string() + ":\n" + s.substr(s.size() > n ? s.size() - n : 0);
}

enum class Discovery { kMulticast, kServer };

void run_scenario1(Discovery discovery)
{
    PBI_REQUIRE_CAPABILITY(run(kScript + " check >/dev/null 2>&1") == 0)
        << "network namespaces cannot be created here (needs root / CAP_NET_ADMIN): " << kScript << " check";
    const std::string variant = discovery == Discovery::kServer ? "ds" : "mc";
    const std::string tag = variant + std::to_string(::getpid());
    const fs::path dir = fs::temp_directory_path() / ("pbi-multihost-" + tag);
    fs::create_directories(dir);
    const fs::path library = dir / "programs.pb";
    std::ofstream(dir / "h1.launch") << "pbi-robot --config deploy/robot.yaml --log-level warn\n"
                                     << "pbi-arbiter --config deploy/arbiter.yaml --log-level warn\n";
    std::ofstream(dir / "h2.launch") << "pbi-gesture --config deploy/gesture.yaml --log-level warn\n"
                                     << "pbi-speech --config deploy/speech.yaml --log-level warn\n"
                                     << "pbi-interpret --config deploy/interpret.yaml --library " << library.string() << "\n";
    std::ofstream(dir / "h3.launch") << "pbi-user --config deploy/user.yaml\n";

    // The DDS configuration every process on every host uses (the environment is inherited).
    const std::string deploy = std::string(PBI_SOURCE_DIR) + "/deploy/dds/";
    if (kFastDds) {
        ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE",
                 (deploy + (discovery == Discovery::kServer ? "fastdds-discovery-client.xml" : "fastdds-udp.xml")).c_str(), 1);
    } else {
        ::setenv("CYCLONEDDS_URI", ("file://" + deploy + "cyclonedds.xml").c_str(), 1);
    }
    const std::string part = unique_partition();
    ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);

    Hosts hosts(tag);
    ASSERT_TRUE(hosts.ok()) << kScript << " up " << tag << " failed, or joining " << hosts.ns(1) << " did";

    auto up = [&](int n, bool to_file) {
        std::string host = "h";
        host += std::to_string(n);
        const std::string launch = (dir / (host + ".launch")).string();
        std::string out = " 2>&1";
        if (to_file) out = " > " + (dir / (host + ".log")).string() + out;
        return std::make_unique<Process>(std::vector<std::string>{
            "/bin/sh", "-c",
            std::string("cd ") + PBI_SOURCE_DIR + " && exec ip netns exec " + hosts.ns(n) + " " + bin_dir() + "/pbi up " +
                launch + out});
    };

    bus::Participant participant(bus::BusConfig::from_env("multihost-test"));
    scenario1::Observer observer(participant);
    auto h1 = up(1, true);
    std::optional<Process> server;
    if (discovery == Discovery::kServer) {
        // The clients find each other through the server only: without it the robot on h1
        // stays unseen by the test's participant on the same host.
        std::this_thread::sleep_for(4s);
        ASSERT_FALSE(observer.robot_seen()) << "discovered without the discovery server: "
                                            << "deploy/dds/fastdds-discovery-client.xml did not take effect";
        server.emplace(std::vector<std::string>{"/bin/sh", "-c",
                                                "exec ip netns exec " + hosts.ns(1) +
                                                    " fast-discovery-server -i 0 -l 10.77.0.1 -p 11811 > " +
                                                    (dir / "server.log").string() + " 2>&1"});
    }
    auto h2 = up(2, true);
    auto h3 = up(3, false);

    std::string log, steps;
    while (auto line = h3->read_line(300s)) {
        log += *line + "\n";
        if (line->rfind("STEP ", 0) == 0) steps += *line + "\n";
    }
    const auto code = h3->wait(30s);
    const long long person_sent = hosts.sent(3);
    h1->signal(SIGINT);
    h2->signal(SIGINT);
    EXPECT_TRUE(h1->wait(20s).has_value()) << "pbi up on h1 did not stop on SIGINT";
    EXPECT_TRUE(h2->wait(20s).has_value()) << "pbi up on h2 did not stop on SIGINT";
    if (server) server->signal(SIGINT);
    const std::string others = tail(dir / "h1.log") + tail(dir / "h2.log") +
                               (server ? tail(dir / "server.log", 1000) : std::string());
    ASSERT_EQ(code, std::optional<int>(0)) << "pbi up on h3 (pbi-user's exit ends it):\n"
                                           << steps << log.substr(log.size() > 4000 ? log.size() - 4000 : 0) << others;
    ASSERT_NE(steps.find("STEP 22 pause 2.0"), std::string::npos) << steps;
    ASSERT_TRUE(observer.robot_seen()) << "the test on h1 never saw the robot";
    observer.expect_scenario1(library);
    // The person's microphone alone is 16 kHz x 2 bytes for the whole run (about a minute),
    // all of it over the veth link, none through shared memory.
    EXPECT_GT(person_sent, 1'000'000) << "bytes h3 sent onto the LAN";
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

TEST(Multihost, Scenario1MulticastDiscovery) { run_scenario1(Discovery::kMulticast); }

// A discovery server is a Fast DDS feature: built on Fast DDS only (multicast discovery is
// tested on both vendors above).
#ifdef PBI_MULTIHOST_DISCOVERY_SERVER
TEST(Multihost, Scenario1DiscoveryServer) { run_scenario1(Discovery::kServer); }
#endif

}  // namespace
}  // namespace pbi::testing
