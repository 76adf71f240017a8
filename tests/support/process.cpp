#include "process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

extern char** environ;

namespace pbi::testing {

Process::Process(std::vector<std::string> argv, std::vector<std::string> env)
{
    if (argv.empty() || ::access(argv[0].c_str(), X_OK) != 0) {
        throw std::runtime_error("cannot start " + (argv.empty() ? std::string("(nothing)") : argv[0]) + ": " +
                                 std::strerror(argv.empty() ? EINVAL : errno));
    }
    // The child gets SIGTERM when this test dies (a crash, ctest's timeout kill), so no
    // service outlives its test; TERM rather than KILL, which would leave Fast DDS's
    // shared-memory ports behind (see ~Process). setpriv (util-linux) sets it, then execs.
    const std::string program = argv[0];
    argv.insert(argv.begin(), {"/usr/bin/setpriv", "--pdeathsig", "TERM", "--"});
    int out[2];
    int in[2];
    if (pipe2(out, O_CLOEXEC) != 0 || pipe2(in, O_CLOEXEC) != 0) {
        throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, in[0], STDIN_FILENO);

    // The current environment, with the variables that `env` sets replaced.
    std::vector<std::string> environment;
    for (char** e = environ; *e != nullptr; ++e) {
        const std::string_view var(*e);
        const bool overridden = std::any_of(env.begin(), env.end(), [&](const std::string& o) {
            return var.substr(0, var.find('=') + 1) == std::string_view(o).substr(0, o.find('=') + 1);
        });
        if (!overridden) {
            environment.emplace_back(var);
        }
    }
    environment.insert(environment.end(), env.begin(), env.end());
    std::vector<char*> cargv;
    for (auto& a : argv) {
        cargv.push_back(a.data());
    }
    cargv.push_back(nullptr);
    std::vector<char*> cenv;
    for (auto& e : environment) {
        cenv.push_back(e.data());
    }
    cenv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, cargv[0], &actions, nullptr, cargv.data(), cenv.data());
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    close(in[0]);
    out_fd_ = out[0];
    in_fd_ = in[1];
    if (rc != 0) {
        throw std::runtime_error("cannot start " + program + ": " + std::strerror(rc));
    }
}

Process::~Process()
{
    // SIGTERM first: a SIGKILLed DDS process leaves its Fast DDS shared-memory port
    // behind, and 2.9's clean-up of such ports can crash other participants at exit.
    if (!status_ && pid_ > 0) {
        ::kill(pid_, SIGTERM);
        if (!wait(std::chrono::seconds(5))) {
            ::kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
    close(out_fd_);
    close(in_fd_);
}

void Process::skip_pending()
{
    pollfd p{out_fd_, POLLIN, 0};
    char chunk[4096];
    ssize_t n = 0;
    while (poll(&p, 1, 0) > 0 && (n = ::read(out_fd_, chunk, sizeof chunk)) > 0) {
        buffer_.append(chunk, static_cast<std::size_t>(n));
    }
    if (auto nl = buffer_.rfind('\n'); nl != std::string::npos) {
        buffer_.erase(0, nl + 1);
    }
}

std::optional<std::string> Process::read_line(std::chrono::milliseconds timeout)
{
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
        if (auto nl = buffer_.find('\n'); nl != std::string::npos) {
            std::string line = buffer_.substr(0, nl);
            buffer_.erase(0, nl + 1);
            return line;
        }
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            return std::nullopt;
        }
        pollfd p{out_fd_, POLLIN, 0};
        if (poll(&p, 1, static_cast<int>(left.count())) <= 0) {
            continue;
        }
        char chunk[4096];
        const ssize_t n = ::read(out_fd_, chunk, sizeof chunk);
        if (n <= 0) {
            if (buffer_.empty()) {
                return std::nullopt;
            }
            std::string rest;
            rest.swap(buffer_);
            return rest;
        }
        buffer_.append(chunk, static_cast<std::size_t>(n));
    }
}

std::optional<std::string> Process::wait_for_line(const std::string& text, std::chrono::milliseconds timeout)
{
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        auto line = read_line(left);
        if (!line) {
            return std::nullopt;
        }
        if (line->find(text) != std::string::npos) {
            return line;
        }
    }
}

void Process::write(const std::string& text)
{
    if (::write(in_fd_, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
        throw std::runtime_error("write to child stdin failed");
    }
}

void Process::signal(int sig)
{
    if (!status_) {  // once reaped, the pid may belong to another process
        ::kill(pid_, sig);
    }
}

std::optional<int> Process::wait(std::chrono::milliseconds timeout)
{
    if (status_) {
        return status_;
    }
    // A pidfd becomes readable when the child exits.
    const int pidfd = static_cast<int>(syscall(SYS_pidfd_open, pid_, 0));
    if (pidfd >= 0) {
        pollfd p{pidfd, POLLIN, 0};
        const int rc = poll(&p, 1, static_cast<int>(timeout.count()));
        close(pidfd);
        if (rc <= 0) {
            return std::nullopt;
        }
    }
    int st = 0;
    if (waitpid(pid_, &st, pidfd >= 0 ? 0 : WNOHANG) != pid_) {
        return std::nullopt;
    }
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return status_;
}

std::string bin_dir()
{
    return std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
}

std::string unique_partition()
{
    static std::atomic<int> counter{0};
    return "PBI_PARTITION=test-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

}  // namespace pbi::testing
