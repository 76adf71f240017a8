// Clean exit on SIGINT and SIGTERM without a flag flipped from a signal handler: the
// signals are blocked in every thread and read from a signalfd.
//
// Construct it first thing in main, before any thread starts (threads inherit the
// blocked mask, so the signal can only arrive here).
#pragma once

#include <chrono>

namespace pbi::app {

class ShutdownSignal {
public:
    ShutdownSignal();  // throws std::system_error if the signalfd cannot be made
    ~ShutdownSignal();
    ShutdownSignal(const ShutdownSignal&) = delete;
    ShutdownSignal& operator=(const ShutdownSignal&) = delete;

    // Blocks until SIGINT or SIGTERM; returns the signal number.
    int wait();
    // Waits at most `timeout`; returns the signal number, or 0 if none arrived.
    int wait_for(std::chrono::nanoseconds timeout);
    // Pollable: readable once a signal is pending.
    int fd() const { return fd_; }

private:
    int fd_ = -1;
};

}  // namespace pbi::app
