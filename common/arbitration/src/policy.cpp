#include "arbitration/policy.hpp"

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace pbi::arbitration {

namespace {

enum class Feature { kTask, kSource, kPriority, kPrecondition, kPostcondition };

const std::map<std::string, Feature>& feature_names()
{
    static const std::map<std::string, Feature> m{{"task", Feature::kTask},
                                                  {"source", Feature::kSource},
                                                  {"priority", Feature::kPriority},
                                                  {"precondition", Feature::kPrecondition},
                                                  {"postcondition", Feature::kPostcondition}};
    return m;
}

// The values of a closed feature; empty for an open one.
std::vector<std::string> closed_values(Feature f)
{
    switch (f) {
    case Feature::kPriority: return {"higher", "equal", "lower"};
    case Feature::kPrecondition: return {"none", "met", "unmet"};
    case Feature::kPostcondition: return {"same", "different"};
    default: return {};
    }
}

std::string join(const std::vector<std::string>& v, const char* sep = ", ")
{
    std::string s;
    for (const auto& x : v) {
        s += (s.empty() ? "" : sep) + x;
    }
    return s;
}

}  // namespace

const char* to_string(Outcome o)
{
    switch (o) {
    case Outcome::kFifo: return "fifo";
    case Outcome::kPreemption: return "preemption";
    case Outcome::kOverride: return "override";
    case Outcome::kReject: return "reject";
    }
    return "?";
}

struct PolicyTree::Node {
    // A leaf when `test` is empty.
    std::string test;
    Feature feature = Feature::kTask;
    std::map<std::string, std::shared_ptr<const Node>> cases;
    std::shared_ptr<const Node> fallback;
    Decision leaf;
};

namespace {

class Parser {
public:
    explicit Parser(std::string origin) : origin_(std::move(origin)) {}

    [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const
    {
        const int line = at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
        throw PolicyError(origin_ + ":" + std::to_string(line) + ": " + what);
    }

    std::string scalar(const YAML::Node& map, const char* key) const
    {
        const YAML::Node v = map[key];
        if (!v || !v.IsScalar() || v.Scalar().empty()) {
            fail(v ? v : map, std::string("key '") + key + "': expected a non-empty word");
        }
        return v.Scalar();
    }

    std::shared_ptr<const PolicyTree::Node> node(const YAML::Node& y, const std::string& where)
    {
        if (!y.IsMap()) {
            fail(y, where + ": expected a map with 'test' (a branch) or 'outcome' (a leaf)");
        }
        auto n = std::make_shared<PolicyTree::Node>();
        if (y["test"] && y["outcome"]) {
            fail(y, where + ": a node has either 'test' or 'outcome', not both");
        }
        if (y["outcome"]) {
            for (const auto& kv : y) {
                const std::string k = kv.first.Scalar();
                if (k != "outcome" && k != "rule" && k != "reason" && k != "drop") {
                    fail(kv.first, where + ": unknown key '" + k + "' in a leaf (outcome, rule, reason, drop)");
                }
            }
            const std::string outcome = scalar(y, "outcome");
            static const std::map<std::string, Outcome> outcomes{{"fifo", Outcome::kFifo},
                                                                 {"preemption", Outcome::kPreemption},
                                                                 {"override", Outcome::kOverride},
                                                                 {"reject", Outcome::kReject}};
            const auto o = outcomes.find(outcome);
            if (o == outcomes.end()) {
                fail(y["outcome"], where + ": outcome '" + outcome + "' is not one of fifo, preemption, override, reject");
            }
            n->leaf.outcome = o->second;
            n->leaf.rule = scalar(y, "rule");
            if (!rules_.insert(n->leaf.rule).second) {
                fail(y["rule"], where + ": rule '" + n->leaf.rule + "' is named twice; rule names are unique");
            }
            order_.push_back(n->leaf.rule);
            n->leaf.reason = scalar(y, "reason");
            if (y["drop"]) {
                const std::string drop = scalar(y, "drop");
                if (n->leaf.outcome != Outcome::kOverride) {
                    fail(y["drop"], where + ": 'drop' is for an override, not " + outcome);
                }
                if (drop != "running" && drop != "all") {
                    fail(y["drop"], where + ": drop '" + drop + "' is not 'running' or 'all'");
                }
                n->leaf.drop_all = drop == "all";
            }
            return n;
        }
        if (!y["test"]) {
            fail(y, where + ": a node needs 'test' (a branch) or 'outcome' (a leaf)");
        }
        for (const auto& kv : y) {
            const std::string k = kv.first.Scalar();
            if (k != "test" && k != "cases" && k != "default") {
                fail(kv.first, where + ": unknown key '" + k + "' in a branch (test, cases, default)");
            }
        }
        n->test = scalar(y, "test");
        const auto f = feature_names().find(n->test);
        if (f == feature_names().end()) {
            std::vector<std::string> names;
            for (const auto& [k, v] : feature_names()) {
                names.push_back(k);
            }
            fail(y["test"], where + ": test '" + n->test + "' is not a feature (" + join(names) + ")");
        }
        n->feature = f->second;
        const auto allowed = closed_values(n->feature);
        if (y["cases"]) {
            if (!y["cases"].IsMap()) {
                fail(y["cases"], where + ": 'cases' must map values of '" + n->test + "' to nodes");
            }
            for (const auto& kv : y["cases"]) {
                const std::string value = kv.first.Scalar();
                if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
                    fail(kv.first, where + ": '" + value + "' is not a value of " + n->test + " (" + join(allowed) + ")");
                }
                if (n->cases.count(value)) {
                    fail(kv.first, where + ": case '" + value + "' twice");
                }
                n->cases[value] = node(kv.second, where + " > " + n->test + "=" + value);
            }
        }
        if (y["default"]) {
            n->fallback = node(y["default"], where + " > " + n->test + "=default");
        } else {
            std::vector<std::string> missing;
            for (const auto& v : allowed) {
                if (!n->cases.count(v)) {
                    missing.push_back(v);
                }
            }
            if (allowed.empty()) {
                fail(y, where + ": test '" + n->test + "' has open values and needs a 'default'");
            }
            if (!missing.empty()) {
                fail(y, where + ": test '" + n->test + "' has no case for " + join(missing) + " and no 'default'");
            }
        }
        return n;
    }

    std::vector<std::string> order_;

private:
    std::string origin_;
    std::set<std::string> rules_;
};

void collect(const PolicyTree::Node& n, std::vector<std::string>& out);

}  // namespace

PolicyTree::PolicyTree(std::shared_ptr<const Node> root) : root_(std::move(root)) {}

PolicyTree PolicyTree::parse(const std::string& yaml, const std::string& origin)
{
    YAML::Node doc;
    try {
        doc = YAML::Load(yaml);
    } catch (const YAML::Exception& e) {
        throw PolicyError(origin + ":" + std::to_string(e.mark.line + 1) + ": bad YAML: " + e.msg);
    }
    Parser p(origin);
    if (!doc.IsMap() || !doc["tree"]) {
        p.fail(doc, "expected a map with the key 'tree' (see deploy/arbitration-policy.yaml)");
    }
    for (const auto& kv : doc) {
        if (kv.first.Scalar() != "tree" && kv.first.Scalar() != "version") {
            p.fail(kv.first, "unknown key '" + kv.first.Scalar() + "' (version, tree)");
        }
    }
    if (doc["version"] && doc["version"].Scalar() != "1") {
        p.fail(doc["version"], "version '" + doc["version"].Scalar() + "' is not 1");
    }
    return PolicyTree(p.node(doc["tree"], "tree"));
}

PolicyTree PolicyTree::load(const std::string& path)
{
    std::ifstream in(path);
    if (!in) {
        throw PolicyError(path + ": cannot read the arbitration policy file");
    }
    std::stringstream ss;
    ss << in.rdbuf();
    return parse(ss.str(), path);
}

PolicyTree PolicyTree::builtin()
{
    static const char* const kText = R"(
version: 1
tree:
  test: task
  cases:
    Stop: {rule: stop, outcome: override, drop: all, reason: "Stop overrides everything at once"}
  default:
    test: priority
    cases:
      higher: {rule: higher-priority, outcome: preemption, reason: "higher priority preempts; the running task resumes after"}
      lower: {rule: lower-priority, outcome: fifo, reason: "lower priority waits behind the running task"}
      equal:
        test: precondition
        cases:
          none:
            test: postcondition
            cases:
              same: {rule: same-postcondition, outcome: override, reason: "same priority and postcondition, no precondition: the new task replaces the running one"}
              different: {rule: different-postcondition, outcome: preemption, reason: "same priority, different postcondition: the running task resumes after"}
          met: {rule: precondition-met, outcome: fifo, reason: "the new task has preconditions: it waits behind the running task"}
          unmet: {rule: precondition-unmet, outcome: fifo, reason: "the new task's preconditions do not hold yet: it waits behind the running task"}
)";
    return parse(kText, "<builtin arbitration policy>");
}

namespace {
void collect(const PolicyTree::Node& n, std::vector<std::string>& out)
{
    if (n.test.empty()) {
        out.push_back(n.leaf.rule);
        return;
    }
    for (const auto& [k, c] : n.cases) {
        collect(*c, out);
    }
    if (n.fallback) {
        collect(*n.fallback, out);
    }
}

std::string value_of(const Features& f, const std::string& test)
{
    if (test == "task") return f.task;
    if (test == "source") return f.source;
    if (test == "priority") {
        return f.priority == Compare::kHigher ? "higher" : f.priority == Compare::kEqual ? "equal" : "lower";
    }
    if (test == "precondition") {
        return f.precondition == Precondition::kNone ? "none" : f.precondition == Precondition::kMet ? "met" : "unmet";
    }
    return f.same_postcondition ? "same" : "different";
}
}  // namespace

std::vector<std::string> PolicyTree::rules() const
{
    std::vector<std::string> out;
    collect(*root_, out);
    return out;
}

Decision PolicyTree::decide(const Features& f) const
{
    std::vector<std::string> path;
    const Node* n = root_.get();
    while (!n->test.empty()) {
        const std::string v = value_of(f, n->test);
        const auto c = n->cases.find(v);
        if (c != n->cases.end()) {
            path.push_back(n->test + "=" + v);
            n = c->second.get();
        } else {
            path.push_back(n->test + "=default");
            n = n->fallback.get();
        }
    }
    Decision d = n->leaf;
    d.path = std::move(path);
    return d;
}

}  // namespace pbi::arbitration
