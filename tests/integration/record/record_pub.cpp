// pbi-test-record-pub N: publishes msg::make_example<T>(seed) for seeds 0..N-1 on three
// reliable topics (a command, an event, a state), after a subscriber matched each.
// Prints "published" when every sample was acknowledged.
#include <cstdio>
#include <cstdlib>

#include "app/shutdown.hpp"
#include "bus/bus.hpp"

int main(int argc, char** argv)
{
    using namespace std::chrono_literals;
    pbi::app::ShutdownSignal shutdown;
    const long n = argc > 1 ? std::atol(argv[1]) : 10;
    pbi::bus::Participant bus(pbi::bus::BusConfig::from_env("pbi-test-record-pub"));
    auto req = bus.publisher(pbi::bus::topics::kTaskRequest);
    auto st = bus.publisher(pbi::bus::topics::kPrimitiveStatus);
    auto map = bus.publisher(pbi::bus::topics::kRobotMap);
    if (!req.wait_for_matched(1, 20s) || !st.wait_for_matched(1, 20s) || !map.wait_for_matched(1, 20s)) {
        std::fprintf(stderr, "pbi-test-record-pub: no subscriber within 20 s\n");
        return 1;
    }
    for (long i = 0; i < n; ++i) {
        const auto seed = static_cast<uint32_t>(i);
        if (!req.write(pbi::msg::make_example<pbi::msg::TaskRequest>(seed)) ||
            !st.write(pbi::msg::make_example<pbi::msg::PrimitiveStatus>(seed)) ||
            !map.write(pbi::msg::make_example<pbi::msg::GridMap>(seed))) {
            std::fprintf(stderr, "pbi-test-record-pub: write failed\n");
            return 1;
        }
    }
    if (!req.wait_for_acknowledgments(20s) || !st.wait_for_acknowledgments(20s) || !map.wait_for_acknowledgments(20s)) {
        std::fprintf(stderr, "pbi-test-record-pub: not acknowledged within 20 s\n");
        return 1;
    }
    std::printf("published\n");
    std::fflush(stdout);
    return 0;
}
