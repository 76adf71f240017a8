// The arbitration policy tree (thesis 5.3, Figure 12) as data. A new request against
// the running task is described by a few features; the tree tests them one by one
// until a leaf names the outcome and the rule that made it.
//
// Features (what a node may `test`) and the values its `cases` may name:
//   task           the new task's name (any string; e.g. "Stop")
//   source         the new request's source (any string; e.g. "gui")
//   priority       the new priority against the running task's: higher | equal | lower
//   precondition   the new task's preconditions now: none | met | unmet
//   postcondition  the new task's post-condition attribute against the running task's:
//                  same | different
// A node that does not name every value of a closed feature (and every open one)
// needs a `default`. A leaf has `rule` (unique name), `outcome` (fifo | preemption |
// override | reject), `reason` (words) and, for override, `drop` (running | all).
// deploy/arbitration-policy.yaml is the tree in use and documents the format.
//
// Loading validates everything and throws PolicyError with "file:line: what"; deciding
// never fails. A PolicyTree is immutable after loading, so decide() is thread-safe.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace pbi::arbitration {

class PolicyError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class Outcome { kFifo, kPreemption, kOverride, kReject };
enum class Compare { kHigher, kEqual, kLower };
enum class Precondition { kNone, kMet, kUnmet };

const char* to_string(Outcome o);

// What the tree looks at.
struct Features {
    std::string task;
    std::string source;
    Compare priority = Compare::kEqual;
    Precondition precondition = Precondition::kNone;
    bool same_postcondition = true;
};

struct Decision {
    Outcome outcome = Outcome::kFifo;
    bool drop_all = false;  // override only: suspended and queued tasks go too
    std::string rule;
    std::string reason;
    std::vector<std::string> path;  // "priority=equal", ... the branches taken
};

class PolicyTree {
public:
    // Parse `yaml` (its text); `origin` names it in errors (a file name).
    static PolicyTree parse(const std::string& yaml, const std::string& origin);
    static PolicyTree load(const std::string& path);
    // The tree of thesis 5.3 that deploy/arbitration-policy.yaml holds, built in.
    static PolicyTree builtin();

    Decision decide(const Features& f) const;
    // Every leaf's rule name.
    std::vector<std::string> rules() const;

    struct Node;
    PolicyTree(std::shared_ptr<const Node> root);  // shared only so copies are cheap; immutable

private:
    std::shared_ptr<const Node> root_;
};

}  // namespace pbi::arbitration
