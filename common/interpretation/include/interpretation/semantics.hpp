// The semantics database (thesis 5.2, Table 5): rules from input patterns of words and
// gesture symbols to a task, its priority and how its parameters bind. Loaded from an
// XML file users edit (deploy/semantics.xml documents the format); validated at load, an
// error is one line naming the file, the line and the rule:
//   deploy/semantics.xml:42: rule 'goto_deictic': <point> needs from="gesture"
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pbi::interpretation {

class SemanticsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// One parameter of a primitive call: a literal, or bound from the gesture of the rule.
struct ParamSpec {
    enum class Kind { kScalar, kPoint, kWord };
    Kind kind = Kind::kScalar;
    std::string name;
    bool from_gesture = false;
    std::string gesture_param;      // the GestureEvent parameter read ("target", "speed", "corners")
    int index = 0;                  // the point of a POINTS parameter
    double value = 0;               // scalar literal, or default when the gesture lacks it
    bool has_default = false;
    double scale = 1;               // scalar from the gesture: value * scale, then clamped
    double min = -1e300, max = 1e300;
    std::string word;               // word literal
    int line = 0;
};

struct CallSpec {
    std::string primitive;
    std::vector<ParamSpec> params;
};

struct GestureSpec {
    std::string symbol;             // GestureEvent.symbol ("GP2"), or
    std::string cls;                // its "class" parameter ("Point", "Waive")
    std::vector<std::string> near;  // the words it binds to (deictics); empty: the whole utterance
    std::string requires_param;     // the gesture must carry this parameter
    std::string missing;            // "a pointing gesture", for the refusal
};

struct Rule {
    std::string name;
    std::string task;
    int priority = 0;
    std::string priority_name;      // "high", "medium", "low" or the number
    std::string postcondition;
    int line = 0;
    // Input: speech (a grammar parse and required words), a gesture, or both.
    std::optional<std::string> parse;                 // SpeechEvent.parse
    std::vector<std::vector<std::string>> words;      // each group: one of these words must occur
    std::optional<GestureSpec> gesture;
    // Output: primitives to run, a programming-mode command, or a suggestion answer.
    enum class Action { kExecute, kStartProgramming, kFinishProgramming, kExecuteProgram, kAccept, kDecline };
    Action action = Action::kExecute;
    std::vector<CallSpec> calls;

    bool speech() const { return parse.has_value(); }
};

class Semantics {
public:
    static Semantics load(const std::string& path);
    static Semantics parse(const std::string& xml, const std::string& origin);

    const std::vector<Rule>& rules() const { return rules_; }
    const Rule* find(const std::string& name) const;
    int priority(const std::string& level) const;  // "high", "medium", "low"

private:
    std::vector<Rule> rules_;
    std::map<std::string, int> levels_;
};

}  // namespace pbi::interpretation
