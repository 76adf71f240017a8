// Scoring like HTK's HResults: each hypothesis is aligned to its reference by dynamic
// programming with HTK's costs (substitution 10, deletion 7, insertion 7), and hits H,
// deletions D, substitutions S and insertions I are counted over N reference labels:
//   %Correct = H / N * 100,   %Accuracy = (H - I) / N * 100.
// A confusion matrix counts reference (rows) against hypothesis (columns) labels, with a
// deletion column and an insertion row.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pbi::hmm {

struct ScoreResult {
  int sentences = 0, sentences_correct = 0;
  int n = 0, hits = 0, deletions = 0, substitutions = 0, insertions = 0;
  std::vector<std::string> labels;  // sorted; confusion rows/columns in this order
  // (L+1) x (L+1): [ref][hyp]; column L = deleted, row L = inserted.
  Eigen::MatrixXi confusion;

  double percent_correct() const { return n > 0 ? 100.0 * hits / n : 0.0; }
  double percent_accuracy() const { return n > 0 ? 100.0 * (hits - insertions) / n : 0.0; }
  double percent_sentences() const { return sentences > 0 ? 100.0 * sentences_correct / sentences : 0.0; }
  // HResults-style text, with the confusion matrix.
  std::string report() const;
};

class Scorer {
 public:
  void add(const std::vector<std::string>& reference, const std::vector<std::string>& hypothesis);
  ScoreResult result() const;

 private:
  struct Pair {
    std::vector<std::string> ref, hyp;
  };
  std::vector<Pair> pairs_;
};

}  // namespace pbi::hmm
