#include "hmm/synth.hpp"

#include <stdexcept>

#include "hmm/chain.hpp"

namespace pbi::hmm {

namespace {
int draw(const Eigen::RowVectorXd& p, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, p.sum());
  double x = u(rng);
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (p(i) <= 0) continue;
    x -= p(i);
    if (x <= 0) return static_cast<int>(i);
  }
  for (Eigen::Index i = p.size() - 1; i >= 0; --i) {
    if (p(i) > 0) return static_cast<int>(i);
  }
  return static_cast<int>(p.size()) - 1;
}
}  // namespace

Sample sample(const ModelSet& models, const std::vector<std::string>& labels, std::mt19937_64& rng,
              int max_frames) {
  std::vector<int> word_of_pos;
  auto units = units_of_words(models, labels, &word_of_pos);
  if (!units) throw std::invalid_argument(units.error().message());
  Sample out;
  out.sentence.labels = labels;
  out.word_end.assign(labels.size(), -1);
  std::vector<Eigen::VectorXd> frames;
  std::normal_distribution<double> z(0.0, 1.0);
  for (size_t k = 0; k < units->size(); ++k) {
    const int u = (*units)[k];
    const Unit& unit = models.units()[u];
    const int n = unit.num_states();
    int i = draw(unit.trans.row(0), rng);
    while (i != n + 1) {
      const State& st = unit.states[i - 1];
      const int m = draw(st.weights.transpose(), rng);
      Eigen::VectorXd x(models.dim());
      for (int d = 0; d < models.dim(); ++d) x(d) = st.means(d, m) + std::sqrt(st.vars(d, m)) * z(rng);
      frames.push_back(std::move(x));
      out.states.push_back(models.state_index(u, i - 1));
      if (static_cast<int>(frames.size()) >= max_frames) {
        // Leave as fast as possible: highest-numbered reachable successor.
        int j = n + 1;
        while (j > i && unit.trans(i, j) <= 0) --j;
        i = j == i ? n + 1 : j;
      } else {
        i = draw(unit.trans.row(i), rng);
      }
    }
    out.word_end[word_of_pos[k]] = static_cast<int>(frames.size()) - 1;
  }
  out.sentence.frames.resize(models.dim(), static_cast<Eigen::Index>(frames.size()));
  for (size_t t = 0; t < frames.size(); ++t) out.sentence.frames.col(static_cast<Eigen::Index>(t)) = frames[t];
  return out;
}

ModelSet random_model_set(int dim, int units, const Topology& topology, double spread,
                          std::mt19937_64& rng) {
  ModelSet ms(dim);
  std::normal_distribution<double> z(0.0, spread);
  std::uniform_real_distribution<double> v(0.5, 1.5);
  std::uniform_real_distribution<double> w(0.5, 1.5);
  for (int k = 0; k < units; ++k) {
    const int u = ms.add_unit(numbered("u", k), topology);
    for (State& st : ms.mutable_units()[u].states) {
      for (int m = 0; m < st.num_mixtures(); ++m) {
        for (int d = 0; d < dim; ++d) {
          st.means(d, m) = z(rng);
          st.vars(d, m) = v(rng);
        }
        st.weights(m) = w(rng);
      }
      st.weights /= st.weights.sum();
    }
  }
  ms.add_unit_words();
  return ms;
}

}  // namespace pbi::hmm
