// Per-sample feature transforms for isolated gesture or time-series classification.
//
// Every transform uses only the sample itself (no statistics from a training set), so the
// same options give the same features at training and at test time and need not be stored
// with a model:
//  - normalisation per channel over the sample: none, centre (subtract the sample's mean of
//    that channel: position-invariant), or z (centre and divide by the channel's standard
//    deviation in the sample, when that is above 1e-8);
//  - deltas by HTK's regression formula over +-window frames (edges repeat the first and
//    last frame), and deltas of deltas;
//  - positions (the normalised frames) may be left out, keeping only the deltas;
//  - rel: when the channels are x, y, z of P points (D = 3P), the differences between every
//    pair of points (3 P(P-1)/2 channels, after the positions, before the deltas): the
//    shape of the body independent of where it is, which diagonal Gaussians over positions
//    alone cannot express. Deltas are taken of positions and of these.
// A spec string names them: e.g. "pos+d1,norm=centre,w=2" or "pos+rel+d1,norm=z".
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "hmm/status.hpp"
#include "hmm/train.hpp"

namespace pbi::hmm {

enum class SampleNorm { none, centre, z };

struct FeatureOptions {
  SampleNorm norm = SampleNorm::none;
  bool positions = true;
  bool relative = false;  // pairwise differences of 3-D points
  int deltas = 0;        // 0: none, 1: deltas, 2: deltas and accelerations
  int delta_window = 2;  // frames either side (>= 1)
  double delta_scale = 1.0;  // deltas are multiplied by this (their weight against positions)

  // Channels out for `dim` channels in (dim must be a multiple of 3 with `relative`).
  int output_dim(int dim) const {
    const int base = dim + (relative ? 3 * (dim / 3) * (dim / 3 - 1) / 2 : 0);
    return (positions ? base : (relative ? base - dim : 0)) + deltas * base;
  }
};

// "pos+d1+d2,norm=none|centre|z,w=N,ds=X": errors name the bad part.
Expected<FeatureOptions> parse_features(const std::string& spec);
std::string to_string(const FeatureOptions& o);

// HTK regression deltas of a D x T matrix over +-window frames.
Eigen::MatrixXd deltas(const Eigen::MatrixXd& frames, int window);

// D x T in, output_dim(D) x T out.
Eigen::MatrixXd make_features(const Eigen::MatrixXd& frames, const FeatureOptions& o);
std::vector<Sentence> make_features(const std::vector<Sentence>& data, const FeatureOptions& o);

}  // namespace pbi::hmm
