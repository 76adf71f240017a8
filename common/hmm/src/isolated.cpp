#include "hmm/isolated.hpp"

#include <algorithm>
#include <set>

namespace pbi::hmm {

Expected<ModelSet> train_classes(const std::vector<Sentence>& data, const IsolatedConfig& config,
                                 std::vector<IterationReport>* reports) {
  std::set<std::string> names;
  int dim = -1;
  for (const Sentence& s : data) {
    if (s.labels.size() != 1) {
      return Error(s.name + ": isolated training needs exactly one label per segment, found " +
                   std::to_string(s.labels.size()));
    }
    names.insert(s.labels[0]);
    if (dim < 0 && s.frames.cols() > 0) dim = static_cast<int>(s.frames.rows());
  }
  if (dim < 0) return Error("isolated training: no frames in " + std::to_string(data.size()) + " segments");
  if (config.topology.num_states < 1 || config.mixtures < 1 || config.iterations < 0) {
    return Error("isolated training: need at least one state and one mixture component");
  }
  ModelSet ms(dim);
  Topology topo = config.topology;
  topo.num_mixtures = 1;
  for (const auto& n : names) ms.add_unit(n, topo);
  ms.add_unit_words();
  auto first = train_isolated(ms, data, config.iterations, config.train);
  if (!first) return first.error();
  if (reports) reports->insert(reports->end(), first->begin(), first->end());
  int mix = 1;
  while (mix < config.mixtures) {
    mix = std::min(config.mixtures, mix * 2);
    split_mixtures(ms, mix);
    for (int i = 0; i < config.iterations; ++i) {
      auto r = embedded_iteration(ms, data, config.train);
      if (!r) return r.error();
      if (reports) reports->push_back(std::move(r.value()));
    }
  }
  return ms;
}

IsolatedClassifier::IsolatedClassifier(const ModelSet& models) : models_(&models), table_(models) {
  for (const Word& w : models.words()) chains_.emplace_back(models, w.units);
}

Expected<IsolatedClassifier::Result> IsolatedClassifier::classify(const Eigen::MatrixXd& frames,
                                                                  const std::string& name) const {
  if (frames.rows() != models_->dim()) {
    return Error(name + ": " + std::to_string(frames.rows()) + " channels, the models " + std::to_string(models_->dim()));
  }
  if (frames.cols() == 0) return Error(name + ": no frames");
  if (Status s = check_frames(frames, name); !s) return s.error();
  Result r;
  r.log_likelihood.assign(chains_.size(), kLogZero);
  double best = kLogZero;
  Eigen::MatrixXd gauss, ll;
  for (size_t w = 0; w < chains_.size(); ++w) {
    table_.compute(frames, chains_[w].emission_states(), gauss, ll);
    const double lp = forward(chains_[w], ll, nullptr);
    r.log_likelihood[w] = lp;
    if (!is_log_zero(lp) && (r.word < 0 || lp > best)) {
      best = lp;
      r.word = static_cast<int>(w);
    }
  }
  if (r.word >= 0) r.name = models_->words()[static_cast<size_t>(r.word)].name;
  return r;
}

}  // namespace pbi::hmm
