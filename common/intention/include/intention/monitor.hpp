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
// Offer rule (OfferRule::kPosterior, the default). Each tick every program's posterior is
// its share of the normalised tokens raised to posterior_power, s00's the garbage's. The
// programs are taken best first into a group until the group's posterior reaches the
// threshold (against the garbage and every other program together) and beats the next
// program alone as clearly (group / (group + next) >= it); the threshold is the members'
// highest: min_posterior, moved by that program's answers. At most max_candidates
// programs, else nothing is offered. The group must hold (sharing a program from tick to
// tick) for hold_ticks while the robot travels min_travel. Each member is offered at the primitive its best state is on: at
// index min_state or later, with the rest worth it (at least min_remaining primitives, or
// min_remaining_share of the program); the best member must qualify, the others are
// dropped when they do not. Never while a program is taught (set_teaching), never a
// running or declined program. One member is a suggestion; several are candidates ("one
// or three?"), best first, and accept(id, program) picks one.
// OfferRule::kBestState is the rule of the first version, kept for comparison: the best
// state lies on one of P's primitives at min_state or later, P's share is at least
// min_confidence, and P has held the best state for min_steps ticks.
// A suggestion is issued once for an episode and again (same id) whenever its candidates
// change or one advances; the episode ends after min_steps ticks without an offer that
// overlaps it, at user_activity() or at a program start (a later one gets a new id).
// decline(id) suppresses its programs until the user does something else:
// user_activity(), any program start or end, or min_steps ticks in which none of them is
// the best program.
//
// Answers teach the thresholds: every decline of a program's offer raises its threshold
// by answer_step in log-odds, every accept lowers it as much, within [-max_lower,
// +max_raise], and the ticks its offers must hold with it (hold_ticks), so a program
// whose early offers are declined is offered later. answers()
// and restore_answers() keep them with the models.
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

enum class OfferRule {
    kPosterior,  // the group of programs whose posterior beats garbage and the rest
    kBestState,  // the first version's: best state, share, held
};

struct MonitorConfig {
    double sample_period = 0.2;   // s: recognition runs at 5 Hz (thesis 6.2), whatever the pose rate
    int min_steps = 10;           // ticks an offer must hold before it is made
    OfferRule rule = OfferRule::kPosterior;
    double min_posterior = 0.8;   // kPosterior: the group against garbage and against the next program
    // The posterior is the share of delta^power: 5 Hz samples are far from independent,
    // so the product of their densities is far too sure of itself. The best state (the
    // Viterbi path) does not change; 1 reads the tokens as they are.
    double posterior_power = 0.2;
    std::size_t max_candidates = 3;
    // m the robot must move while the offer holds: waiting at a primitive's end, turning on
    // the spot, does not tell which of the programs that pass there it will follow.
    double min_travel = 0.5;
    uint32_t min_remaining = 2;   // primitives left, the one under way included ...
    double min_remaining_share = 0.5;  // ... or this share of the program
    double answer_step = 0.7;     // log-odds per answer (a factor 2 in the odds)
    double max_raise = 2.8, max_lower = 1.4;
    double min_confidence = 0.5;  // kBestState: 0..1, the program's share of the tokens
    // The garbage level, calibrated whenever the models change: this quantile of the best
    // arc's a b(o) (Network::max_log_arc) over calibration_size poses spread evenly over
    // the area the programs cover and over all headings. 0: psi of the nearest arc (Figure 16).
    double garbage_quantile = 0.5;
    std::size_t calibration_size = 600;
    // The primitive (0-based) that must be under way before a program is suggested: 1 =
    // the user has done the first one. Every program starts from home, so the first
    // primitives look alike (pbi-bench-intention: with 0, most first suggestions name the
    // wrong program).
    uint32_t min_state = 1;
    ModelOptions model;           // floors of the densities, goal cones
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

struct Candidate {
    std::string program;
    uint32_t state = 0;           // index of the primitive under way (0-based)
    double confidence = 0;        // 0..1, the program's posterior
    std::vector<msg::PrimitiveCall> remaining;  // that primitive and the ones after it
};

struct Suggestion {
    std::string id;               // "<program>#<n>", the program best when the episode began
    std::string program;          // the best candidate's (candidates[0])
    uint32_t state = 0;
    double confidence = 0;
    std::vector<msg::PrimitiveCall> remaining;
    std::vector<Candidate> candidates;  // best first; more than one: the person picks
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
    // The suggested program (`program`, one of the candidates; "" the best) is being run on
    // the user's behalf: it is not suggested again until the episode ends (program_started
    // usually follows).
    void accept(const std::string& suggestion_id, const std::string& program = {});
    void user_activity();
    // While a program is being taught nothing is offered.
    void set_teaching(bool teaching);
    const std::map<std::string, Answers>& answers() const { return answers_; }
    void restore_answers(const std::string& program, Answers a);
    // The posterior threshold of a program's offers now, and the ticks they must hold:
    // min_steps, half as much again per net decline, at least half of it.
    double threshold(const std::string& program) const;
    int hold_ticks(const std::string& program) const;
    // Tokens back to s00 and the suggestion episode forgotten, models kept: for a jump of
    // the pose (a relocalisation, a new simulation) that no motion explains.
    void reset_recognition();

    const ProgramModel* model(const std::string& name) const;
    // Every model, in name order (to save them with store.hpp's save_models).
    std::vector<const ProgramModel*> models() const;
    // Puts back a model loaded from a file. Errors: its program is not in the library, or
    // the library's primitives differ from the model's (the model is then not used).
    Expected<bool> restore_model(ProgramModel model);
    // The network of the current models, its garbage level calibrated for them.
    const Network& network() const
    {
        prepare_network();
        return *network_;
    }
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
    // Builds the network and sets its garbage level once per set of models, when first
    // needed: a library restored model by model at start-up is built and calibrated once,
    // not once a model.
    void prepare_network() const;
    void clear_suppression();
    bool declined(const std::string& program) const;
    void end_episode();
    void answered(const std::string& program, double sign);
    // The offer of this tick, if any (candidates and their states), for either rule.
    std::optional<Suggestion> best_state_offer(int p, const std::string& name);
    std::optional<Suggestion> posterior_offer(const std::vector<double>& log_scores);
    Candidate candidate(std::size_t program, std::size_t best_state, double posterior) const;

    const MonitorConfig config_;
    std::map<std::string, Entry> programs_;
    mutable std::unique_ptr<Network> network_;  // of the current models once built_ (prepare_network)
    mutable std::shared_ptr<const std::vector<std::string>> labels_;
    std::vector<Observation> recent_;  // 5 Hz observations while any program runs
    bool have_tick_ = false;
    int64_t last_tick_ = 0;
    double last_t_ = 0;
    uint64_t frame_ = 0;
    int best_program_ = -2;   // program index of the best state (-1 s00), -2 none yet
    int run_length_ = 0;
    int held_ = 0;                  // ticks the current offer has held (overlapping)
    double held_travel_ = 0;        // m the robot moved meanwhile
    Observation held_from_;
    std::vector<Candidate> held_offer_;
    std::vector<Candidate> episode_;  // what this episode offered last; empty: no episode
    int episode_other_ = 0;         // ticks without an offer overlapping the episode
    std::string episode_id_;
    uint64_t suggestions_ = 0;
    std::vector<std::string> declined_;  // suppressed programs
    int other_run_ = 0;             // ticks none of them was the best program since the decline
    bool teaching_ = false;
    mutable bool built_ = false;          // network_ and labels_ are of the current models
    mutable bool calibrated_ = false;     // the network's level is for its models
    std::vector<double> tempered_;        // posterior_offer's scratch
    std::map<std::string, Answers> answers_;
};

}  // namespace pbi::intention
