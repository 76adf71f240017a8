#include "up_verb.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "app/shutdown.hpp"

extern char** environ;

namespace pbi::cli {

namespace {

namespace fs = std::filesystem;

struct Service {
    std::string line;  // as written in the launch file, for messages
    std::vector<std::string> argv;
    std::vector<std::string> env;  // NAME=VALUE words before the executable
    bool restart = false;  // started again when it dies, else its end stops everything
    int restarts = 0;
    pid_t pid = -1;
    int pidfd = -1;
};

// NAME=VALUE, NAME a shell variable name.
bool is_assignment(const std::string& w)
{
    const auto eq = w.find('=');
    if (eq == std::string::npos || eq == 0 || std::isdigit(static_cast<unsigned char>(w[0]))) return false;
    return std::all_of(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(eq),
                       [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Replaces every ${NAME} by the variable of `pbi up`'s environment; an unset one is an
// error naming it.
bool expand(std::string& w, std::string& unset)
{
    for (std::size_t at = w.find("${"); at != std::string::npos; at = w.find("${", at)) {
        const auto end = w.find('}', at);
        if (end == std::string::npos) return true;
        const std::string name = w.substr(at + 2, end - at - 2);
        const char* value = std::getenv(name.c_str());
        if (value == nullptr) {
            unset = name;
            return false;
        }
        w.replace(at, end - at + 1, value);
        at += std::strlen(value);
    }
    return true;
}

// Reads "[restart] [NAME=VALUE...] <executable> [args...]" lines; '#' starts a comment.
// NAME=VALUE words are added to that service's environment (e.g. its DDS-Security
// profile, deploy/secure.launch); ${NAME} in any word is replaced by pbi up's own
// variable. Relative arguments stay relative to the directory `pbi up` runs in. Lines
// whose executable is in `without` are left out.
std::vector<Service> read_launch(const fs::path& file, const fs::path& bin, const std::vector<std::string>& without,
                                 int& exit_code)
{
    std::ifstream in(file);
    if (!in) {
        std::cerr << "pbi up: " << file.string() << ": cannot read the launch file\n";
        exit_code = 2;
        return {};
    }
    std::vector<Service> services;
    int number = 0;
    for (std::string line; std::getline(in, line);) {
        ++number;
        line = line.substr(0, line.find('#'));
        std::istringstream words(line);
        Service s;
        for (std::string w; words >> w;) {
            s.argv.push_back(w);
        }
        if (!s.argv.empty() && s.argv[0] == "restart") {
            s.restart = true;
            s.argv.erase(s.argv.begin());
        }
        s.line = file.filename().string() + ":" + std::to_string(number);
        for (auto& w : s.argv) {
            std::string unset;
            if (!expand(w, unset)) {
                std::cerr << "pbi up: " << s.line << ": ${" << unset << "} is not set\n";
                exit_code = 2;
                return {};
            }
        }
        while (!s.argv.empty() && is_assignment(s.argv[0])) {
            s.env.push_back(s.argv[0]);
            s.argv.erase(s.argv.begin());
        }
        if (s.argv.empty()) {
            continue;
        }
        if (std::find(without.begin(), without.end(), s.argv[0]) != without.end()) {
            std::cerr << "pbi up: " << s.line << ": " << s.argv[0] << " left out (--without)\n";
            continue;
        }
        const fs::path exe = bin / s.argv[0];
        if (s.argv[0].find('/') != std::string::npos || !fs::exists(exe)) {
            std::cerr << "pbi up: " << s.line << ": '" << s.argv[0] << "' is not built in " << bin.string()
                      << "; skipped\n";
            continue;
        }
        s.argv[0] = exe.string();
        services.push_back(std::move(s));
    }
    return services;
}

bool start(Service& s)
{
    std::vector<char*> argv;
    for (auto& a : s.argv) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    // This process's environment, with the line's own NAME=VALUE words instead of the same names.
    std::vector<char*> envp;
    for (char** e = environ; *e != nullptr; ++e) {
        const std::string_view entry(*e);
        const auto same = [&](const std::string& a) {
            const auto eq = a.find('=');
            return entry.size() > eq && entry.compare(0, eq + 1, a, 0, eq + 1) == 0;
        };
        if (std::none_of(s.env.begin(), s.env.end(), same)) envp.push_back(*e);
    }
    for (auto& a : s.env) {
        envp.push_back(a.data());
    }
    envp.push_back(nullptr);
    // The children must not inherit the blocked SIGINT/SIGTERM of this process.
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    const int rc = posix_spawn(&s.pid, argv[0], nullptr, &attr, argv.data(), envp.data());
    posix_spawnattr_destroy(&attr);
    if (rc != 0) {
        std::cerr << "pbi up: " << s.line << ": cannot start " << s.argv[0] << ": " << std::strerror(rc) << '\n';
        return false;
    }
    s.pidfd = static_cast<int>(syscall(SYS_pidfd_open, s.pid, 0));
    std::cerr << "pbi up: started " << fs::path(s.argv[0]).filename().string() << " (pid " << s.pid << ")\n";
    return true;
}

void stop_all(std::vector<Service>& services)
{
    for (auto& s : services) {
        if (s.pid > 0) {
            kill(s.pid, SIGTERM);
        }
    }
    for (auto& s : services) {
        if (s.pid <= 0) {
            continue;
        }
        pollfd p{s.pidfd, POLLIN, 0};
        if (s.pidfd >= 0 && poll(&p, 1, 5000) == 0) {
            std::cerr << "pbi up: " << s.argv[0] << " ignored SIGTERM for 5 s; killing it\n";
            kill(s.pid, SIGKILL);
        }
        waitpid(s.pid, nullptr, 0);
        if (s.pidfd >= 0) {
            close(s.pidfd);
        }
        s.pid = -1;
    }
}

int up(const fs::path& file, const std::vector<std::string>& without, int max_restarts)
{
    app::ShutdownSignal shutdown;
    const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
    int exit_code = 0;
    std::vector<Service> services = read_launch(file, bin, without, exit_code);
    if (exit_code != 0) {
        return exit_code;
    }
    if (services.empty()) {
        std::cerr << "pbi up: " << file.string() << ": nothing to start\n";
        return 1;
    }
    for (auto& s : services) {
        if (!start(s)) {
            stop_all(services);
            return 1;
        }
    }

    // Until a signal, or a service without `restart` ends (its exit code is ours then).
    int rc = -1;
    while (rc < 0) {
        std::vector<pollfd> fds{{shutdown.fd(), POLLIN, 0}};
        for (const auto& s : services) {
            fds.push_back({s.pidfd, POLLIN, 0});
        }
        if (poll(fds.data(), fds.size(), -1) < 0) {
            if (errno == EINTR) continue;
            rc = 1;
            break;
        }
        if (fds[0].revents != 0) {
            rc = 0;
            break;
        }
        for (std::size_t i = 1; i < fds.size() && rc < 0; ++i) {
            if (fds[i].revents == 0) continue;
            Service& s = services[i - 1];
            int status = 0;
            waitpid(s.pid, &status, 0);
            close(s.pidfd);
            s.pid = s.pidfd = -1;
            const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            const std::string name = fs::path(s.argv[0]).filename().string();
            if (s.restart && s.restarts < max_restarts) {
                ++s.restarts;
                std::cerr << "pbi up: " << s.line << ": " << name << " exited with " << code << "; restarting it ("
                          << s.restarts << " of " << max_restarts << ")\n";
                if (shutdown.wait_for(std::chrono::milliseconds(500)) != 0) {
                    rc = 0;
                } else if (!start(s)) {
                    rc = 1;
                }
                continue;
            }
            std::cerr << "pbi up: " << s.line << ": " << name << " exited with " << code
                      << (s.restart ? " (restarted too often)" : "") << "; stopping the rest\n";
            rc = code == 0 && !s.restart ? 0 : 1;
        }
    }
    stop_all(services);
    return rc;
}

}  // namespace

void add_up_verb(CLI::App& pbi, int& exit_code)
{
    auto file = std::make_shared<std::string>();
    auto without = std::make_shared<std::vector<std::string>>();
    auto max_restarts = std::make_shared<int>(10);
    auto* cmd = pbi.add_subcommand("up", "Start the services of a launch file until Ctrl-C; "
                                         "lines starting with 'restart' are restarted when they die");
    cmd->add_option("LAUNCHFILE", *file, "e.g. deploy/embedded.launch")->required();
    cmd->add_option("--without", *without, "Leave out this executable's lines (repeat), e.g. pbi-user");
    cmd->add_option("--max-restarts", *max_restarts, "How often a 'restart' line is started again before the run stops")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
    cmd->callback([file, without, max_restarts, &exit_code] { exit_code = up(*file, *without, *max_restarts); });
}

}  // namespace pbi::cli
