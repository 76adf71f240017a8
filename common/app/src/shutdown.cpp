#include "app/shutdown.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace pbi::app {

ShutdownSignal::ShutdownSignal()
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) {
        throw std::system_error(errno, std::generic_category(), "pthread_sigmask");
    }
    fd_ = signalfd(-1, &set, SFD_CLOEXEC);
    if (fd_ < 0) {
        throw std::system_error(errno, std::generic_category(), "signalfd");
    }
}

ShutdownSignal::~ShutdownSignal()
{
    if (fd_ >= 0) {
        close(fd_);
    }
}

int ShutdownSignal::wait() { return wait_for(std::chrono::nanoseconds(-1)); }

int ShutdownSignal::wait_for(std::chrono::nanoseconds timeout)
{
    const int ms = timeout.count() < 0 ? -1
                                       : static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(timeout).count());
    pollfd p{fd_, POLLIN, 0};
    int rc = 0;
    do {
        rc = poll(&p, 1, ms);
    } while (rc < 0 && errno == EINTR);
    if (rc <= 0) {
        return 0;
    }
    signalfd_siginfo info{};
    if (read(fd_, &info, sizeof info) != static_cast<ssize_t>(sizeof info)) {
        return 0;
    }
    return static_cast<int>(info.ssi_signo);
}

}  // namespace pbi::app
