#include "display_service/bus_adapter.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <system_error>
#include <type_traits>

#include <pbi_idl/pbi_finite.hpp>
#include <spdlog/spdlog.h>

#include "app/entry_gate.hpp"
#include "app/log.hpp"

namespace pbi::display_service {

namespace {

int make_eventfd()
{
    const int fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (fd < 0) {
        throw std::system_error(errno, std::generic_category(), "eventfd");
    }
    return fd;
}

}  // namespace

JobQueue::JobQueue(std::size_t limit) : limit_(limit), fd_(make_eventfd()) {}

JobQueue::~JobQueue() { ::close(fd_); }

void JobQueue::wake()
{
    const uint64_t one = 1;
    [[maybe_unused]] const auto n = ::write(fd_, &one, sizeof one);
}

void JobQueue::push(std::function<void()> job)
{
    bool was_empty = false;
    {
        std::lock_guard lock(mutex_);
        was_empty = jobs_.empty();
        jobs_.emplace_back("", std::move(job));
        if (jobs_.size() > limit_) {
            for (auto it = jobs_.begin(); it != jobs_.end(); ++it) {
                if (it->first.empty()) {
                    jobs_.erase(it);
                    ++dropped_;
                    break;
                }
            }
        }
    }
    if (was_empty) {
        wake();
    }
}

void JobQueue::push_latest(const std::string& slot, std::function<void()> job)
{
    bool was_empty = false;
    {
        std::lock_guard lock(mutex_);
        auto [it, fresh] = latest_.try_emplace(slot, std::move(job));
        if (!fresh) {
            it->second = std::move(job);  // the waiting entry will run the newest
            return;
        }
        was_empty = jobs_.empty();
        jobs_.emplace_back(slot, nullptr);
    }
    if (was_empty) {
        wake();
    }
}

std::size_t JobQueue::dropped() const
{
    std::lock_guard lock(mutex_);
    return dropped_;
}

void JobQueue::run(std::size_t limit)
{
    uint64_t count = 0;
    [[maybe_unused]] const auto n = ::read(fd_, &count, sizeof count);
    for (std::size_t done = 0; done < limit; ++done) {
        std::function<void()> job;
        {
            std::lock_guard lock(mutex_);
            if (jobs_.empty()) {
                return;
            }
            auto [slot, j] = std::move(jobs_.front());
            jobs_.pop_front();
            if (slot.empty()) {
                job = std::move(j);
            } else {
                auto it = latest_.find(slot);
                job = std::move(it->second);
                latest_.erase(it);
            }
        }
        try {
            job();
        } catch (const std::exception& e) {
            spdlog::warn("sample not shown reason=\"{}\"", e.what());
        }
    }
    std::lock_guard lock(mutex_);
    if (!jobs_.empty()) {
        wake();
    }
}

Worker::Worker(JobQueue& queue) : queue_(queue), stop_(make_eventfd()), thread_([this] { run(); }) {}

Worker::~Worker()
{
    const uint64_t one = 1;
    [[maybe_unused]] const auto n = ::write(stop_, &one, sizeof one);
    thread_.join();
    ::close(stop_);
}

void Worker::run()
{
    pollfd fds[2] = {{stop_, POLLIN, 0}, {queue_.fd(), POLLIN, 0}};
    for (;;) {
        if (::poll(fds, 2, -1) < 0) {
            if (errno == EINTR) {
                continue;
            }
            spdlog::error("ghost worker stopped reason=\"poll: {}\"", std::generic_category().message(errno));
            return;
        }
        if (fds[0].revents & POLLIN) {
            return;
        }
        if (fds[1].revents & POLLIN) {
            queue_.run(1);
        }
    }
}

BusOutputs::BusOutputs(bus::Participant& p)
    : task_(p.publisher(bus::topics::kTaskRequest)), program_(p.publisher(bus::topics::kProgramCommand)),
      response_(p.publisher(bus::topics::kSuggestionResponse))
{
}

void BusOutputs::task(const msg::TaskRequest& r)
{
    spdlog::info("task robot_id={} task={} request_id={} priority={}", r.robot_id(), r.task(), r.request_id(), r.priority());
    app::warn_if_failed(task_.write(r), bus::topics::kTaskRequest.name);
}

void BusOutputs::program(const msg::ProgramCommand& c)
{
    spdlog::info("program command_id={} name={} primitives={}", c.command_id(), c.target().name(), c.target().primitives().size());
    app::warn_if_failed(program_.write(c), bus::topics::kProgramCommand.name);
}

void BusOutputs::response(const msg::SuggestionResponse& r)
{
    spdlog::info("response robot_id={} suggestion_id={} answer={} responder={}", r.robot_id(), r.suggestion_id(),
                 r.answer() == msg::SUGGESTION_ACCEPT ? "accept" : "decline", r.responder());
    app::warn_if_failed(response_.write(r), bus::topics::kSuggestionResponse.name);
}

void BusOutputs::flush(std::chrono::milliseconds timeout)
{
    if (task_.matched() > 0) {
        task_.wait_for_acknowledgments(timeout);
    }
    if (program_.matched() > 0) {
        program_.wait_for_acknowledgments(timeout);
    }
    if (response_.matched() > 0) {
        response_.wait_for_acknowledgments(timeout);
    }
}

namespace {

// What a subscription's EntryGate pushes into: a job calling (core.*handle)(sample) on
// `queue`. A `key` (the sample's robot) makes it drop-to-latest, so only the newest of
// that robot waits; nullptr queues every sample.
template <class T, class Key>
class CoreFeed {
public:
    CoreFeed(DisplayCore& core, void (DisplayCore::*handle)(const T&), JobQueue& queue, std::string topic, Key key)
        : core_(core), handle_(handle), queue_(queue), topic_(std::move(topic)), key_(std::move(key))
    {
    }
    bool push(const T& sample, std::size_t /*lane*/)
    {
        auto job = [&core = core_, handle = handle_, sample] { (core.*handle)(sample); };
        if constexpr (std::is_same_v<Key, std::nullptr_t>) {
            queue_.push(std::move(job));
        } else {
            queue_.push_latest(topic_ + '\n' + key_(sample), std::move(job));
        }
        return true;
    }

private:
    DisplayCore& core_;
    void (DisplayCore::*const handle_)(const T&);
    JobQueue& queue_;
    const std::string topic_;
    const Key key_;
};

}  // namespace

template <class T, class Key>
void BusInputs::subscribe(bus::Participant& p, const bus::Topic<T>& topic, JobQueue& queue, DisplayCore& core,
                          void (DisplayCore::*handle)(const T&), Key key, void (DisplayCore::*removed)(const T&))
{
    using Feed = CoreFeed<T, Key>;
    auto feed = std::make_shared<Feed>(core, handle, queue, topic.name, std::move(key));
    auto gate = app::EntryGate<T, Feed>(topic.name, refusals_, *feed);
    bus::Callback<T> on_sample = gate;
    if (removed != nullptr) {
        on_sample = [gate, &queue, &core, removed](const T& s, const bus::SampleInfo& i) {
            if (i.valid_data) {
                gate.admit(s);
            } else {
                queue.push([&core, removed, s] { (core.*removed)(s); });
            }
        };
    }
    subs_.push_back(std::make_shared<bus::Subscriber<T>>(p.subscriber(topic, on_sample)));
    feeds_.push_back(std::move(feed));
}

BusInputs::BusInputs(bus::Participant& p, DisplayCore& core, JobQueue& jobs, JobQueue& ghosts)
{
    using C = DisplayCore;
    namespace t = bus::topics;
    auto by_robot = [](const auto& s) { return s.robot_id(); };
    subscribe(p, t::kRobotState, jobs, core, &C::on_robot_state, by_robot);
    subscribe(p, t::kTrellis, jobs, core, &C::on_trellis, by_robot);
    subscribe(p, t::kRobotMap, jobs, core, &C::on_map, by_robot);
    subscribe(p, t::kRobotPath, jobs, core, &C::on_path, by_robot);
    subscribe(p, t::kTaskStatus, jobs, core, &C::on_task_status, by_robot);
    subscribe(p, t::kRobotCapabilities, jobs, core, &C::on_capabilities, nullptr);
    subscribe(p, t::kPrimitiveStatus, jobs, core, &C::on_primitive_status, nullptr);
    subscribe(p, t::kSpeech, jobs, core, &C::on_speech, nullptr);
    subscribe(p, t::kGesture, jobs, core, &C::on_gesture, nullptr);
    subscribe(p, t::kInterpretation, jobs, core, &C::on_interpretation, nullptr);
    subscribe(p, t::kProgramLibrary, jobs, core, &C::on_program, nullptr, &C::on_program_removed);
    subscribe(p, t::kSuggestion, ghosts, core, &C::on_suggestion, by_robot);
    subscribe(p, t::kSuggestionResponse, jobs, core, &C::on_response, nullptr);
}

}  // namespace pbi::display_service
