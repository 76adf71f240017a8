// Adapting the gesture models to a new user (thesis 4.2.3) with diagonal MLLR.
//
// common/hmm's MllrAdapter estimates full D x (D+1) transforms. On glove features that
// over-fits badly: the 44 channels are strongly correlated (fingers move together), so a
// full transform from ten sentences raises the likelihood of everything (held-out data too,
// four-fold here) while pulling every state's mean towards the same few directions, and
// accuracy drops (94 % -> 76-89 % in pbi-bench-gesture). What differs between users is
// mostly per sensor: a glove's gain and offset, a person's way of bending each joint. So
// here each channel d gets its own scale and offset, mu'_d = a_d mu_d + b_d: one global
// transform, and one per unit (shrunk towards the global one by `prior` frames) where the
// unit has data. Statistics come from forced alignment of the labelled sentences with
// Gaussian posteriors within each state; weighted least squares per channel, weights
// 1/variance. The result is an ordinary hmm::MllrTransform (diagonal W, variances
// unchanged), saved, loaded and applied with common/hmm's io and apply().
#pragma once

#include <Eigen/Core>

#include <vector>

#include "base/status.hpp"
#include "hmm/mllr.hpp"
#include "hmm/model.hpp"
#include "hmm/train.hpp"

namespace pbi::gesture {

struct DiagonalAdaptOptions {
    int passes = 2;               // align, estimate, align again with the adapted models
    bool per_unit = false;        // a transform per unit on top of the global one (over-fits ten sentences)
    double min_frames = 30;       // a unit with fewer aligned frames uses the global transform
    double prior = 60;            // frames: how strongly a unit's transform is pulled to the global
};

struct DiagonalAdaptReport {
    int sentences_used = 0;
    int sentences_skipped = 0;  // could not be aligned to their labels
    long frames = 0;
    int unit_transforms = 0;    // units that got their own transform
};

// Supervised: sentences with their labels. Error if no sentence could be aligned.
base::Expected<hmm::MllrTransform> adapt_diagonal(const hmm::ModelSet& base, const std::vector<hmm::Sentence>& data,
                                                  const DiagonalAdaptOptions& options = {},
                                                  DiagonalAdaptReport* report = nullptr);

}  // namespace pbi::gesture
