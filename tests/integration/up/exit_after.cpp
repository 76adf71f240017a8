// pbi-test-exit SECONDS CODE: a stand-in service for the launcher's tests, which prints
// "up <pid>" and exits with CODE after SECONDS (or 0 at SIGTERM).
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv)
{
    if (argc != 3) return 2;
    std::signal(SIGTERM, [](int) { std::_Exit(0); });
    std::printf("up %d\n", static_cast<int>(::getpid()));
    std::fflush(stdout);
    ::usleep(static_cast<useconds_t>(std::atof(argv[1]) * 1e6));
    return std::atoi(argv[2]);
}
