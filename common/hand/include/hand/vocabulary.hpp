// The gesture vocabulary of thesis Table 2, in the one place that the simulated users, the
// trainer and the recognizer all read.
//
// A gesture is a word made of units ("phonemes"): WVF = wvf1 wvf2 sp. What a unit is as a
// hidden Markov model (its states, the tee short pause sp, the garbage unit's mixtures, the
// skippable preparation state of a waive or a turn) is decided by common/gesture
// (gesture/models.hpp), which builds the models from this table.
// GBG is the garbage word: random, non-gesture hand motion; the spotter never reports it.
//
// Two-hand gestures are made of one gesture per hand at the same time: PT2 (both hands
// point: the two targets are the corners of an area) and GP2 (two closed fists).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pbi::hand {

enum class GestureClass { kPoint, kGrasp, kWaive, kTurn, kOpen, kGarbage };

struct GestureDef {
    std::string symbol;              // "PTI"
    GestureClass cls;
    std::vector<std::string> units;  // {"pti"}
    std::string description;         // "point with the index finger"
};

inline constexpr std::string_view kGarbage = "GBG";
inline constexpr std::string_view kTwoHandPoint = "PT2";
inline constexpr std::string_view kTwoHandGrasp = "GP2";

// Every word of Table 2 (WVB, missing from the thesis's table, as wvb1 wvb2 sp like WVF),
// garbage last.
const std::vector<GestureDef>& vocabulary();
// nullptr if `symbol` is not in the vocabulary.
const GestureDef* find_gesture(std::string_view symbol);
// The gestures a person performs on purpose (everything but GBG).
std::vector<std::string> gesture_symbols();
// "Point", "Grasp", "Waive", "Turn", "Open", "Garbage".
std::string_view class_name(GestureClass cls);

}  // namespace pbi::hand
