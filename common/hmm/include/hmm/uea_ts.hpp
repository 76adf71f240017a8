// The UEA/UCR time-series archive's `.ts` format (sktime's, Bagnall et al. 2018): read and
// write labelled multivariate series, so any archive classification dataset (NATOPS, ...)
// can be trained and scored by the HMM toolkit.
//
// Format: lines starting with '#' are comments; header lines start with '@' (@problemName,
// @timeStamps, @missing, @univariate, @dimensions, @equalLength, @seriesLength, @classLabel
// true <labels...>), then `@data` and one sample per line: the series of each dimension as
// comma-separated numbers, dimensions separated by ':', the class label last.
//
// Strict: every problem is one line "file:line: what, value; what to do". Refused: a value
// that is not a finite number (missing values '?' included), a sample with the wrong number
// of dimensions, dimensions of different lengths within a sample, a length other than
// @seriesLength when @equalLength is true, a label not declared in @classLabel, an unknown
// or malformed header, data before @data, time-stamped series ("(t,v)" pairs; not
// supported) and regression files (@classLabel false / @targetLabel). Blank lines are
// skipped. Nothing is half-loaded: an error returns no dataset.
#pragma once

#include <Eigen/Core>

#include <iosfwd>
#include <string>
#include <vector>

#include "hmm/status.hpp"
#include "hmm/train.hpp"

namespace pbi::hmm {

struct TsDataset {
  std::string problem_name;
  int dimensions = 0;                     // channels per frame
  int series_length = 0;                  // @seriesLength, 0 when not given
  bool equal_length = false;
  std::vector<std::string> class_labels;  // as declared, in order
  std::vector<Eigen::MatrixXd> series;    // per sample: dimensions x length (one column per frame)
  std::vector<std::string> labels;        // per sample
  std::vector<int> lines;                 // per sample: line number in the file (1-based)

  size_t size() const { return series.size(); }
};

// `name` is used in messages (usually the path).
Expected<TsDataset> parse_ts(std::istream& in, const std::string& name);
Expected<TsDataset> read_ts(const std::string& path);

// Writes `data` so that read_ts returns it again (numbers with 17 significant digits).
std::string serialize_ts(const TsDataset& data);
Status write_ts(const TsDataset& data, const std::string& path);

// One isolated training segment per sample, labelled with its class; named "name:line".
std::vector<Sentence> to_sentences(const TsDataset& data, const std::string& name);

}  // namespace pbi::hmm
