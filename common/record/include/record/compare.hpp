// Comparing what a service published with the output recorded alongside a fixture
// (tests/fixtures/<name>/expected.jsonl), with the tolerance each field needs.
//
// A field is named "<topic>:<path>", the path dotted with array indices, e.g.
// "pbi/gesture:parameters.0.points.0.x". Rules match those names with shell globs
// (fnmatch, `*` also crosses dots): "pbi/gesture:*event_id" or "*:stamp".
// Samples are compared per topic in arrival order; topics are independent of each other.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/file_system.hpp"

namespace pbi::record {

struct Observed {
    std::string topic;
    nlohmann::ordered_json sample;
};

struct CompareRules {
    std::vector<std::string> ignore;                        // globs of fields left out
    std::vector<std::pair<std::string, double>> tolerances;  // glob, absolute tolerance; first match wins
    double default_tolerance = 0;                           // numbers elsewhere
};

// One line per difference, e.g.
//   pbi/gesture #2 parameters.0.points.0.x: expected 1.2, got 1.31 (tolerance 0.05)
//   pbi/gesture: expected 4 samples, got 3
// at most `max_reports` lines (a last line says how many more); empty when they match.
std::vector<std::string> compare_outputs(const std::vector<Observed>& expected, const std::vector<Observed>& actual,
                                         const CompareRules& rules, std::size_t max_reports = 20);

// expected.jsonl: one {"topic": ..., "sample": {...}} object per line. Reading throws
// std::runtime_error naming the file and the line.
std::vector<Observed> read_observed(const std::string& path);
// Replaced atomically (base::replace_file); throws std::runtime_error naming the file.
void write_observed(const std::string& path, const std::vector<Observed>& observed,
                    base::FileSystem& fs = base::posix_file_system());

}  // namespace pbi::record
