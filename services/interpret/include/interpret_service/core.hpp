// pbi-interpret's logic, without DDS: the interpreter (common/interpretation), the program
// library's keeper and intention recognition (intention::MonitorSeam), and the routes
// between them, all by plain calls on the service loop's thread.
//
// Reads (handle()):
//   SpeechEvent, GestureEvent    -> the interpreter
//   ProgramCommand               -> the keeper (the arbiter's recording, a GUI, `pbi program`)
//   ArbitrationStatus            -> the interpreter (adjustments) and the seam (executions)
//   RobotState, PrimitiveStatus  -> the seam (only with intention on)
//   Suggestion                   -> the interpreter ("yes"/"no" answer the newest): a GUI's
//                                   or another process's; this one's own reach it directly
//   SuggestionResponse           -> the seam: a GUI's; the interpreter's own reach it directly
// Writes (Outputs, one writer per topic): TaskRequest (the interpreter's for the user, the
// seam's for an accepted suggestion), Interpretation (all three's lines), SuggestionResponse,
// Suggestion, IntentionTrellis, Program (the library).
// Routes:
//   interpreter request        -> written, then the seam's on_user_request (user activity)
//   interpreter answer "yes"   -> written, then the seam's on_response once the interpreter
//                                 has returned (its "accepted suggestion" line goes first)
//   interpreter save_program   -> the keeper at once (the adjustments kept as a revision),
//                                 then the seam's on_library
//   keeper change              -> the seam's on_library
//   seam suggestion            -> written, then the interpreter's on_suggestion
// A process reads its own samples of a topic it also writes: the Suggestions and
// SuggestionResponses written here are noted (Echoes), and the same sample read back is
// passed over, so each reaches the interpreter or the seam once.
// Before the first sample (start()): every stored program on the library topic, the seam
// given the library and its models restored from their file.
// Not thread-safe: one thread calls it.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <pbi_idl/pbi.h>

#include "intention/monitor_seam.hpp"
#include "interpret_service/config.hpp"
#include "interpretation/interpreter.hpp"
#include "interpretation/library_keeper.hpp"
#include "store/library.hpp"

namespace pbi::interpret_service {

// Everything pbi-interpret reads, in the one order it arrived (fusion depends on it: "go"
// then a Waive is one request, the Waive before the words another).
using Inbound = std::variant<msg::SpeechEvent, msg::GestureEvent, msg::Suggestion, msg::ProgramCommand,
                             msg::ArbitrationStatus, msg::RobotState, msg::PrimitiveStatus, msg::SuggestionResponse>;

// What the process wrote on a topic it also reads, until it is read back: a sample read
// that equals one of them is the process's own (the newest `keep` are remembered).
template <class T>
class Echoes {
public:
    explicit Echoes(std::size_t keep = 256) : keep_(keep) {}
    void wrote(const T& sample)
    {
        written_.push_back(sample);
        if (written_.size() > keep_) {
            written_.pop_front();
        }
    }
    // Whether `sample` is one written here (then forgotten: it comes back once).
    bool echo(const T& sample)
    {
        for (auto it = written_.begin(); it != written_.end(); ++it) {
            if (*it == sample) {
                written_.erase(it);
                return true;
            }
        }
        return false;
    }
    std::size_t waiting() const { return written_.size(); }

private:
    const std::size_t keep_;
    std::deque<T> written_;
};

class Core {
public:
    // One writer per topic; each call is one sample.
    class Outputs {
    public:
        virtual ~Outputs() = default;
        virtual void request(const msg::TaskRequest& r) = 0;                        // pbi/task/request
        virtual void interpretation(const msg::Interpretation& i) = 0;              // pbi/interpretation
        virtual void suggestion_response(const msg::SuggestionResponse& r) = 0;     // pbi/intention/response
        virtual void suggestion(const msg::Suggestion& s) = 0;                      // pbi/intention/suggestion
        virtual void trellis(const msg::IntentionTrellis& t) = 0;                   // pbi/intention/trellis
        virtual void program(const msg::Program& p) = 0;                            // pbi/program/library
        virtual void program_removed(const std::string& name) = 0;                  // its instance disposed
        // Before a library change is reported: what was written on pbi/program/library
        // has reached its readers (within a bound).
        virtual void settle() = 0;
    };
    // Wall time, ns since the epoch.
    using Clock = std::function<int64_t()>;

    // `library` and `out` are borrowed for the core's lifetime. `id_prefix` starts every id
    // it makes (unique per process). The seam exists when config.intention is set.
    Core(const InterpretConfig& config, interpretation::Semantics semantics, store::ProgramLibrary& library,
         Outputs& out, const std::string& id_prefix, Clock clock = intention::MonitorSeam::system_wall_ns);
    Core(const Core&) = delete;
    Core& operator=(const Core&) = delete;

    // The library on its topic, the seam's library and models (restore()).
    void start();
    // One sample as read from the bus, at `now_ns` (wall).
    void handle(const Inbound& item, int64_t now_ns);
    // The interpreter's waiting utterances and the seam's late runs.
    void tick(int64_t now_ns);
    // When tick() next has work (INT64_MAX: nothing waits).
    int64_t next_deadline() const { return interp_.next_deadline(); }

    // Whether the seam wants pbi/robot/state and pbi/primitive/status (intention on).
    bool wants_robot_samples() const { return seam_ != nullptr; }
    const interpretation::Interpreter& interpreter() const { return interp_; }
    const intention::MonitorSeam* seam() const { return seam_.get(); }
    const store::ProgramLibrary& library() const { return keeper_.library(); }

private:
    // The interpreter's and the keeper's outputs (interpretation::Outputs, LibraryOutputs).
    class InterpreterPort : public interpretation::Outputs, public interpretation::LibraryOutputs {
    public:
        explicit InterpreterPort(Core& core) : core_(core) {}
        void request(const msg::TaskRequest& r) override;
        void interpretation(const msg::Interpretation& i) override { core_.out_.interpretation(i); }
        void suggestion_response(const msg::SuggestionResponse& r) override;
        void save_program(const msg::Program& p) override { core_.keep(p); }
        void program(const msg::Program& p) override { core_.out_.program(p); }
        void program_removed(const std::string& name) override { core_.out_.program_removed(name); }
        void settle() override { core_.out_.settle(); }

    private:
        Core& core_;
    };
    // The seam's outputs.
    class SeamPort : public intention::SeamOutputs {
    public:
        explicit SeamPort(Core& core) : core_(core) {}
        void trellis(const msg::IntentionTrellis& t) override { core_.out_.trellis(t); }
        void suggestion(const msg::Suggestion& s) override;
        void request(const msg::TaskRequest& r) override { core_.out_.request(r); }
        void interpretation(const msg::Interpretation& i) override { core_.out_.interpretation(i); }

    private:
        Core& core_;
    };

    void keep(const msg::Program& p);
    void library_changed();
    // The interpreter's answers, to the seam after the interpreter's call returned.
    void pass_answers();

    Outputs& out_;
    const Clock clock_;
    const std::string prefix_;
    InterpreterPort interp_port_{*this};
    SeamPort seam_port_{*this};
    interpretation::Interpreter interp_;
    interpretation::LibraryKeeper keeper_;
    std::unique_ptr<intention::MonitorSeam> seam_;  // null: intention off
    Echoes<msg::Suggestion> own_suggestions_;
    Echoes<msg::SuggestionResponse> own_responses_;
    std::vector<msg::SuggestionResponse> answers_;  // the interpreter's, not yet given to the seam
    uint64_t kept_ = 0;
};

}  // namespace pbi::interpret_service
