// Interpretation (thesis 5.2): speech and gesture events fused in time into prioritized
// TaskRequests by the semantics database, with addressing and the programming mode.
//
//   on_speech    SpeechEvent    (pbi/speech)
//   on_gesture   GestureEvent   (pbi/gesture)
//   on_suggestion Suggestion    (pbi/intention/suggestion; "yes"/"no" answer the newest)
//   tick(now)    refuses utterances whose gesture did not come in time
//   Outputs      TaskRequest (pbi/task/request), Interpretation (pbi/interpretation),
//                SuggestionResponse (pbi/intention/response)
//
// Fusion. A rule with <speech> and <gesture> binds the utterance to the matching gesture
// nearest in time to its anchor words (<gesture near=...>, else the whole utterance),
// within binding_window seconds before or after (the gap between the two intervals). An
// unused gesture is preferred; each gesture binds one command. When none is there yet the
// utterance waits until binding_window after its anchor plus gesture_latency (the
// spotter's decision delay), then is refused: "'go there' without a pointing gesture".
// A gesture first offers itself to waiting utterances, then to gesture-only rules. An
// utterance that binds a gesture a gesture-only rule already turned into a request
// ("go" after a waive) is understood as that request, not sent twice.
//
// Addressing. A word of the utterance that is a robot's name (config) addresses it; an
// address word (a colour) that names no robot is refused; otherwise the robot last
// addressed (at first the first robot of the config). Gesture-only commands go to the
// robot last addressed.
//
// Programming mode, per robot: "program one" sends TASK_START_PROGRAMMING (refused while
// recording), "complete [program one]" TASK_FINISH_PROGRAMMING (refused when not
// recording, or when the name is another), "execute program one" TASK_EXECUTE_PROGRAM;
// all at the rule's priority. The commands in between run and the arbiter records them.
//
// Adjustments (thesis 5.2's online modification). While a program this interpreter asked
// to execute runs or is suspended (on_task_status), every command the user gives the
// same robot, except Stop, is noted with the program primitive it came before (the one
// running or next). "complete program one" when nothing is being recorded, after program
// one ran with adjustments, keeps them: a revision of the stored program with the
// adjusting primitives inserted before the primitives they interrupted goes out through
// Outputs::save_program (the library makes it revision + 1). Saying nothing keeps the
// program as it was; a new "execute program" starts over.
//
// Times are nanoseconds: the events' own stamps for binding, `now` for waiting. Not
// thread-safe; one thread calls it.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "interpretation/semantics.hpp"

namespace pbi::interpretation {

struct RobotEntry {
    std::string id;                  // robot_id
    std::vector<std::string> names;  // words that address it ("yellow", "cye")
};

struct InterpreterConfig {
    double binding_window = 1.5;     // s between a deictic word and its gesture, either way
    double gesture_latency = 0.6;    // s more to wait for a gesture event to arrive
    double history = 20;             // s of gestures kept for binding
    std::vector<RobotEntry> robots = {{"cye", {"cye"}}};
    std::vector<std::string> address_words = {"yellow", "green", "black"};
    std::string id_prefix = "interpret-";  // request and interpretation ids: prefix + counter
};

class Outputs {
public:
    virtual ~Outputs() = default;
    virtual void request(const msg::TaskRequest& r) = 0;
    virtual void interpretation(const msg::Interpretation& i) = 0;
    virtual void suggestion_response(const msg::SuggestionResponse& r) = 0;
    // A new revision of a stored program (the user's adjustments kept): to the library.
    virtual void save_program(const msg::Program& /*p*/) {}
};

class Interpreter {
public:
    Interpreter(Semantics semantics, InterpreterConfig config, Outputs& out);

    void on_speech(const msg::SpeechEvent& e, int64_t now_ns);
    void on_gesture(const msg::GestureEvent& e, int64_t now_ns);
    void on_suggestion(const msg::Suggestion& s);
    void tick(int64_t now_ns);
    // The library: "execute program x" is refused here when x is not in it (unset: every
    // name goes to the arbiter, which refuses unknown ones), and adjustments are kept
    // as a revision of what it holds.
    void set_program_lookup(std::function<const msg::Program*(const std::string&)> find) { find_program_ = std::move(find); }
    // The arbiter's status: which program runs (and at which primitive) for adjustments.
    void on_task_status(const msg::ArbitrationStatus& s);
    // When tick() next has work (INT64_MAX: nothing waits).
    int64_t next_deadline() const;

    const std::string& addressed() const { return addressed_; }
    // The program being recorded for `robot`, empty when none.
    std::string recording(const std::string& robot) const;
    std::size_t waiting() const { return pending_.size(); }
    const Semantics& semantics() const { return semantics_; }

private:
    struct Gesture {
        msg::GestureEvent event;
        std::string used_by;  // request id of the command it became; empty: unused
        bool used = false;
        bool alone = false;   // became a request by a gesture-only rule
    };
    struct Pending {
        msg::SpeechEvent event;
        std::string robot;
        int64_t deadline = 0;
    };
    enum class Outcome { kDone, kWait };

    Outcome interpret(const msg::SpeechEvent& e, const std::string& robot, bool last_chance, int64_t now);
    Gesture* bind(const Rule& r, const msg::SpeechEvent& e, bool allow_joined);
    bool matches(const GestureSpec& g, const msg::GestureEvent& e) const;
    bool words_match(const Rule& r, const msg::SpeechEvent& e) const;
    std::optional<std::string> address(const msg::SpeechEvent& e, std::string& robot) const;
    std::optional<std::vector<msg::PrimitiveCall>> calls(const Rule& r, const msg::GestureEvent* g, std::string& why) const;
    void execute(const Rule& r, const std::string& robot, std::vector<msg::PrimitiveCall> prims, const std::string& source,
                 const msg::SpeechEvent* s, Gesture* g, int64_t now);
    void programming(const Rule& r, const std::string& robot, const msg::SpeechEvent& s, int64_t now);
    void answer(const Rule& r, const std::string& robot, const msg::SpeechEvent& s, int64_t now);
    msg::Interpretation base(const std::string& robot, const std::string& rule, const msg::SpeechEvent* s,
                             const msg::GestureEvent* g, int64_t now);
    void refuse(const std::string& robot, const std::string& rule, const std::string& reason, const msg::SpeechEvent* s,
                const msg::GestureEvent* g, int64_t now);
    std::string next_id(const char* kind);

    Semantics semantics_;
    InterpreterConfig config_;
    Outputs& out_;
    std::deque<Gesture> gestures_;
    std::deque<Pending> pending_;
    std::string addressed_;
    std::map<std::string, std::string> recording_;       // robot -> program
    std::map<std::string, msg::Suggestion> suggestions_;  // robot -> newest open suggestion
    // A command given while the program ran: it goes before program primitive `before`.
    // That is where the program was when the arbiter took the command, read from the first
    // status that shows the command (its decision, or it in a list); until then `before`
    // is where this service last saw the program, which may be a status behind.
    struct Adjustment {
        std::size_t before = 0;
        msg::PrimitiveCall call;
        std::string request_id;  // of the request that carried it
        bool placed = false;     // `before` read from a status that shows the request
    };
    // A program this interpreter asked to execute, and the commands the user gave while it ran.
    struct Execution {
        std::string program, request_id;
        bool seen = false;    // the arbiter reported it running or suspended
        bool active = true;   // until it is neither (finished, dropped)
        std::size_t next = 0;  // the program primitive running or next
        std::vector<Adjustment> adjustments;
    };
    bool keep_adjustments(const Rule& r, const std::string& robot, const msg::SpeechEvent& s, const std::string& name,
                          int64_t now);
    std::function<const msg::Program*(const std::string&)> find_program_;
    std::map<std::string, Execution> executions_;  // robot -> the last program it executed
    uint64_t seq_ = 0;
};

// "go there" from the words of an utterance.
std::string utterance(const msg::SpeechEvent& e);
// "Goto (1.20, 0.40)", "Move velocity=0.30 duration=2.00", for summaries.
std::string describe(const std::vector<msg::PrimitiveCall>& calls);

}  // namespace pbi::interpretation
