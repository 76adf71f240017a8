// One way to start services in a test. A ServiceRig owns:
//   - a temporary folder for the test's config files (removed at the end),
//   - a DDS partition of its own, set in this process too (PBI_PARTITION), so parallel
//     tests never meet,
//   - the test's own bus participant, with a SampleLog per topic it listens to,
//   - the service processes it started, stopped at the end with SIGTERM in reverse order;
//     each must exit 0 within 10 s (a non-zero exit fails the test, naming the service).
//
//   ServiceRig rig("arbiter");
//   auto& robot = rig.start("pbi-robot", {"--config", rig.write("robot.yaml", "time_scale: 4\n")});
//   auto& states = rig.log(bus::topics::kRobotState);
//   auto& requests = rig.publisher(bus::topics::kTaskRequest);
//   ASSERT_TRUE(requests.wait_for_matched(1, 20s));     // readiness is proven, never slept for
//   ASSERT_TRUE(states.wait([](const msg::RobotState& s) { return s.robot_id() == "cye"; }));
//
// Not thread-safe: one test thread sets the rig up; the logs are filled from bus threads.
#pragma once

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <typeindex>
#include <vector>

#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "process.hpp"
#include "sample_log.hpp"
#include "temp_dir.hpp"

namespace pbi::testing {

class ServiceRig {
public:
    // `name` goes into the folder's name: /tmp/pbi-<name>-<pid>-<test>.
    explicit ServiceRig(const std::string& name);
    ~ServiceRig();  // stop_all(), then the folder is removed
    ServiceRig(const ServiceRig&) = delete;
    ServiceRig& operator=(const ServiceRig&) = delete;

    const std::filesystem::path& dir() const { return dir_.path(); }
    // Writes `text` to dir()/name; returns its path.
    std::string write(const std::string& name, const std::string& text) const;
    // A path in the source tree's deploy/ folder, e.g. deploy("worlds/lab.world").
    static std::string deploy(const std::string& relative);
    // {"PBI_PARTITION=..."}: the environment every service of the rig gets.
    const std::vector<std::string>& env() const { return env_; }

    // Starts build/bin/<program> with `args` and the rig's environment.
    Process& start(const std::string& program, const std::vector<std::string>& args = {});
    // The same, with the service's log (stderr) on the stdout the Process reads
    // (service_command.hpp's logged_command), for a test that waits for a line it logs.
    Process& start_logged(const std::string& program, const std::vector<std::string>& args = {});
    // SIGTERM to every service still running, the last started first; each must exit 0
    // within 10 s. Called by the destructor; a test that checks exit codes calls it first.
    void stop_all();

    // The test's participant, made on first use (named "<name>-test").
    bus::Participant& bus();
    // The log of every valid sample on `topic`, subscribed on first call.
    template <class T>
    SampleLog<T>& log(const bus::Topic<T>& topic)
    {
        auto& slot = logs_[topic.name];
        if (!slot) {
            auto entry = std::make_unique<LogEntry<T>>();
            auto* log = &entry->log;
            entry->subscriber.emplace(bus().subscriber(topic, [log](const T& s, const bus::SampleInfo& i) {
                if (i.valid_data) log->add(s);
            }));
            slot = std::move(entry);
        }
        return static_cast<LogEntry<T>&>(*slot).log;
    }
    // A writer on `topic`, made on first call.
    template <class T>
    bus::Publisher<T>& publisher(const bus::Topic<T>& topic)
    {
        auto& slot = publishers_[topic.name];
        if (!slot) {
            slot = std::make_unique<PublisherEntry<T>>(bus().publisher(topic));
        }
        return static_cast<PublisherEntry<T>&>(*slot).publisher;
    }

private:
    struct Entry {
        virtual ~Entry() = default;
    };
    template <class T>
    struct LogEntry : Entry {
        SampleLog<T> log;
        std::optional<bus::Subscriber<T>> subscriber;  // after the log: it goes first
    };
    template <class T>
    struct PublisherEntry : Entry {
        explicit PublisherEntry(bus::Publisher<T> p) : publisher(std::move(p)) {}
        bus::Publisher<T> publisher;
    };
    struct Service {
        std::string program;
        std::unique_ptr<Process> process;
    };

    std::string name_;
    TempDir dir_;
    std::vector<std::string> env_;
    std::vector<Service> services_;
    std::unique_ptr<bus::Participant> participant_;
    std::map<std::string, std::unique_ptr<Entry>> logs_;
    std::map<std::string, std::unique_ptr<Entry>> publishers_;
};

}  // namespace pbi::testing
