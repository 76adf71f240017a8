#include "fixture_verbs.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/config.hpp"
#include "bus/bus.hpp"
#include "record/bus_bridge.hpp"
#include "record/compare.hpp"
#include "record/mcap.hpp"
#include "record/replayer.hpp"
#include "topic_table.hpp"

extern char** environ;

namespace pbi::cli {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// fixture.yaml, see tests/fixtures/README.md.
struct FixtureSpec {
    fs::path dir;
    std::vector<std::string> service;  // argv; argv[0] found next to `pbi` unless it has a '/'
    std::string input = "input.mcap";
    std::string expected = "expected.jsonl";
    std::vector<std::string> outputs;  // topics compared
    double rate = 1.0;                 // replay speed (0: as fast as possible)
    bool restamp = true;               // move recorded time stamps to the replay's clock
    double ready_timeout = 20;         // s: for the service's readers to match the replay
    double settle = 2;                 // s without new output after the replay ends
    double max_duration = 300;         // s: the whole run
    record::CompareRules rules;
};

FixtureSpec load_spec(const fs::path& dir)
{
    FixtureSpec s;
    s.dir = dir;
    app::ConfigFile f((dir / "fixture.yaml").string());
    f.require("service", s.service);
    f.read("input", s.input);
    f.read("expected", s.expected);
    f.require("outputs", s.outputs);
    f.read("rate", s.rate, {.min = 0, .max = 100});
    f.read("restamp", s.restamp);
    f.read("ready_timeout", s.ready_timeout, {.min = 0.1, .max = 600});
    f.read("settle", s.settle, {.min = 0, .max = 600});
    f.read("max_duration", s.max_duration, {.min = 1, .max = 3600});
    f.read("ignore", s.rules.ignore);
    std::vector<std::string> tolerances;
    f.read("tolerances", tolerances);
    f.read("default_tolerance", s.rules.default_tolerance, {.min = 0});
    f.reject_unknown();
    if (s.service.empty()) {
        throw app::ConfigError(f.where("service") + "expected the service's command line, got an empty list");
    }
    for (const auto& t : s.outputs) {
        if (find_topic(t) == nullptr) {
            throw app::ConfigError(f.where("outputs") + "'" + t + "' is not a PBI topic (" + topic_names() + ")");
        }
    }
    for (const auto& t : tolerances) {
        std::istringstream in(t);
        std::string glob;
        double tol = -1;
        if (!(in >> glob >> tol) || tol < 0 || !(in >> std::ws).eof()) {
            throw app::ConfigError(f.where("tolerances") + "expected \"<topic>:<field glob> <tolerance>\", got \"" +
                                   t + "\"");
        }
        s.rules.tolerances.emplace_back(glob, tol);
    }
    return s;
}

// The service under test: started in the fixture folder with the harness's partition,
// stopped with SIGTERM (SIGKILL after 10 s).
class ServiceProcess {
public:
    ServiceProcess(const FixtureSpec& spec, const std::string& partition)
    {
        std::vector<std::string> argv = spec.service;
        if (argv[0].find('/') == std::string::npos) {
            argv[0] = (fs::read_symlink("/proc/self/exe").parent_path() / argv[0]).string();
        }
        std::vector<std::string> env{"PBI_PARTITION=" + partition};
        for (char** e = environ; *e != nullptr; ++e) {
            if (std::string_view(*e).rfind("PBI_PARTITION=", 0) != 0) env.emplace_back(*e);
        }
        std::vector<char*> a, en;
        for (auto& s : argv) a.push_back(s.data());
        for (auto& s : env) en.push_back(s.data());
        a.push_back(nullptr);
        en.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addchdir_np(&actions, spec.dir.c_str());
        const int rc = posix_spawn(&pid_, a[0], &actions, nullptr, a.data(), en.data());
        posix_spawn_file_actions_destroy(&actions);
        if (rc != 0) {
            pid_ = -1;
            throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
        }
    }
    ~ServiceProcess() { (void)stop(); }
    // Exit code, 128 + signal if a signal ended it; -1 if it was not running.
    int stop()
    {
        if (pid_ <= 0) return -1;
        ::kill(pid_, SIGTERM);
        int st = 0;
        for (int i = 0; i < 1000 && waitpid(pid_, &st, WNOHANG) == 0; ++i) std::this_thread::sleep_for(10ms);
        if (waitpid(pid_, &st, WNOHANG) == 0) {
            ::kill(pid_, SIGKILL);
            waitpid(pid_, &st, 0);
        }
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
    // True while it runs; false with its exit code once it ended by itself.
    bool running(int& code)
    {
        int st = 0;
        if (pid_ <= 0 || waitpid(pid_, &st, WNOHANG) == 0) return pid_ > 0;
        pid_ = -1;
        code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return false;
    }

private:
    pid_t pid_ = -1;
};

// What the service published: the CDR bytes as they arrived, turned into JSON at the end
// (after the replay's time origin is known, so times can be moved back to the recording's).
class OutputCollector {
public:
    OutputCollector(bus::Participant& p, const std::vector<std::string>& topics)
    {
        for (const auto& name : topics) {
            const record::BusTopic* t = record::find_bus_topic(name);
            readers_.push_back(p.reader(t->name.c_str(), t->intent, *t->ops, [this, t](const void* s, const bus::SampleInfo& i) {
                if (!i.valid_data) return;
                std::vector<char> bytes(bus::encoded_size(*t->ops, s));
                bytes.resize(bus::encode(*t->ops, s, bytes.data(), bytes.size()));
                std::lock_guard lock(mutex_);
                got_.emplace_back(t, std::move(bytes));
                last_ = std::chrono::steady_clock::now();
            }));
        }
    }
    std::chrono::steady_clock::time_point last_arrival()
    {
        std::lock_guard lock(mutex_);
        return last_;
    }
    // Readers matched to at least one writer each is not required: a service may publish
    // nothing on a topic. Stops collecting.
    std::vector<record::Observed> finish(const std::function<int64_t(int64_t)>& to_recording_time)
    {
        readers_.clear();
        std::vector<record::Observed> out;
        for (auto& [t, bytes] : got_) {
            bus::OwnedSample s(*t->ops);
            if (!bus::decode(*t->ops, s.data, bytes.data(), bytes.size())) continue;
            if (to_recording_time) t->map_times(s.data, to_recording_time);
            out.push_back(record::Observed{t->name, find_topic(t->name)->to_json(s.data)});
        }
        return out;
    }

private:
    std::vector<std::unique_ptr<bus::detail::Reader>> readers_;
    std::mutex mutex_;
    std::vector<std::pair<const record::BusTopic*, std::vector<char>>> got_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Replays the input into the service and returns what it published; exit code in `rc`.
std::vector<record::Observed> run_fixture(const FixtureSpec& spec, int& rc)
{
    record::Status st;
    const fs::path input = spec.dir / spec.input;
    auto reader = record::Reader::open(input.string(), st);
    if (!reader) {
        std::cerr << "pbi fixture: " << st.error().message() << '\n';
        rc = 2;
        return {};
    }
    const std::string partition = "fixture-" + std::to_string(::getpid());
    bus::BusConfig config = bus::BusConfig::from_env("pbi-fixture");
    config.partition = partition;
    bus::Participant bus(config);
    OutputCollector collector(bus, spec.outputs);
    ServiceProcess service(spec, partition);

    record::BusReplaySink sink(bus, std::chrono::duration_cast<bus::Timeout>(std::chrono::duration<double>(spec.ready_timeout)));
    if (spec.restamp) sink.restamp(spec.rate);
    record::SteadyReplayClock clock;
    record::ReplayOptions options;
    options.rate = spec.rate;
    record::Replayer replayer(*reader, options, sink, clock);
    record::Status result;
    std::atomic<bool> replayed{false};
    std::thread runner([&] {
        result = replayer.run();
        replayed = true;
    });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(spec.max_duration);
    int code = 0;
    bool died = false;
    while (true) {
        std::this_thread::sleep_for(50ms);
        if (!service.running(code)) {
            died = true;
            replayer.stop();
            break;
        }
        if (std::chrono::steady_clock::now() > deadline) {
            replayer.stop();
            break;
        }
        if (replayed) break;
    }
    runner.join();
    if (!result) std::cerr << "pbi fixture: replay: " << result.error().message() << '\n';
    (void)sink.wait_for_acknowledgments(5s);
    // Settle: wait until the service has been quiet for `settle` seconds.
    const auto settle = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(spec.settle));
    while (!died && std::chrono::steady_clock::now() < deadline &&
           std::chrono::steady_clock::now() - collector.last_arrival() < settle) {
        std::this_thread::sleep_for(50ms);
        if (!service.running(code)) died = true;
    }
    if (!died) code = service.stop();
    std::function<int64_t(int64_t)> back;
    if (spec.restamp) {
        if (auto origin = sink.restamp_origin()) {
            const auto [log0, wall0] = *origin;
            const double rate = spec.rate > 0 ? spec.rate : 1.0;
            back = [=](int64_t t) {
                return t == 0 ? 0 : log0 + static_cast<int64_t>(static_cast<double>(t - wall0) * rate);
            };
        }
    }
    auto observed = collector.finish(back);
    if (died || code != 0) {
        std::cerr << "pbi fixture: " << spec.service[0] << " exited with " << code
                  << (died ? " during the replay" : " when stopped") << '\n';
        rc = 1;
    } else if (!result) {
        rc = 1;
    }
    return observed;
}

}  // namespace

void add_fixture_verbs(CLI::App& pbi, int& exit_code)
{
    auto* fixture = pbi.add_subcommand("fixture", "Recorded-topic tests: replay a recording into one service, compare its output");
    fixture->require_subcommand(1);
    auto dir = std::make_shared<std::string>();
    auto verb = [&exit_code, dir](bool rerecord) {
        FixtureSpec spec;
        try {
            spec = load_spec(*dir);
        } catch (const app::ConfigError& e) {
            std::cerr << "pbi fixture: " << e.what() << '\n';
            exit_code = 2;
            return;
        }
        std::vector<record::Observed> expected;
        if (!rerecord) {
            try {
                expected = record::read_observed((spec.dir / spec.expected).string());
            } catch (const std::runtime_error& e) {
                std::cerr << "pbi fixture: " << e.what() << " (pbi fixture rerecord " << *dir << " writes it)\n";
                exit_code = 2;
                return;
            }
        }
        int rc = 0;
        const auto actual = run_fixture(spec, rc);
        if (rc != 0) {
            exit_code = rc;
            return;
        }
        if (rerecord) {
            record::write_observed((spec.dir / spec.expected).string(), actual);
            std::printf("pbi fixture: %s: wrote %zu samples to %s\n", dir->c_str(), actual.size(), spec.expected.c_str());
            return;
        }
        const auto diffs = record::compare_outputs(expected, actual, spec.rules);
        for (const auto& d : diffs) std::printf("%s: %s\n", dir->c_str(), d.c_str());
        if (!diffs.empty()) {
            exit_code = 1;
            return;
        }
        std::printf("pbi fixture: %s: %zu samples on %zu topics as expected\n", dir->c_str(), actual.size(),
                    spec.outputs.size());
    };
    auto* run = fixture->add_subcommand("run", "Replay the fixture's input into its service and compare the output");
    run->add_option("DIR", *dir, "A fixture folder, e.g. tests/fixtures/gesture")->required();
    run->callback([verb] { verb(false); });
    auto* rerecord = fixture->add_subcommand("rerecord", "Replay the input and write what the service published as expected.jsonl");
    rerecord->add_option("DIR", *dir, "A fixture folder")->required();
    rerecord->callback([verb] { verb(true); });
}

}  // namespace pbi::cli
