#include "bus_adapter.hpp"

#include <pbi_idl/pbi_finite.hpp>
#include <spdlog/spdlog.h>

#include "app/refusals.hpp"

namespace pbi::display_service {

Worker::Worker(std::size_t limit) : limit_(limit), thread_([this] { run(); }) {}

Worker::~Worker()
{
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
}

void Worker::push(std::function<void()> job)
{
    {
        std::lock_guard lock(mutex_);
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
    cv_.notify_one();
}

void Worker::push_latest(const std::string& slot, std::function<void()> job)
{
    {
        std::lock_guard lock(mutex_);
        auto [it, fresh] = latest_.try_emplace(slot, std::move(job));
        if (!fresh) {
            it->second = std::move(job);  // the waiting entry will run the newest
            return;
        }
        jobs_.emplace_back(slot, nullptr);
    }
    cv_.notify_one();
}

std::size_t Worker::dropped() const
{
    std::lock_guard lock(mutex_);
    return dropped_;
}

void Worker::run()
{
    for (;;) {
        std::function<void()> job;
        {
            std::unique_lock lock(mutex_);
            cv_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
            if (stop_) {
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
}

BusOutputs::BusOutputs(bus::Participant& p)
    : task_(p.publisher(bus::topics::kTaskRequest)), program_(p.publisher(bus::topics::kProgramCommand)),
      response_(p.publisher(bus::topics::kSuggestionResponse))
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

void BusOutputs::task(const msg::TaskRequest& r)
{
    spdlog::info("task robot_id={} task={} request_id={} priority={}", r.robot_id(), r.task(), r.request_id(), r.priority());
    check(task_.write(r), bus::topics::kTaskRequest.name);
}

void BusOutputs::program(const msg::ProgramCommand& c)
{
    spdlog::info("program command_id={} name={} primitives={}", c.command_id(), c.target().name(), c.target().primitives().size());
    check(program_.write(c), bus::topics::kProgramCommand.name);
}

void BusOutputs::response(const msg::SuggestionResponse& r)
{
    spdlog::info("response robot_id={} suggestion_id={} answer={} responder={}", r.robot_id(), r.suggestion_id(),
                 r.answer() == msg::SUGGESTION_ACCEPT ? "accept" : "decline", r.responder());
    check(response_.write(r), bus::topics::kSuggestionResponse.name);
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

// Subscribes `topic`; each valid sample is copied into a job calling (core.*handle)(sample).
// `latest` keys the job by the sample's robot, so only the newest waits.
template <class T, class Key>
std::shared_ptr<void> subscribe(bus::Participant& p, const bus::Topic<T>& topic, Worker& worker,
                                display::DisplayCore& core, void (display::DisplayCore::*handle)(const T&), Key key)
{
    auto sub = p.subscriber(topic, [&worker, &core, handle, key, name = std::string(topic.name)](const T& s,
                                                                                            const bus::SampleInfo& info) {
        // A sample with a NaN or infinite field never reaches the browsers: refused, counted.
        static app::Refusals refusals;
        if (!info.valid_data || refusals.non_finite(name, s)) {
            return;
        }
        auto job = [&core, handle, s] { (core.*handle)(s); };
        if constexpr (std::is_same_v<Key, std::nullptr_t>) {
            worker.push(std::move(job));
        } else {
            worker.push_latest(name + '\n' + key(s), std::move(job));
        }
    });
    return std::make_shared<bus::Subscriber<T>>(std::move(sub));
}

}  // namespace

BusInputs::BusInputs(bus::Participant& p, display::DisplayCore& core, Worker& worker, Worker& ghosts)
{
    using C = display::DisplayCore;
    namespace t = bus::topics;
    auto by_robot = [](const auto& s) { return s.robot_id(); };
    subs_.push_back(subscribe(p, t::kRobotState, worker, core, &C::on_robot_state, by_robot));
    subs_.push_back(subscribe(p, t::kTrellis, worker, core, &C::on_trellis, by_robot));
    subs_.push_back(subscribe(p, t::kRobotMap, worker, core, &C::on_map, by_robot));
    subs_.push_back(subscribe(p, t::kRobotPath, worker, core, &C::on_path, by_robot));
    subs_.push_back(subscribe(p, t::kTaskStatus, worker, core, &C::on_task_status, by_robot));
    subs_.push_back(subscribe(p, t::kRobotCapabilities, worker, core, &C::on_capabilities, nullptr));
    subs_.push_back(subscribe(p, t::kPrimitiveStatus, worker, core, &C::on_primitive_status, nullptr));
    subs_.push_back(subscribe(p, t::kSpeech, worker, core, &C::on_speech, nullptr));
    subs_.push_back(subscribe(p, t::kGesture, worker, core, &C::on_gesture, nullptr));
    subs_.push_back(subscribe(p, t::kInterpretation, worker, core, &C::on_interpretation, nullptr));
    subs_.push_back(subscribe(p, t::kProgramLibrary, worker, core, &C::on_program, nullptr));
    subs_.push_back(subscribe(p, t::kSuggestion, ghosts, core, &C::on_suggestion, by_robot));
    subs_.push_back(subscribe(p, t::kSuggestionResponse, worker, core, &C::on_response, nullptr));
}

}  // namespace pbi::display_service
