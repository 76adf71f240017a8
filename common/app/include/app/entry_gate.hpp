// Where one topic's samples enter a service. In order:
//   - a sample without valid data (a dispose, an unregistration) is passed over;
//   - one with a NaN or infinite field (msg::first_non_finite, found by ADL) is refused;
//   - one the plausibility check finds absurd (a Goto to 1e300) is refused;
//   - the rest go into the service's Inbox, on the gate's lane.
// A refusal is counted and logged through app::Refusals (the reason names the field and
// the value), under the gate's kind or, with counted_per_field(), under "<kind>.<field>"
// (the non-finite field's path, or the plausibility reason's first word), and handed to
// `on_refused` when one is given (pbi-robot answers a refused command with
// PRIMITIVE_REJECTED). A full lane is counted by the Inbox, and handed to
// `on_full`. No DDS in here: `Info` is anything with a `valid_data` member (bus::SampleInfo).
//
//   auto gate = app::EntryGate<msg::GloveSample, Inbox>(refusals, inbox)
//                   .plausible([](const msg::GloveSample& s) { return absurd(s); });
//   auto sub = participant.subscriber(bus::topics::kGlove, gate);
//
// Copyable (it holds references): the bus keeps its own copy. Thread-safe as Refusals and
// Inbox are.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "app/refusals.hpp"

namespace pbi::app {

template <class T, class Inbox>
class EntryGate {
public:
    using Check = std::function<std::optional<std::string>(const T&)>;
    using Refused = std::function<void(const T&, const std::string& why)>;
    using Full = std::function<void(const T&)>;

    // `kind` names the sample type in the refusal log (msg::TypeName<T>::value).
    EntryGate(std::string kind, Refusals& refusals, Inbox& inbox, std::size_t lane = 0)
        : kind_(std::move(kind)), refusals_(&refusals), inbox_(&inbox), lane_(lane)
    {
    }

    EntryGate& plausible(Check check)
    {
        plausible_ = std::move(check);
        return *this;
    }
    // Counts each refusal under "<kind>.<field>", so that every field's first refusal is
    // logged (pbi-speech: pbi::msg::AudioChunk.sample_rate, ...).
    EntryGate& counted_per_field()
    {
        per_field_ = true;
        return *this;
    }
    EntryGate& on_refused(Refused r)
    {
        refused_ = std::move(r);
        return *this;
    }
    EntryGate& on_full(Full f)
    {
        full_ = std::move(f);
        return *this;
    }
    // The lane a sample goes on, decided per sample (the arbiter's request lanes).
    EntryGate& lane_by(std::function<std::size_t(const T&)> choose)
    {
        choose_ = std::move(choose);
        return *this;
    }

    // Why `sample` may not enter (its first non-finite field, else what the plausibility
    // check says), counted and logged when set.
    std::optional<std::string> refusal(const T& sample) const
    {
        std::optional<std::string> why;
        std::optional<std::string> path = first_non_finite(sample);
        if (path) {
            why = "non-finite " + *path;
        } else if (plausible_) {
            why = plausible_(sample);
        }
        if (why) {
            refusals_->refuse(per_field_ ? kind_ + "." + (path ? *path : why->substr(0, why->find(' '))) : kind_, why);
        }
        return why;
    }

    // The bus callback: checks `sample` and queues it; whether it was queued.
    template <class Info>
    bool operator()(const T& sample, const Info& info) const
    {
        if (!info.valid_data) {
            return false;
        }
        return admit(sample);
    }
    // As operator() for a sample known to carry data.
    bool admit(const T& sample) const
    {
        if (const std::optional<std::string> why = refusal(sample)) {
            if (refused_) {
                refused_(sample, *why);
            }
            return false;
        }
        if (!inbox_->push(sample, choose_ ? choose_(sample) : lane_)) {
            if (full_) {
                full_(sample);
            }
            return false;
        }
        return true;
    }

private:
    std::string kind_;
    Refusals* refusals_;
    Inbox* inbox_;
    std::size_t lane_;
    Check plausible_;
    Refused refused_;
    Full full_;
    std::function<std::size_t(const T&)> choose_;
    bool per_field_ = false;
};

}  // namespace pbi::app
