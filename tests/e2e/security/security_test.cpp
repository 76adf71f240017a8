// The secure deployment profile (deploy/dds/secure/) keeps strangers
// out. A lab PKI is made in a temporary directory by make-lab-pki.sh; pbi-robot and
// pbi-arbiter run with their own certificates and permissions; `pbi topic` processes are
// the other participants: the operator (cli identity: reads everything), a person's
// interpretation (interpret identity: may write task requests), a participant without a
// certificate (UDP profile, no security), and ones with a valid certificate whose
// permissions lack the topic (intruder: only pbi/robot/capabilities and pbi/sim/obstacle;
// display: task requests but no primitive commands). What moves the robot is seen in its
// pose, read by the operator. The wire test captures UDP between two network namespaces
// with tcpdump (root only) and looks for the robot id, a string in every RobotState
// sample, and the type name, which endpoint discovery carries.
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <thread>

#include <gtest/gtest.h>

#include "capability.hpp"
#include "process.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kSource = PBI_SOURCE_DIR;

std::string goto_call(double x, double y)
{
    return R"({"primitive":"Goto","parameters":[{"name":"position","kind":"PARAMETER_POINT","points":[{"x":)" +
           std::to_string(x) + R"(,"y":)" + std::to_string(y) + R"(,"z":0}]}]})";
}

class Security : public ::testing::Test {
protected:
    void SetUp() override
    {
        const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        dir_ = fs::temp_directory_path() / ("pbi-security-" + std::to_string(::getpid()) + "-" + name);
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        robot_id_ = "zebra" + std::to_string(::getpid()) + "q";
        // The Fast DDS profiles discover by unicast: this machine and the wire test's hosts
        // (tests/e2e/multihost/hosts.sh gives host N the address 10.77.0.N).
        Process pki({"/bin/sh", kSource + "/deploy/dds/secure/make-lab-pki.sh", (dir_ / "pki").string()},
                    {"PBI_SECURE_PEERS=127.0.0.1 10.77.0.1 10.77.0.2"});
        while (pki.read_line(60s)) {
        }
        ASSERT_EQ(pki.wait(60s), std::optional<int>(0)) << "make-lab-pki.sh failed";
        std::ofstream(dir_ / "test.world") << "room -0.6 -2.5 6.4 2.5\n";
        std::ofstream(dir_ / "cyclone-plain.xml")
            << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><Discovery>"
               "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>"
               "</Discovery></Domain></CycloneDDS>\n";
        std::ofstream(dir_ / "robot.yaml") << "world: test.world\ntime_scale: 2\ndeadman_timeout: 1.0\nmap_period: 1\n"
                                              "log_level: warn\nmap:\n  extent: [-1, -3, 7, 3]\n";
        partition_ = unique_partition();
    }
    void TearDown() override
    {
        arbiter_.reset();
        robot_.reset();
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    // The environment of a participant with identity `id` (make-lab-pki.sh's profiles).
    std::vector<std::string> secure(const std::string& id) const
    {
        const fs::path pki = dir_ / "pki";
        return {partition_, "FASTRTPS_DEFAULT_PROFILES_FILE=" + (pki / "fastdds" / (id + ".xml")).string(),
                "CYCLONEDDS_URI=file://" + (pki / "cyclone" / (id + ".xml")).string()};
    }
    // No certificate: the vendor over UDP only, no security (fixed RTPS ports, as the
    // secure profiles).
    std::vector<std::string> plain() const
    {
        return {partition_, "FASTRTPS_DEFAULT_PROFILES_FILE=" + kSource + "/deploy/dds/fastdds-udp.xml",
                "CYCLONEDDS_URI=file://" + (dir_ / "cyclone-plain.xml").string()};
    }

    void start_robot(std::vector<std::string> env)
    {
        robot_ = std::make_unique<Process>(std::vector<std::string>{bin_dir() + "/pbi-robot", "--config",
                                                                    (dir_ / "robot.yaml").string(), "--robot-id", robot_id_},
                                           std::move(env));
    }
    void start_arbiter(std::vector<std::string> env)
    {
        arbiter_ = std::make_unique<Process>(
            std::vector<std::string>{bin_dir() + "/pbi-arbiter", "--config", kSource + "/deploy/arbiter.yaml", "--log-level", "warn"},
            std::move(env));
    }

    // `pbi topic echo TOPIC -n count` as `env`: its lines and exit code.
    std::pair<std::vector<std::string>, std::optional<int>> echo(const std::string& topic, int count, double timeout_s,
                                                                 std::vector<std::string> env)
    {
        return echo_argv(echo_command(topic, count, timeout_s), timeout_s, std::move(env));
    }
    static std::vector<std::string> echo_command(const std::string& topic, int count, double timeout_s)
    {
        return {bin_dir() + "/pbi", "topic", "echo", topic, "-n", std::to_string(count), "--timeout", std::to_string(timeout_s)};
    }
    std::pair<std::vector<std::string>, std::optional<int>> echo_argv(std::vector<std::string> argv, double timeout_s,
                                                                      std::vector<std::string> env)
    {
        Process p(std::move(argv), std::move(env));
        std::vector<std::string> lines;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(timeout_s * 1000) + 15000);
        while (std::chrono::steady_clock::now() < deadline) {
            auto l = p.read_line(1s);
            if (!l) {
                if (p.wait(0ms)) break;
                continue;
            }
            if (!l->empty() && l->front() == '{') lines.push_back(*l);  // the samples, not the vendor's log
        }
        return {lines, p.wait(20s)};
    }
    // `pbi topic pub TOPIC JSON` as `env`: its exit code.
    std::optional<int> pub(const std::string& topic, const std::string& json, std::vector<std::string> env,
                           std::vector<std::string> extra = {})
    {
        std::vector<std::string> argv{bin_dir() + "/pbi", "topic", "pub", topic, json};
        argv.insert(argv.end(), extra.begin(), extra.end());
        Process p(std::move(argv), std::move(env));
        while (p.read_line(60s)) {
        }
        return p.wait(30s);
    }
    // The robot's x as the operator sees it, from the newest of a few RobotState samples.
    std::optional<double> robot_x()
    {
        auto [lines, code] = echo("pbi/robot/state", 3, 30, secure("cli"));
        static const std::regex x(R"re("pose":\{"x":([-+0-9.eE]+))re");
        std::optional<double> found;
        for (const auto& l : lines) {
            std::smatch m;
            if (l.find(robot_id_) != std::string::npos && std::regex_search(l, m, x)) found = std::stod(m[1]);
        }
        return found;
    }
    // The arbiter publishes a status for every robot whose capabilities it read.
    bool arbiter_knows_robot()
    {
        for (int i = 0; i < 6; ++i) {
            auto [lines, code] = echo("pbi/task/status", 1, 10, secure("cli"));
            if (!lines.empty() && lines.front().find(robot_id_) != std::string::npos) return true;
        }
        return false;
    }
    std::string task_request(const std::string& id, double x, double y) const
    {
        return R"({"robot_id":")" + robot_id_ + R"(","request_id":")" + id +
               R"(","action":"TASK_EXECUTE","task":"Goto","priority":5,"primitives":[)" + goto_call(x, y) +
               R"(],"postcondition":"position","source":"security-test"})";
    }
    std::string primitive_command(const std::string& id, double x, double y) const
    {
        return R"({"robot_id":")" + robot_id_ + R"(","command_id":")" + id + R"(","request_id":"intruder","call":)" +
               goto_call(x, y) + "}";
    }

    fs::path dir_;
    std::string robot_id_;
    std::string partition_;
    std::unique_ptr<Process> robot_;
    std::unique_ptr<Process> arbiter_;
};

TEST_F(Security, SecureRobotAndArbiterRunAGotoFromAnAuthorisedRequester)
{
    start_robot(secure("robot"));
    start_arbiter(secure("arbiter"));
    const auto x0 = robot_x();
    ASSERT_TRUE(x0) << "the operator (cli certificate) sees no RobotState of the secure robot";
    EXPECT_NEAR(*x0, 0.0, 0.05);
    ASSERT_TRUE(arbiter_knows_robot()) << "the secure arbiter publishes no status for the robot (no capabilities?)";
    // The interpretation's identity may write task requests; wait for the arbiter's reader.
    ASSERT_EQ(pub("pbi/task/request", task_request("secure-1", 1.5, 0.0), secure("interpret"), {"--wait", "30"}),
              std::optional<int>(0));
    std::optional<double> x;
    for (int i = 0; i < 20 && !(x && *x > 1.0); ++i) {
        x = robot_x();
    }
    ASSERT_TRUE(x);
    EXPECT_GT(*x, 1.0) << "the Goto to x = 1.5 did not move the secure robot";
}

TEST_F(Security, WithoutACertificateNothingIsSeenAndNothingMoves)
{
    start_robot(secure("robot"));
    start_arbiter(secure("arbiter"));
    ASSERT_TRUE(robot_x()) << "the secure robot is not running";
    // A stranger on the same domain and partition, without security.
    auto [lines, code] = echo("pbi/robot/state", 1, 8, plain());
    EXPECT_TRUE(lines.empty()) << "a participant without a certificate read: " << lines.front();
    EXPECT_NE(code, std::optional<int>(0));
    pub("pbi/primitive/command", primitive_command("stranger-1", 1.5, 0.0), plain(), {"-n", "20", "--rate", "10", "--wait", "4"});
    pub("pbi/task/request", task_request("stranger-2", 1.5, 0.0), plain(), {"-n", "20", "--rate", "10", "--wait", "4"});
    const auto x = robot_x();
    ASSERT_TRUE(x);
    EXPECT_NEAR(*x, 0.0, 0.05) << "a participant without a certificate moved the robot";
}

TEST_F(Security, ACertificateWithoutThePermissionCannotCommandOrRead)
{
    start_robot(secure("robot"));
    start_arbiter(secure("arbiter"));
    ASSERT_TRUE(robot_x()) << "the secure robot is not running";
    // The intruder's certificate is valid: it reads what its permissions allow.
    auto [caps, caps_code] = echo("pbi/robot/capabilities", 1, 30, secure("intruder"));
    ASSERT_EQ(caps_code, std::optional<int>(0)) << "the intruder's valid certificate was not accepted at all";
    ASSERT_FALSE(caps.empty());
    EXPECT_NE(caps.front().find(robot_id_), std::string::npos) << caps.front();
    // But not the robot's state, primitive commands or task requests: refused where they are made.
    auto [states, states_code] = echo("pbi/robot/state", 1, 8, secure("intruder"));
    EXPECT_TRUE(states.empty()) << states.front();
    EXPECT_NE(states_code, std::optional<int>(0));
    EXPECT_NE(pub("pbi/primitive/command", primitive_command("intruder-1", 1.5, 0.0), secure("intruder"),
                  {"-n", "20", "--rate", "10", "--wait", "4"}),
              std::optional<int>(0));
    EXPECT_NE(pub("pbi/task/request", task_request("intruder-2", 1.5, 0.0), secure("intruder"),
                  {"-n", "20", "--rate", "10", "--wait", "4"}),
              std::optional<int>(0));
    // The GUI's identity may ask for tasks but not command primitives past the arbiter.
    EXPECT_NE(pub("pbi/primitive/command", primitive_command("display-1", 1.5, 0.0), secure("display"),
                  {"-n", "20", "--rate", "10", "--wait", "4"}),
              std::optional<int>(0));
    const auto x = robot_x();
    ASSERT_TRUE(x);
    EXPECT_NEAR(*x, 0.0, 0.05) << "a participant without the permission moved the robot";
}

// Bytes of a file.
std::string slurp(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kHosts = kSource + "/tests/e2e/multihost/hosts.sh";
const std::string kIp = fs::exists("/usr/sbin/ip") ? "/usr/sbin/ip" : "/sbin/ip";

// The wire: the robot on one host and its reader on another, network namespaces joined by
// veth links to a bridge (the multi-host test's hosts.sh), and tcpdump on the robot's port
// of the bridge. Every packet between them crosses that link, so the capture holds the
// whole conversation, and no other test's. --immediate-mode: without it tcpdump hands
// packets over in blocks (a second or a full block), and a run this short ended with the
// packets "received by filter" but none written. -B 16 MiB: the secure participants'
// unicast discovery sends a burst to each peer's 32 ports at start.
TEST_F(Security, TrafficOnTheWireCarriesNoPlaintext)
{
    PBI_REQUIRE_CAPABILITY(::geteuid() == 0) << "capturing with tcpdump needs root";
    PBI_REQUIRE_CAPABILITY(fs::exists("/usr/bin/tcpdump") || fs::exists("/usr/sbin/tcpdump")) << "tcpdump is not installed";
    PBI_REQUIRE_CAPABILITY(std::system((kHosts + " check >/dev/null 2>&1").c_str()) == 0)
        << "network namespaces cannot be created here (needs CAP_NET_ADMIN): " << kHosts << " check";
    const std::string tcpdump = fs::exists("/usr/bin/tcpdump") ? "/usr/bin/tcpdump" : "/usr/sbin/tcpdump";
    const std::string tag = "sec" + std::to_string(::getpid());
    ASSERT_EQ(std::system((kHosts + " up " + tag + " " + std::to_string(::getpid())).c_str()), 0) << kHosts << " up " << tag;
    struct Down {
        std::string tag;
        ~Down() { std::system((kHosts + " down " + tag).c_str()); }
    } down{tag};
    const auto on = [&](const std::string& host, std::vector<std::string> argv) {
        argv.insert(argv.begin(), {kIp, "netns", "exec", "pbi-" + tag + "-" + host});
        return argv;
    };
    // One run per variant: the robot on h1, an operator on h2 reading its state.
    auto run = [&](const std::string& variant, std::vector<std::string> robot_env, std::vector<std::string> reader_env) {
        const fs::path pcap = dir_ / (variant + ".pcap");
        Process cap(on("lan", {"/bin/sh", "-c", "exec " + tcpdump + " -i h1 --immediate-mode -B 16384 -U -n -s 0 -w " + pcap.string() + " udp 2>&1"}));
        EXPECT_TRUE(cap.wait_for_line("listening on", 10s)) << "tcpdump did not start";
        Process robot(on("h1", {bin_dir() + "/pbi-robot", "--config", (dir_ / "robot.yaml").string(), "--robot-id", robot_id_}),
                      std::move(robot_env));
        auto [lines, code] = echo_argv(on("h2", echo_command("pbi/robot/state", 20, 30)), 30, std::move(reader_env));
        robot.signal(SIGTERM);
        robot.wait(10s);
        std::this_thread::sleep_for(500ms);
        cap.signal(SIGINT);
        std::string said;
        while (auto l = cap.read_line(10s)) said += *l + "; ";
        cap.wait(10s);
        EXPECT_NE(said.find(" 0 packets dropped"), std::string::npos) << variant << ": tcpdump: " << said;
        EXPECT_EQ(lines.size(), 20u) << variant << ": the reader on the other host got too few samples";
        if (!lines.empty()) {
            EXPECT_NE(lines.back().find(robot_id_), std::string::npos) << lines.back();
        }
        return slurp(pcap);
    };
    const std::string encrypted = run("secure", secure("robot"), secure("cli"));
    const std::string clear = run("plain", plain(), plain());
    // The contrast first: without security the robot id and the type name cross the link.
    EXPECT_GT(clear.size(), 4000u) << "the plaintext run's capture is almost empty";
    EXPECT_NE(clear.find(robot_id_), std::string::npos) << "the plaintext run's capture (" << clear.size() << " bytes) lacks the robot id";
    EXPECT_NE(clear.find("msg::RobotState"), std::string::npos) << "the plaintext run's discovery lacks the type name";
    EXPECT_GT(encrypted.size(), 4000u) << "the secure run's capture is almost empty";
    EXPECT_EQ(encrypted.find(robot_id_), std::string::npos) << "the robot id is readable in the secure run's traffic";
    // Endpoint discovery is encrypted too: no type name. (Topic names are readable in the
    // authentication handshake, inside the signed permissions document each participant
    // sends, as DDS-Security specifies; so are the participants' names and certificates.)
    EXPECT_EQ(encrypted.find("msg::RobotState"), std::string::npos) << "a type name is readable in the secure run's traffic";
}

}  // namespace
}  // namespace pbi::testing
