// The flood of pbi-bench-overload, also beside pbi-bench-reflex's stops: low-priority
// Vacuum requests for one robot from the source kFlooder, and pointing gestures of the
// user kFlooder, each at its own rate a second (0: as fast as the writer goes), from two
// threads until stop() (or destruction). Counts the samples the middleware took.
//
//   bench::Flood flood(requests, gestures, "cye", 5000, 5000);
//   ...
//   flood.stop();  // flood.requests(), flood.gestures()
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <pbi_idl/parameters.hpp>

#include "bus/bus.hpp"
#include "messages.hpp"

namespace pbi::bench {

inline constexpr const char* kFlooder = "flooder";  // the flood's source and user

class Flood {
public:
    Flood(bus::Publisher<msg::TaskRequest>& requests, bus::Publisher<msg::GestureEvent>& gestures, const std::string& robot,
          double request_rate, double gesture_rate)
    {
        threads_.emplace_back([this, &requests, robot, request_rate] {
            const msg::Parameter off = msg::word_parameter("state", "off");
            paced(request_rate, [&](uint64_t n) {
                return static_cast<bool>(requests.write(testing::task_request("flood-" + std::to_string(n), "Vacuum")
                                                            .robot(robot)
                                                            .priority(1)
                                                            .primitives({msg::primitive_call("Vacuum", {off})})
                                                            .source(kFlooder)));
            }, requests_);
        });
        threads_.emplace_back([this, &gestures, gesture_rate] {
            msg::GestureEvent g;
            g.user_id(kFlooder);
            g.symbol("PTI");
            g.score(-1);
            g.parameters({msg::point_parameter("target", 1.0, 1.0)});
            paced(gesture_rate, [&](uint64_t n) {
                const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count();
                g.event_id("g-" + std::to_string(n));
                g.start_time(now - 300'000'000);
                g.end_time(now);
                return static_cast<bool>(gestures.write(g));
            }, gestures_);
        });
    }
    ~Flood() { stop(); }
    Flood(const Flood&) = delete;
    Flood& operator=(const Flood&) = delete;

    void stop()
    {
        quit_ = true;
        for (auto& t : threads_) {
            if (t.joinable()) t.join();
        }
    }
    uint64_t requests() const { return requests_; }
    uint64_t gestures() const { return gestures_; }

private:
    void paced(double rate, const std::function<bool(uint64_t)>& write, std::atomic<uint64_t>& taken)
    {
        auto next = std::chrono::steady_clock::now();
        for (uint64_t n = 0; !quit_; ++n) {
            if (write(n)) taken++;
            if (rate > 0) {
                next += std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate));
                std::this_thread::sleep_until(next);
            }
        }
    }

    std::atomic<bool> quit_{false};
    std::atomic<uint64_t> requests_{0}, gestures_{0};
    std::vector<std::thread> threads_;  // last: they use the members above
};

}  // namespace pbi::bench
