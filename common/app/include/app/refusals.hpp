// Samples refused where they enter a service (a NaN pose, a Goto to 1e300),
// counted per kind; the first refusal of each kind is logged as a warning with the
// reason (the field and value), then every 1000th, so a flood stays quiet:
//   level=warn refused kind=pbi::msg::TaskRequest count=1 why="non-finite primitives[0]..."
// Header-only, no DDS and no IDL dependency: `first_non_finite` is found by ADL
// (pbi_idl/pbi_finite.hpp, generated for every type). Thread-safe (middleware callbacks).
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

namespace pbi::app {

class Refusals {
public:
    // Counts and logs a refusal of `kind` when `why` is set; returns whether it was refused.
    bool refuse(const std::string& kind, const std::optional<std::string>& why)
    {
        if (!why) {
            return false;
        }
        uint64_t n = 0, all = 0;
        {
            std::lock_guard lock(mutex_);
            n = ++counts_[kind];
            all = ++total_;
        }
        if (n == 1 || n % 1000 == 0) {
            spdlog::warn("refused kind={} count={} total={} why=\"{}\"", kind, n, all, *why);
        }
        return true;
    }

    // Refuses a sample with a NaN or infinite field (the path in the reason).
    template <class T>
    bool non_finite(const std::string& kind, const T& sample)
    {
        const std::optional<std::string> path = first_non_finite(sample);
        return refuse(kind, path ? std::optional<std::string>("non-finite " + *path) : std::nullopt);
    }

    uint64_t count(const std::string& kind) const
    {
        std::lock_guard lock(mutex_);
        const auto it = counts_.find(kind);
        return it == counts_.end() ? 0 : it->second;
    }
    uint64_t total() const
    {
        std::lock_guard lock(mutex_);
        return total_;
    }

private:
    mutable std::mutex mutex_;
    std::map<std::string, uint64_t> counts_;
    uint64_t total_ = 0;
};

}  // namespace pbi::app
