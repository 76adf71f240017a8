// intention::Monitor: the online interface pbi-interpret drives (thesis 6: modelling,
// update, recognition, suggestion). Plain structs only, no DDS: programs are given as
// pbi::msg::PrimitiveCall lists (the fastddsgen value type of pbi_idl, so the service
// passes Program.primitives() through unchanged); everything else is defined here and the
// service's bus adapter maps it to IntentionTrellis / Suggestion.
//
// Inputs
//   set_program / remove_program / set_library   the program library (name -> primitives)
//   program_started(name, t)                      the user (or an accepted suggestion) ran it
//   program_ended(name, execution)                it finished; the execution's poses and
//                                                 per-primitive spans build lambda_p (first
//                                                 execution) or update it (eqs. 11-13)
//   observe(observation)                          every robot pose as it comes, any rate
//   decline(id) / accept(id) / user_activity()    the user's answers and other commands
// Output of observe(), once per 5 Hz tick: a Trellis (labels "s00", "<program>/<k>",
// log delta per state, best state) and, sometimes, a Suggestion.
//
// Suggestion rule: the best state lies in program P, on one of P's primitives (not its
// start or end state) at index min_state or later; P is not running; P's share of the normalised tokens (the
// confidence) is at least min_confidence; and P has held the best state for
// min_steps consecutive ticks. A suggestion is issued once for such an episode and again
// (same id) whenever the matched primitive advances; the episode ends when other states
// have held the best state for min_steps ticks, at user_activity() or at a program
// start (a later suggestion of P gets a new id). decline(id) suppresses P until the
// user does something else: user_activity(), any program start or end, or another state
// (another program or s00) being the best for min_steps ticks.
//
// Models: a program gets a model from its first execution; a change of its primitive
// list drops the model (its states no longer exist). Programs without a model are not in
// the network. The network is rebuilt (tokens reset to s00) when a model changes.
//
// Not thread-safe: call it from one thread (the service's own).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "intention/model.hpp"
#include "intention/network.hpp"

namespace pbi::intention {

struct MonitorConfig {
    double sample_period = 0.2;   // s: recognition runs at 5 Hz (thesis 6.2), whatever the pose rate
    int min_steps = 10;           // ticks a program must hold the best state before it is suggested
    double min_confidence = 0.5;  // 0..1, the program's share of the tokens
    // The primitive (0-based) that must be under way before a program is suggested: 1 =
    // the user has done the first one. Every program starts from home, so the first
    // primitives look alike (pbi-bench-intention: with 0, most first suggestions name the
    // wrong program).
    uint32_t min_state = 1;
    ModelOptions model;           // floors of the densities
    NetworkOptions network;
};

// One tick of recognition.
struct Trellis {
    uint64_t frame = 0;
    double t = 0;
    std::shared_ptr<const std::vector<std::string>> labels;  // shared by every tick of one network
    std::vector<double> log_scores;                           // ln delta_t(i), floored at ln(epsilon)
    std::size_t best = 0;
    std::string best_label;
};

struct Suggestion {
    std::string id;               // "<program>#<n>"
    std::string program;
    uint32_t state = 0;           // index of the primitive under way (0-based)
    double confidence = 0;        // 0..1
    std::vector<msg::PrimitiveCall> remaining;  // that primitive and the ones after it
};

struct Tick {
    Trellis trellis;
    std::optional<Suggestion> suggestion;
};

class Monitor {
public:
    explicit Monitor(MonitorConfig config = {});

    // Adds or replaces a program; a different primitive list drops its model.
    void set_program(const std::string& name, std::vector<msg::PrimitiveCall> primitives);
    void remove_program(const std::string& name);
    // Replaces the whole library (programs not in it are removed).
    void set_library(const std::map<std::string, std::vector<msg::PrimitiveCall>>& library);

    // Errors: an unknown program.
    Expected<bool> program_started(const std::string& name, double t);
    // Where the spans of an execution come from when the caller does not collect them:
    // primitive `index` (0-based) of the running program started / ended at t (from the
    // arbiter's PrimitiveStatus: first RUNNING, then SUCCEEDED or FAILED). program_ended
    // with an execution without spans uses these. Errors: the program is not running, the
    // index is out of range.
    Expected<bool> primitive_started(const std::string& name, std::size_t index, double t);
    Expected<bool> primitive_ended(const std::string& name, std::size_t index, double t);
    // The program stopped before its end (preempted, cancelled): nothing is learnt.
    void program_aborted(const std::string& name);
    // Builds or updates the program's model from `execution`; when its poses are empty
    // the monitor uses the 5 Hz observations it saw since program_started, when its
    // actions are empty the spans given to primitive_started/ended. Errors (the
    // model is unchanged, the program is no longer running): an unknown program, a bad
    // execution (see ProgramModel::build).
    Expected<bool> program_ended(const std::string& name, Execution execution);

    // A robot pose; returns a Tick when it starts a new 5 Hz period. A non-finite pose
    // or one older than the last is ignored (nullopt).
    std::optional<Tick> observe(const Observation& o);

    void decline(const std::string& suggestion_id);
    // The suggested program is being run on the user's behalf: it is not suggested again
    // until the episode ends (program_started usually follows).
    void accept(const std::string& suggestion_id);
    void user_activity();
    // Tokens back to s00 and the suggestion episode forgotten, models kept: for a jump of
    // the pose (a relocalisation, a new simulation) that no motion explains.
    void reset_recognition();

    const ProgramModel* model(const std::string& name) const;
    // Every model, in name order (to save them with store.hpp's save_models).
    std::vector<const ProgramModel*> models() const;
    // Puts back a model loaded from a file. Errors: its program is not in the library, or
    // the library's primitives differ from the model's (the model is then not used).
    Expected<bool> restore_model(ProgramModel model);
    const Network& network() const { return *network_; }
    bool running(const std::string& name) const;

private:
    struct Entry {
        std::vector<msg::PrimitiveCall> primitives;
        std::optional<ProgramModel> model;
        bool running = false;
        double started = 0;
        std::vector<ActionSpan> spans;  // from primitive_started / primitive_ended
    };
    void rebuild();
    void clear_suppression();

    const MonitorConfig config_;
    std::map<std::string, Entry> programs_;
    std::unique_ptr<Network> network_;
    std::shared_ptr<const std::vector<std::string>> labels_;
    std::vector<Observation> recent_;  // 5 Hz observations while any program runs
    bool have_tick_ = false;
    int64_t last_tick_ = 0;
    double last_t_ = 0;
    uint64_t frame_ = 0;
    int best_program_ = -2;   // program index of the best state (-1 s00), -2 none yet
    int run_length_ = 0;
    std::string episode_program_;   // program suggested in this episode
    uint32_t episode_state_ = 0;
    int episode_other_ = 0;         // ticks something else held the best state in the episode
    std::string episode_id_;
    uint64_t suggestions_ = 0;
    std::string declined_;          // suppressed program
    int other_run_ = 0;             // ticks something else held the best state since the decline
};

}  // namespace pbi::intention
