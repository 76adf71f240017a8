// A child process for integration tests: started with arguments and extra environment,
// its stdout read line by line with a deadline, stopped with a signal.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace pbi::testing {

class Process {
public:
    // Starts `argv[0]` (a path) with the current environment plus `env` ("K=V").
    // stderr is inherited, so a failing child's message shows in the test log. The child
    // gets SIGTERM if the thread that started it dies (the test crashed or was killed).
    Process(std::vector<std::string> argv, std::vector<std::string> env = {});
    ~Process();  // a running child gets SIGTERM, and SIGKILL if it is still there after 5 s
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    // The next line of stdout without its newline; nullopt at EOF or the timeout.
    std::optional<std::string> read_line(std::chrono::milliseconds timeout);
    // Drops the lines the child has written so far: the next line read is one written from
    // now on (a partly written line is kept).
    void skip_pending();
    // Reads lines until one contains `text`; returns that line.
    std::optional<std::string> wait_for_line(const std::string& text, std::chrono::milliseconds timeout);
    // Writes to the child's stdin.
    void write(const std::string& text);
    void signal(int sig);
    // The exit code (128 + signal if killed by one); nullopt at the timeout.
    std::optional<int> wait(std::chrono::milliseconds timeout);
    int pid() const { return pid_; }

private:
    int pid_ = -1;
    int out_fd_ = -1;
    int in_fd_ = -1;
    std::string buffer_;
    std::optional<int> status_;
};

// The directory holding every built executable (build/bin), from /proc/self/exe.
std::string bin_dir();

// "PBI_PARTITION=<unique>" for this test process, so that parallel tests never meet.
std::string unique_partition();

}  // namespace pbi::testing
