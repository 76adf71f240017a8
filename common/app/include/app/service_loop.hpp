// The one thread of a service. It sleeps until the shutdown signal, a watched file
// descriptor (an Inbox's fd()) or the next deadline, and calls what was registered for it:
//
//   app::ServiceLoop loop(stop);
//   loop.watch(inbox.fd(), [&] { for (auto& item : inbox.drain()) service.handle(item); });
//   const int sig = loop.run([&] { return service.tick(); });   // time until the next tick
//
// Handlers and the tick run on the thread that called run(), never concurrently, so a
// service's logic needs no lock of its own.
#pragma once

#include <chrono>
#include <functional>
#include <vector>

#include "app/shutdown.hpp"

namespace pbi::app {

class ServiceLoop {
public:
    // No tick wanted: sleep until something arrives or the signal.
    static constexpr std::chrono::nanoseconds kNoDeadline = std::chrono::nanoseconds::max();

    explicit ServiceLoop(ShutdownSignal& stop) : stop_(stop) {}

    // Calls `ready` on the loop's thread whenever `fd` is readable.
    void watch(int fd, std::function<void()> ready);

    // Runs until SIGINT or SIGTERM (or finish()) and returns the signal number. After
    // every wake (a watched fd was handled, or the deadline passed) it calls `tick`, which
    // returns how long until it wants to be called again (kNoDeadline: only when something
    // arrives; zero or less: at once). Throws std::system_error when polling fails; an exception
    // from a handler or the tick leaves run() as it is.
    int run(const std::function<std::chrono::nanoseconds()>& tick);
    // As run(tick) with no tick: only the watched fds.
    int run();
    // Ends run() once the handler or tick that calls it returns: run() then returns the
    // signal if one came meanwhile, else 0 (an input that ended by itself, a file read to
    // its end).
    void finish() { finished_ = true; }

private:
    struct Watch {
        int fd;
        std::function<void()> ready;
    };
    ShutdownSignal& stop_;
    std::vector<Watch> watches_;
    bool finished_ = false;
};

}  // namespace pbi::app
