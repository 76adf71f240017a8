// Scripts for a simulated user: what pbi-glove's simulated person does, one step a line.
//
//   [left|right|both] SYMBOL [at X Y [and X Y]] [hold S] [cycles N] [for S]
//   [left|right|both] garbage S
//   pause S
//
// e.g. "right PTI at 2.0 1.5 hold 1.0", "right WVF for 2.0" (waive for two seconds, one WVF
// word per cycle), "both PTI at 1 1 and 3 2 hold 1" (the left hand points at the first
// corner, the right at the second), "both GPW hold 1" (two fists), "pause 1.5" (both hands
// rest), "garbage 2" (the right hand moves about at random). The hand defaults to right.
// A hand that has nothing to do in a step rests.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/status.hpp"
#include "hand/simulator.hpp"

namespace pbi::hand {

struct ScriptStep {
    enum class Kind { kGesture, kRandom, kPause };  // kRandom: garbage motion
    Kind kind = Kind::kGesture;
    bool left = false, right = true;  // which hands act
    std::string symbol;
    std::vector<Eigen::Vector2d> targets;  // pointing: one, or one per hand with "both"
    double hold = -1;                      // s
    int cycles = 1;
    double seconds = 0;                    // garbage, pause, and "for S"
    std::string text;                      // as written
};

// One step; the error quotes the step and says what was expected.
base::Expected<ScriptStep> parse_step(const std::string& text);
// Every step; the error names the step's number (1-based).
base::Expected<std::vector<ScriptStep>> parse_script(const std::vector<std::string>& steps);

// A performed script: per hand, the glove readings (same length for both hands) and the
// truth.
struct ScriptRun {
    std::array<std::vector<GloveSimulator::Reading>, 2> readings;  // [0] left, [1] right
    std::array<std::vector<TruthWord>, 2> truth;
    int frames() const { return static_cast<int>(readings[1].size()); }
};

struct SimulatedWorld {
    TransmitterMount configured;          // what pbi-glove was told
    Eigen::Vector3d transmitter_error{0, 0, 0};  // where the transmitter really is, relative
};

ScriptRun perform_script(const UserProfile& user, const std::vector<ScriptStep>& steps, const SimulatedWorld& world,
                         std::uint64_t seed);

}  // namespace pbi::hand
