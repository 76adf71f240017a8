#include "app/service_loop.hpp"

#include <poll.h>

#include <cerrno>
#include <system_error>

namespace pbi::app {

void ServiceLoop::watch(int fd, std::function<void()> ready) { watches_.push_back({fd, std::move(ready)}); }

int ServiceLoop::run() { return run([] { return kNoDeadline; }); }

int ServiceLoop::run(const std::function<std::chrono::nanoseconds()>& tick)
{
    std::vector<pollfd> fds;
    fds.push_back({stop_.fd(), POLLIN, 0});
    for (const Watch& w : watches_) {
        fds.push_back({w.fd, POLLIN, 0});
    }
    std::chrono::nanoseconds wait = tick();
    while (!finished_) {
        timespec ts{};
        const timespec* timeout = nullptr;  // kNoDeadline: block
        if (wait != kNoDeadline) {
            const int64_t ns = std::max<int64_t>(0, wait.count());
            ts = {static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
            timeout = &ts;
        }
        if (::ppoll(fds.data(), fds.size(), timeout, nullptr) < 0) {
            if (errno != EINTR) {
                throw std::system_error(errno, std::generic_category(), "ppoll");
            }
            continue;
        }
        // The signal first: a service stops without handling what arrived with it.
        if (fds[0].revents & POLLIN) {
            if (const int sig = stop_.wait_for(std::chrono::nanoseconds(0)); sig != 0) {
                return sig;
            }
        }
        for (std::size_t i = 0; i < watches_.size(); ++i) {
            if (fds[i + 1].revents & (POLLIN | POLLERR | POLLHUP)) {
                watches_[i].ready();
            }
        }
        if (finished_) break;
        wait = tick();
    }
    return stop_.wait_for(std::chrono::nanoseconds(0));
}

}  // namespace pbi::app
