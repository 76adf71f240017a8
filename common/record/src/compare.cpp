#include "record/compare.hpp"

#include <fnmatch.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace pbi::record {

namespace {

bool matches(const std::string& glob, const std::string& name) { return ::fnmatch(glob.c_str(), name.c_str(), 0) == 0; }

class Comparer {
public:
    Comparer(const CompareRules& rules, std::size_t max_reports) : rules_(rules), max_(max_reports) {}

    void sample(const std::string& topic, std::size_t index, const nlohmann::ordered_json& e,
                const nlohmann::ordered_json& a)
    {
        topic_ = topic;
        index_ = index;
        value("", e, a);
    }
    void report(std::string line)
    {
        if (reports_.size() < max_) {
            reports_.push_back(std::move(line));
        } else {
            ++dropped_;
        }
    }
    std::vector<std::string> finish()
    {
        if (dropped_ > 0) {
            reports_.push_back("... and " + std::to_string(dropped_) + " more differences");
        }
        return std::move(reports_);
    }

private:
    static std::string join(const std::string& path, const std::string& part)
    {
        return path.empty() ? part : path + "." + part;
    }
    bool ignored(const std::string& path) const
    {
        const std::string name = topic_ + ":" + path;
        for (const auto& g : rules_.ignore) {
            if (matches(g, name)) {
                return true;
            }
        }
        return false;
    }
    double tolerance(const std::string& path) const
    {
        const std::string name = topic_ + ":" + path;
        for (const auto& [g, tol] : rules_.tolerances) {
            if (matches(g, name)) {
                return tol;
            }
        }
        return rules_.default_tolerance;
    }
    void differ(const std::string& path, const std::string& what)
    {
        report(topic_ + " #" + std::to_string(index_) + " " + (path.empty() ? "(sample)" : path) + ": " + what);
    }
    void value(const std::string& path, const nlohmann::ordered_json& e, const nlohmann::ordered_json& a)
    {
        if (!path.empty() && ignored(path)) {
            return;
        }
        if (e.is_number() && a.is_number()) {
            const double x = e.get<double>(), y = a.get<double>(), tol = tolerance(path);
            if (!(std::fabs(x - y) <= tol) && !(x == y)) {
                std::ostringstream s;
                s.precision(10);
                s << "expected " << x << ", got " << y << " (tolerance " << tol << ")";
                differ(path, s.str());
            }
            return;
        }
        if (e.type() != a.type()) {
            differ(path, "expected " + e.dump() + ", got " + a.dump());
            return;
        }
        if (e.is_object()) {
            for (const auto& [k, v] : e.items()) {
                const auto it = a.find(k);
                if (it == a.end()) {
                    if (!ignored(join(path, k))) differ(join(path, k), "missing");
                } else {
                    value(join(path, k), v, *it);
                }
            }
            for (const auto& [k, v] : a.items()) {
                if (!e.contains(k) && !ignored(join(path, k))) {
                    differ(join(path, k), "not expected, got " + v.dump());
                }
            }
        } else if (e.is_array()) {
            if (e.size() != a.size()) {
                differ(path, "expected " + std::to_string(e.size()) + " elements, got " + std::to_string(a.size()));
                return;
            }
            for (std::size_t i = 0; i < e.size(); ++i) {
                value(join(path, std::to_string(i)), e[i], a[i]);
            }
        } else if (e != a) {
            differ(path, "expected " + e.dump() + ", got " + a.dump());
        }
    }

    const CompareRules& rules_;
    const std::size_t max_;
    std::vector<std::string> reports_;
    std::size_t dropped_ = 0;
    std::string topic_;
    std::size_t index_ = 0;
};

std::map<std::string, std::vector<const nlohmann::ordered_json*>> by_topic(const std::vector<Observed>& v)
{
    std::map<std::string, std::vector<const nlohmann::ordered_json*>> m;
    for (const auto& o : v) {
        m[o.topic].push_back(&o.sample);
    }
    return m;
}

}  // namespace

std::vector<std::string> compare_outputs(const std::vector<Observed>& expected, const std::vector<Observed>& actual,
                                         const CompareRules& rules, std::size_t max_reports)
{
    Comparer c(rules, max_reports);
    auto e = by_topic(expected), a = by_topic(actual);
    for (const auto& [topic, _] : a) {
        e.try_emplace(topic);
    }
    for (const auto& [topic, es] : e) {
        const auto& as = a[topic];
        if (es.size() != as.size()) {
            c.report(topic + ": expected " + std::to_string(es.size()) + " samples, got " + std::to_string(as.size()));
        }
        for (std::size_t i = 0; i < std::min(es.size(), as.size()); ++i) {
            c.sample(topic, i, *es[i], *as[i]);
        }
    }
    return c.finish();
}

std::vector<Observed> read_observed(const std::string& path)
{
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error(path + ": cannot open");
    }
    std::vector<Observed> out;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        if (line.empty()) {
            continue;
        }
        nlohmann::ordered_json j;
        try {
            j = nlohmann::ordered_json::parse(line);
        } catch (const nlohmann::json::exception& e) {  // a syntax error, a number beyond a double
            throw std::runtime_error(path + ":" + std::to_string(n) + ": not JSON: " + e.what());
        }
        if (!j.is_object() || !j.contains("topic") || !j["topic"].is_string() || !j.contains("sample") ||
            !j["sample"].is_object()) {
            throw std::runtime_error(path + ":" + std::to_string(n) +
                                     ": expected {\"topic\": \"...\", \"sample\": {...}}, got " +
                                     line.substr(0, 80));
        }
        out.push_back(Observed{j["topic"].get<std::string>(), std::move(j["sample"])});
    }
    return out;
}

void write_observed(const std::string& path, const std::vector<Observed>& observed, base::FileSystem& fs)
{
    std::string lines;
    for (const auto& o : observed) {
        nlohmann::ordered_json j;
        j["topic"] = o.topic;
        j["sample"] = o.sample;
        lines += j.dump();
        lines += '\n';
    }
    if (const base::Status s = base::replace_file(fs, path, lines); !s) {
        throw std::runtime_error(s.error().message());
    }
}

}  // namespace pbi::record
