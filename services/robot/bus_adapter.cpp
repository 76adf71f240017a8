#include "bus_adapter.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include <spdlog/spdlog.h>

namespace pbi::robot_service {

Inbox::Inbox() : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC))
{
    if (fd_ < 0) {
        throw std::system_error(errno, std::generic_category(), "eventfd");
    }
}

Inbox::~Inbox()
{
    ::close(fd_);
}

void Inbox::push(Inbound item)
{
    {
        std::lock_guard lock(mutex_);
        items_.push_back(std::move(item));
    }
    const uint64_t one = 1;
    [[maybe_unused]] const auto n = ::write(fd_, &one, sizeof one);
}

std::deque<Inbound> Inbox::drain()
{
    uint64_t count = 0;
    [[maybe_unused]] const auto n = ::read(fd_, &count, sizeof count);
    std::lock_guard lock(mutex_);
    return std::exchange(items_, {});
}

BusOutputs::BusOutputs(bus::Participant& p)
    : caps_(p.publisher(bus::topics::kRobotCapabilities)), state_(p.publisher(bus::topics::kRobotState)),
      map_(p.publisher(bus::topics::kRobotMap)), status_(p.publisher(bus::topics::kPrimitiveStatus)),
      path_(p.publisher(bus::topics::kRobotPath))
{
}

namespace {
void check(const bus::Status& s, const char* topic)
{
    if (!s) {
        spdlog::warn("write failed topic={} reason=\"{}\"", topic, s.message);
    }
}
}  // namespace

void BusOutputs::capabilities(const msg::RobotCapabilities& c) { check(caps_.write(c), bus::topics::kRobotCapabilities.name); }
void BusOutputs::state(const msg::RobotState& s) { check(state_.write(s), bus::topics::kRobotState.name); }
void BusOutputs::map(const msg::GridMap& m) { check(map_.write(m), bus::topics::kRobotMap.name); }
void BusOutputs::status(const msg::PrimitiveStatus& s) { check(status_.write(s), bus::topics::kPrimitiveStatus.name); }

void BusOutputs::path(const msg::RobotPath& p) { check(path_.write(p), bus::topics::kRobotPath.name); }

void BusOutputs::flush(std::chrono::milliseconds timeout)
{
    if (status_.matched() > 0) {
        status_.wait_for_acknowledgments(timeout);
    }
}

}  // namespace pbi::robot_service
