// The hidden Markov models of the gesture vocabulary (hand/vocabulary.hpp): how each unit
// of a word is shaped, the untrained model set, and the check that a loaded set fits.
//
// A posture unit has `static_states` emitting states, a stroke or half circle of a waive or
// a turn `stroke_states` (ModelShape; a turn's half circle needs several: with two, one half
// of the circle collapses into one wide Gaussian), sp one state that may be passed without a
// frame (HTK's tee short pause); the garbage unit gbg has more mixture components. The first
// unit of a waive or a turn (wvf1, wvb1, tno1, tni1) has one more state in front, the
// preparation (moving into the gesture from wherever the hand was), that the entry may skip:
// a second cycle of waving starts without one, and without the skip the stroke states would
// have to stretch over it.
#pragma once

#include <string>

#include "base/status.hpp"
#include "hand/vocabulary.hpp"
#include "hmm/model.hpp"

namespace pbi::gesture {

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
base::Status check_models(const hmm::ModelSet& models, const std::string& name);

}  // namespace pbi::gesture
