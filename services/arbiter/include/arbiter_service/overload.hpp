// pbi-arbiter under a flood of task requests. No DDS: the bus adapter and the service
// loop (service.hpp) call it, the tests drive it directly.
//
// Where a request goes: classify() picks its inbox lane on the middleware thread, from
// the newest status of its robot (note_status()):
//   kStop       a Stop (TASK_EXECUTE of task "Stop") or a TASK_CANCEL: drained first;
//   kOutranking a TASK_EXECUTE / TASK_EXECUTE_PROGRAM above every task of its robot (an
//               idle robot has none): it would run at once, so it does not wait behind
//               requests that would only queue; a robot the arbiter has published no
//               status for (unknown, or an invented id) is not trusted with this lane;
//               also programming control (start, stop), in order with the Gotos after it;
//   kOrdinary   everything else, behind the robot's statuses and capabilities.
// Every lane is bounded (the Inbox refuses a push onto a full lane); within_rate() limits
// each source to request_rate requests a second per robot before the inbox (a flood of
// tiny tasks would otherwise keep the arbiter and the robot busy running them); admit()
// bounds the suspended + queued tasks per robot. A request refused by either is counted here
// (refused()), logged at most once a second (log_due()), and answered: take_answers()
// hands the loop, per robot and source, the newest refused request and how many, for an
// ArbitrationStatus whose last decision is ARBITRATION_REJECT with that request id (the
// loop answers robots it knows; one it does not is not given a status of its own). So
// a requester sees its refusal, and a flooding source's refusals cost one answer per
// period rather than one each.
//
// Counts: every TaskRequest that reaches a subscriber is either non-finite (app::Refusals),
// dropped at the inbox (kInboxFull), refused by admit() (kQueueFull), or accepted (handed
// to the Arbiter, which decides it: start, queue, preempt, override or reject):
// received() == accepted() + dropped() + refused() + non-finite.
//
// Thread-safe: classify(), note_received(), refuse() from any thread; the rest from the loop.
#pragma once

#include <atomic>
#include <chrono>
#include <climits>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

namespace pbi::arbiter_service {

// A TASK_EXECUTE or TASK_EXECUTE_PROGRAM; a TASK_EXECUTE of task "Stop"; a Stop or a
// TASK_CANCEL (each drops every task of its robot).
bool is_execute(const msg::TaskRequest& r);
bool is_stop_task(const msg::TaskRequest& r);
bool drops_every_task(const msg::TaskRequest& r);

enum class Lane : std::size_t { kStop = 0, kOutranking = 1, kService = 2, kOrdinary = 3 };
enum class Refusal { kInboxFull, kQueueFull, kRate, kOvertaken };

struct OverloadConfig {
    std::size_t stop_lane = 1024;       // Stops and cancels waiting in the inbox, at most
    std::size_t outranking_lane = 1024; // requests above every task of their robot, at most
    std::size_t service_lane = 16384;   // robot statuses, capabilities, programs, at most
    std::size_t request_lane = 2048;    // other requests waiting in the inbox, at most
    std::size_t max_pending = 256;      // suspended + queued tasks per robot (0: no bound)
    double request_rate = 50;           // requests a second per source, Stops and cancels aside (0: no limit)
    double request_burst = 200;         // requests a source may send at once
    double robot_request_rate = 200;    // requests a second per robot from all sources together,
                                        // Stops and cancels aside (0: no limit): a flood under
                                        // many source names
    double robot_request_burst = 400;
    double answer_period = 0.1;         // s: at most one refusal answer per robot and source per period
};

// One ArbitrationStatus's worth of refusal: the newest refused request of a source.
struct Answer {
    std::string robot_id;
    std::string source;
    std::string request_id;  // the newest refused
    uint64_t count = 0;      // refused since the last answer for this robot and source
    Refusal why = Refusal::kQueueFull;
    std::string reason;      // for last_reason
};

class Overload {
public:
    explicit Overload(OverloadConfig config);

    // The lane for `r` (any thread).
    Lane classify(const msg::TaskRequest& r) const;
    // The robot's newest status, as published: its task load and top priority (loop thread;
    // classify() sees it from then on).
    void note_status(const msg::ArbitrationStatus& s);
    // Whether `r` goes to the arbiter (loop thread). Refused (counted, answered): a
    // TASK_EXECUTE or TASK_EXECUTE_PROGRAM that is not a Stop and does not outrank every
    // task of a robot with max_pending or more suspended + queued tasks. The load counts
    // the newest status plus every request admitted since (a bound, not a guess: admitted
    // requests that started or were rejected only make it err towards refusing).
    bool admit(const msg::TaskRequest& r);
    // Whether `r` is within its source's rate and its robot's (token buckets per robot and
    // source, and per robot; Stops and cancels always are); false: refused as kRate,
    // counted and kept for an answer (any thread).
    bool within_rate(const msg::TaskRequest& r, std::chrono::steady_clock::time_point now);
    // Counts a refusal of `r` and keeps it for an answer (any thread).
    void refuse(const msg::TaskRequest& r, Refusal why);
    void note_received() { received_.fetch_add(1, std::memory_order_relaxed); }

    // Answers due (each robot and source at most once per answer_period), oldest robot first.
    std::vector<Answer> take_answers(std::chrono::steady_clock::time_point now);
    // Whether a summary line is due (the first refusal, then at most one a second); when it
    // is, the next call returns false until a second has passed.
    bool log_due(std::chrono::steady_clock::time_point now);

    uint64_t received() const { return received_.load(std::memory_order_relaxed); }
    uint64_t accepted() const { return accepted_; }
    uint64_t dropped() const;  // kInboxFull
    uint64_t refused() const;  // kQueueFull and kRate
    uint64_t rate_limited() const;  // kRate
    const OverloadConfig& config() const { return config_; }

private:
    struct Load {
        std::size_t pending = 0;  // suspended + queued at the newest status, plus admitted since
        long top = LONG_MIN;      // the highest priority of its tasks, or of an admitted outranking request
    };
    struct Bucket {
        double tokens = -1;  // the allowance (< 0: not started)
        std::chrono::steady_clock::time_point refilled{};
        // Refills at `rate` up to `burst` and takes one token if there is one.
        bool take(double rate, double burst, std::chrono::steady_clock::time_point now);
    };
    struct Kept {
        std::string request_id;
        uint64_t count = 0;
        Refusal why = Refusal::kQueueFull;
        std::chrono::steady_clock::time_point last_answer{};
        bool robot_rate = false;  // the newest kRate refusal was the robot's rate, not the source's
        Bucket rate;              // the source's
    };
    // The entry of r's robot and source (nullptr: too many robots); mutex_ held.
    Kept* kept(const msg::TaskRequest& r);
    std::string reason(const Kept& k, const std::string& source) const;

    static constexpr std::size_t kMaxSourcesPerRobot = 32;  // beyond: kept under source "*"
    static constexpr std::size_t kMaxRobots = 4096;         // robots tracked; beyond: counted, not answered

    const OverloadConfig config_;
    std::map<std::string, Load> load_;  // by robot; loop thread
    uint64_t accepted_ = 0;             // loop thread
    std::atomic<uint64_t> received_{0};
    mutable std::mutex mutex_;
    std::map<std::string, long> top_;                          // guarded by mutex_: classify()'s view
    std::map<std::string, std::map<std::string, Kept>> kept_;  // robot -> source; guarded by mutex_
    std::map<std::string, Bucket> robot_rate_;                 // by robot (the robots in kept_); guarded by mutex_
    uint64_t dropped_ = 0, refused_ = 0, rate_limited_ = 0;     // guarded by mutex_
    std::chrono::steady_clock::time_point last_log_{};         // loop thread
    uint64_t logged_at_ = 0;                                    // refusals at the last log line; loop thread
};

const char* to_string(Refusal r);

}  // namespace pbi::arbiter_service
