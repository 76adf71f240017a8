// Sampling from a model set: synthetic sentences for tests, benchmarks and `pbi model
// generate`. The random generator is injected, so a seed fixes the output.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "hmm/model.hpp"
#include "hmm/train.hpp"

namespace pbi::hmm {

struct Sample {
  Sentence sentence;            // frames and labels
  std::vector<int> states;      // global emitting state per frame
  std::vector<int> word_end;    // last frame (inclusive) of each label, -1 if none
};

// Draws one path through the words' units and one observation per emitting state visited.
// Labels must be words of the set (caller's contract; throws std::invalid_argument).
// max_frames caps runaway self-loops: the walk then jumps to the exit as fast as possible.
Sample sample(const ModelSet& models, const std::vector<std::string>& labels, std::mt19937_64& rng,
              int max_frames = 100000);

// A random left-right model set for experiments: `units` units of `topology`, means drawn
// N(0, spread^2) per dimension, variances uniform in [0.5, 1.5].
ModelSet random_model_set(int dim, int units, const Topology& topology, double spread,
                          std::mt19937_64& rng);

}  // namespace pbi::hmm
