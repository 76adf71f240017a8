#include "heartbeats.hpp"

#include "succeeded.hpp"

#include "messages.hpp"

namespace pbi::testing {

Heartbeats::Heartbeats(bus::Publisher<msg::ArbitrationStatus>& out, const std::string& robot,
                       const std::string& request)
    : out_(out), thread_([this, beat = heartbeat(robot, request)] { run(beat); })
{
}

Heartbeats::~Heartbeats() { stop(); }

void Heartbeats::stop()
{
    {
        std::lock_guard lock(m_);
        beating_ = false;
    }
    cv_.notify_all();
    if (thread_.joinable()) {
        thread_.join();
    }
}

void Heartbeats::run(msg::ArbitrationStatus beat)
{
    std::unique_lock lock(m_);
    while (beating_) {
        EXPECT_TRUE(succeeded(out_.write(beat)));
        cv_.wait_for(lock, kPeriod, [&] { return !beating_; });
    }
}

}  // namespace pbi::testing
