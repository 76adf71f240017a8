// The gesture vocabulary of thesis Table 2, in the one place that the simulated users, the
// trainer and the recogniser all read.
//
// A gesture is a word made of units ("phonemes"): WVF = wvf1 wvf2 sp. Every unit has three
// emitting states (a turn's half circle needs them: with two, one half of the circle
// collapses into one wide Gaussian), sp one state that may be passed without a frame (HTK's
// tee short pause); the garbage unit gbg has more mixture components. The first unit of a
// waive or a turn (wvf1, wvb1, tno1, tni1) has one more state in front, the preparation
// (moving into the gesture from wherever the hand was), that the entry may skip: a second
// cycle of waving starts without one, and without the skip the stroke states would have to
// stretch over it.
// GBG is the garbage word: random, non-gesture hand motion; the spotter never reports it.
//
// Two-hand gestures are made of one gesture per hand at the same time: PT2 (both hands
// point: the two targets are the corners of an area) and GP2 (two closed fists).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "hmm/model.hpp"
#include "hmm/status.hpp"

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

struct ModelShape {
    int dim = 44;          // feature dimension (features.hpp)
    int mixtures = 1;      // Gaussians per state of the gesture units
    int garbage_mixtures = 4;  // Gaussians per state of gbg (many kinds of motion)
    double self_loop = 0.7;
    int static_states = 3;     // emitting states of a posture unit (pointing, grasps, open)
    int stroke_states = 5;     // of a stroke or half circle of a waive or turn
};
// An untrained model set with every unit and word of the vocabulary (means 0, variances 1).
hmm::ModelSet make_models(const ModelShape& shape = {});
// The dictionary in `pbi model train --dict` format: "WVF wvf1 wvf2 sp" per line.
std::string dictionary_text();
// A loaded model set has every word of the vocabulary, and nothing else is needed; the error
// names the first missing word and the file.
hmm::Status check_models(const hmm::ModelSet& models, const std::string& name);

}  // namespace pbi::hand
