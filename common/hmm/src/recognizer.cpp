#include "hmm/recognizer.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hmm/train.hpp"

namespace pbi::hmm {

int Network::add_null() {
  nodes_.push_back(Node{-1});
  next_.emplace_back();
  return static_cast<int>(nodes_.size()) - 1;
}

int Network::add_word(int word) {
  nodes_.push_back(Node{word});
  next_.emplace_back();
  return static_cast<int>(nodes_.size()) - 1;
}

void Network::link(int from, int to) { next_[from].push_back(to); }

Expected<Network> Network::word_loop(const ModelSet& models, const std::vector<std::string>& words) {
  Network net;
  const int s = net.add_null(), e = net.add_null();
  net.set_start(s);
  net.set_end(e);
  std::vector<int> ids;
  if (words.empty()) {
    for (int w = 0; w < static_cast<int>(models.words().size()); ++w) ids.push_back(w);
  } else {
    for (const auto& name : words) {
      const int w = models.find_word(name);
      if (w < 0) return Error("word loop: '" + name + "' is not a word of the model set");
      ids.push_back(w);
    }
  }
  for (int w : ids) {
    const int n = net.add_word(w);
    net.link(s, n);
    net.link(n, e);
  }
  net.link(e, s);
  return net;
}

Expected<Network> Network::sequence(const ModelSet& models, const std::vector<std::string>& words,
                                    const std::vector<bool>& optional) {
  Network net;
  int prev = net.add_null();
  net.set_start(prev);
  for (size_t i = 0; i < words.size(); ++i) {
    const int w = models.find_word(words[i]);
    if (w < 0) return Error("word sequence: '" + words[i] + "' is not a word of the model set");
    const int n = net.add_word(w);
    const int after = net.add_null();
    net.link(prev, n);
    net.link(n, after);
    if (i < optional.size() && optional[i]) net.link(prev, after);
    prev = after;
  }
  net.set_end(prev);
  return net;
}

Status Network::validate(const ModelSet& models) const {
  const int nn = static_cast<int>(nodes_.size());
  if (start_ < 0 || start_ >= nn || end_ < 0 || end_ >= nn) return Error("network: start or end node not set");
  if (nodes_[start_].word >= 0 || nodes_[end_].word >= 0) return Error("network: start and end must be null nodes");
  for (int n = 0; n < nn; ++n) {
    const int w = nodes_[n].word;
    if (w >= static_cast<int>(models.words().size())) {
      return Error("network node " + std::to_string(n) + ": word #" + std::to_string(w) + " does not exist");
    }
    for (int m : next_[n]) {
      if (m < 0 || m >= nn) return Error("network node " + std::to_string(n) + ": arc to missing node " + std::to_string(m));
    }
    if (w < 0) continue;
    // A word that can be passed without a frame would make a zero-frame loop.
    const Chain c(models, models.words()[w].units);
    std::vector<bool> reach(c.num_nodes(), false);
    reach[0] = true;
    for (int k = 1; k < c.num_nodes(); ++k) {
      if (c.emitting(k)) continue;
      for (const int* p = c.in_begin(k); p != c.in_end(k); ++p) {
        const int from = c.arcs()[*p].from;
        if (!c.emitting(from) && reach[from]) reach[k] = true;
      }
    }
    if (reach[c.exit_node()]) {
      return Error("network: word '" + models.words()[w].name +
                   "' can be passed without a frame (all its units are tees); give it an emitting unit");
    }
  }
  // No cycle through null nodes only (Kahn's algorithm on the null subgraph).
  std::vector<int> indeg(nn, 0);
  for (int n = 0; n < nn; ++n) {
    if (nodes_[n].word >= 0) continue;
    for (int m : next_[n]) if (nodes_[m].word < 0) ++indeg[m];
  }
  std::vector<int> todo;
  int seen = 0, nulls = 0;
  for (int n = 0; n < nn; ++n) {
    if (nodes_[n].word < 0) {
      ++nulls;
      if (indeg[n] == 0) todo.push_back(n);
    }
  }
  while (!todo.empty()) {
    const int n = todo.back();
    todo.pop_back();
    ++seen;
    for (int m : next_[n]) {
      if (nodes_[m].word < 0 && --indeg[m] == 0) todo.push_back(m);
    }
  }
  if (seen != nulls) return Error("network: a cycle of null nodes has no word on it");
  return Status::Ok();
}

Expected<Recognizer> Recognizer::create(const ModelSet& models, const Network& network,
                                        const RecognizerOptions& options) {
  if (Status st = models.validate(); !st) return st.error();
  if (Status st = network.validate(models); !st) return st.error();
  if (options.max_delay < 1) return Error("recognizer: max_delay " + std::to_string(options.max_delay) + " must be >= 1");
  return Recognizer(models, network, options);
}

Recognizer::Recognizer(const ModelSet& models, const Network& network, const RecognizerOptions& options)
    : models_(&models), net_(network), opt_(options), table_(models) {
  const int nn = static_cast<int>(net_.nodes().size());
  inst_of_node_.assign(nn, -1);
  prev_.assign(nn, {});
  for (int n = 0; n < nn; ++n)
    for (int m : net_.next()[n]) prev_[m].push_back(n);
  int slots = 0;
  for (int n = 0; n < nn; ++n) {
    const int w = net_.nodes()[n].word;
    if (w < 0) continue;
    chains_.emplace_back(models, models.words()[w].units);
    const Chain& c = chains_.back();
    inst_of_node_[n] = static_cast<int>(insts_.size());
    insts_.push_back(Inst{n, w, slots, c.num_nodes()});
    for (int k = 0; k < c.num_nodes(); ++k) {
      slot_state_.push_back(c.emitting(k) ? c.emission_states()[c.nodes()[k].row] : -1);
      arc_begin_.push_back(static_cast<int>(arc_from_.size()));
      for (const int* p = c.in_begin(k); p != c.in_end(k); ++p) {
        arc_from_.push_back(slots + c.arcs()[*p].from);
        arc_logp_.push_back(c.arcs()[*p].logp);
      }
    }
    slots += c.num_nodes();
  }
  arc_begin_.push_back(static_cast<int>(arc_from_.size()));
  // Null nodes in topological order of the null subgraph.
  std::vector<int> indeg(nn, 0);
  for (int n = 0; n < nn; ++n) {
    if (net_.nodes()[n].word >= 0) continue;
    for (int m : net_.next()[n]) if (net_.nodes()[m].word < 0) ++indeg[m];
  }
  std::vector<int> todo;
  for (int n = 0; n < nn; ++n) if (net_.nodes()[n].word < 0 && indeg[n] == 0) todo.push_back(n);
  while (!todo.empty()) {
    const int n = todo.front();
    todo.erase(todo.begin());
    null_order_.push_back(n);
    for (int m : net_.next()[n]) if (net_.nodes()[m].word < 0 && --indeg[m] == 0) todo.push_back(m);
  }
  score_.assign(slots, kLogZero);
  nscore_ = score_;
  start_.assign(slots, 0);
  nstart_ = start_;
  hist_.assign(slots, -1);
  nhist_ = hist_;
  node_score_.assign(nn, kLogZero);
  node_hist_.assign(nn, -1);
  reset();
}

void Recognizer::reset() {
  std::fill(score_.begin(), score_.end(), kLogZero);
  links_.clear();
  decided_depth_ = 0;
  t_ = 0;
  end_score_ = kLogZero;
  end_hist_ = -1;
  start_tokens();
}

namespace {
inline bool alive(double s) { return s > -1.0e299; }
}  // namespace

void Recognizer::start_tokens() {
  std::fill(node_score_.begin(), node_score_.end(), kLogZero);
  std::fill(node_hist_.begin(), node_hist_.end(), -1);
  node_score_[net_.start()] = 0.0;
  for (int n : null_order_) {
    for (int p : prev_[n]) {
      if (net_.nodes()[p].word < 0 && node_score_[p] > node_score_[n]) {
        node_score_[n] = node_score_[p];
        node_hist_[n] = node_hist_[p];
      }
    }
  }
  for (const Inst& in : insts_) {
    double best = kLogZero;
    int hist = -1;
    for (int p : prev_[in.node]) {
      if (net_.nodes()[p].word < 0 && node_score_[p] > best) {
        best = node_score_[p];
        hist = node_hist_[p];
      }
    }
    if (!alive(best)) continue;
    score_[in.begin] = best + opt_.word_insertion_penalty;
    start_[in.begin] = 0;
    hist_[in.begin] = hist;
    // Through leading tee units.
    for (int k = 1; k < in.size; ++k) {
      const int s = in.begin + k;
      if (slot_state_[s] >= 0) continue;
      for (int a = arc_begin_[s]; a < arc_begin_[s + 1]; ++a) {
        const int f = arc_from_[a];
        if (slot_state_[f] < 0 && alive(score_[f]) && score_[f] + arc_logp_[a] > score_[s]) {
          score_[s] = score_[f] + arc_logp_[a];
          start_[s] = start_[f];
          hist_[s] = hist_[f];
        }
      }
    }
  }
  active_ = 0;
  for (double s : score_) active_ += alive(s);
}

int Recognizer::new_link(int inst, int word_start, int hist, double score) {
  Link l;
  l.word = insts_[inst].word;
  l.start = word_start;
  l.end = t_;
  l.score = score;
  l.prev_score = hist >= 0 ? links_[hist].score : 0.0;
  l.prev = hist;
  l.depth = (hist >= 0 ? links_[hist].depth : decided_depth_) + 1;
  links_.push_back(l);
  return static_cast<int>(links_.size()) - 1;
}

Expected<std::vector<RecognisedWord>> Recognizer::push(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != models_->dim()) {
    return Error("recognizer: frame " + std::to_string(t_ + 1) + " has " + std::to_string(x.size()) +
                 " values, the models " + std::to_string(models_->dim()));
  }
  for (Eigen::Index d = 0; d < x.size(); ++d) {
    if (!std::isfinite(x(d))) {
      std::ostringstream os;
      os << "recognizer: frame " << t_ + 1 << " channel " << d + 1 << " is " << x(d) << "; frame ignored";
      return Error(os.str());
    }
  }
  table_.compute_frame(x, b_, scratch_);
  std::fill(nscore_.begin(), nscore_.end(), kLogZero);
  const int total = static_cast<int>(score_.size());
  double best = kLogZero;
  // 1. Within words.
  for (const Inst& in : insts_) {
    for (int k = 1; k < in.size; ++k) {
      const int s = in.begin + k;
      const bool emit = slot_state_[s] >= 0;
      const std::vector<double>& src = emit ? score_ : nscore_;
      const std::vector<int>& sst = emit ? start_ : nstart_;
      const std::vector<int>& shi = emit ? hist_ : nhist_;
      double v = kLogZero;
      int arg = -1;
      for (int a = arc_begin_[s]; a < arc_begin_[s + 1]; ++a) {
        const int f = arc_from_[a];
        if (!alive(src[f])) continue;
        const double c = src[f] + arc_logp_[a];
        if (c > v) {
          v = c;
          arg = f;
        }
      }
      if (arg < 0) continue;
      if (emit) {
        v += b_(slot_state_[s]);
        best = std::max(best, v);
      }
      nscore_[s] = v;
      nstart_[s] = sst[arg];
      nhist_[s] = shi[arg];
    }
  }
  // 2. Beam.
  const double floor = opt_.beam > 0 && alive(best) ? best - opt_.beam : kLogZero;
  for (int s = 0; s < total; ++s) {
    if (nscore_[s] < floor) nscore_[s] = kLogZero;
  }
  // 3. Word ends, null nodes, word entries.
  std::fill(node_score_.begin(), node_score_.end(), kLogZero);
  std::fill(node_hist_.begin(), node_hist_.end(), -1);
  for (int i = 0; i < static_cast<int>(insts_.size()); ++i) {
    const Inst& in = insts_[i];
    const int ex = in.begin + in.size - 1;
    if (!alive(nscore_[ex])) continue;
    node_score_[in.node] = nscore_[ex];
    node_hist_[in.node] = new_link(i, nstart_[ex], nhist_[ex], nscore_[ex]);
  }
  for (int n : null_order_) {
    for (int p : prev_[n]) {
      if (node_score_[p] > node_score_[n]) {
        node_score_[n] = node_score_[p];
        node_hist_[n] = node_hist_[p];
      }
    }
  }
  end_score_ = node_score_[net_.end()];
  end_hist_ = node_hist_[net_.end()];
  for (const Inst& in : insts_) {
    double v = kLogZero;
    int hist = -1;
    for (int p : prev_[in.node]) {
      if (node_score_[p] > v) {
        v = node_score_[p];
        hist = node_hist_[p];
      }
    }
    if (!alive(v)) continue;
    v += opt_.word_insertion_penalty;
    if (v < floor) continue;
    nscore_[in.begin] = v;
    nstart_[in.begin] = t_ + 1;
    nhist_[in.begin] = hist;
    for (int k = 1; k < in.size - 1; ++k) {  // through tee units at the start of the word
      const int s = in.begin + k;
      if (slot_state_[s] >= 0) continue;
      for (int a = arc_begin_[s]; a < arc_begin_[s + 1]; ++a) {
        const int f = arc_from_[a];
        if (slot_state_[f] < 0 && alive(nscore_[f]) && nscore_[f] + arc_logp_[a] > nscore_[s]) {
          nscore_[s] = nscore_[f] + arc_logp_[a];
          nstart_[s] = nstart_[f];
          nhist_[s] = nhist_[f];
        }
      }
    }
  }
  std::swap(score_, nscore_);
  std::swap(start_, nstart_);
  std::swap(hist_, nhist_);
  active_ = 0;
  for (int s = 0; s < total; ++s) active_ += alive(score_[s]);
  std::vector<RecognisedWord> out;
  decide(out);
  ++t_;
  if (links_.size() > 4096 && t_ % 256 == 0) compact();
  return out;
}

void Recognizer::emit_chain(int link, std::vector<RecognisedWord>& out) {
  std::vector<int> chain;
  for (int l = link; l >= 0 && links_[l].depth > decided_depth_; l = links_[l].prev) chain.push_back(l);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const Link& l = links_[*it];
    out.push_back(RecognisedWord{l.word, models_->words()[l.word].name, l.start, l.end,
                                 l.score - l.prev_score - opt_.word_insertion_penalty});
  }
  if (!chain.empty()) decided_depth_ = links_[link].depth;
}

void Recognizer::decide(std::vector<RecognisedWord>& out) {
  const int total = static_cast<int>(score_.size());
  // Common ancestor of every surviving token's history.
  std::vector<int> h;
  bool root = false;
  for (int s = 0; s < total; ++s) {
    if (!alive(score_[s])) continue;
    if (hist_[s] < 0) {
      root = true;
      break;
    }
    if (std::find(h.begin(), h.end(), hist_[s]) == h.end()) h.push_back(hist_[s]);
  }
  if (!root && !h.empty()) {
    while (h.size() > 1) {
      int deepest = 0;
      for (int l : h) deepest = std::max(deepest, links_[l].depth);
      std::vector<int> nh;
      bool hit_root = false;
      for (int l : h) {
        const int up = links_[l].depth == deepest ? links_[l].prev : l;
        if (up < 0) {
          hit_root = true;
          break;
        }
        if (std::find(nh.begin(), nh.end(), up) == nh.end()) nh.push_back(up);
      }
      if (hit_root) {
        h.clear();
        break;
      }
      h.swap(nh);
    }
    if (h.size() == 1 && links_[h[0]].depth > decided_depth_) {
      emit_chain(h[0], out);
      links_[h[0]].prev = -1;
    }
  }
  // Bounded delay: force the oldest undecided word of the best token.
  for (;;) {
    int bs = -1;
    for (int s = 0; s < total; ++s) {
      if (alive(score_[s]) && (bs < 0 || score_[s] > score_[bs])) bs = s;
    }
    if (bs < 0) return;
    int oldest = -1;
    for (int l = hist_[bs]; l >= 0 && links_[l].depth > decided_depth_; l = links_[l].prev) oldest = l;
    if (oldest < 0 || t_ - links_[oldest].end < opt_.max_delay) return;
    const int depth = links_[oldest].depth;
    emit_chain(oldest, out);
    links_[oldest].prev = -1;
    for (int s = 0; s < total; ++s) {
      if (!alive(score_[s])) continue;
      int l = hist_[s];
      while (l >= 0 && links_[l].depth > depth) l = links_[l].prev;
      if (l != oldest) score_[s] = kLogZero;
    }
  }
}

void Recognizer::compact() {
  std::vector<int> remap(links_.size(), -1);
  auto mark = [&](int l) {
    for (; l >= 0 && remap[l] < 0; l = links_[l].prev) remap[l] = 0;
  };
  for (size_t s = 0; s < score_.size(); ++s) if (alive(score_[s])) mark(hist_[s]);
  mark(end_hist_);
  std::vector<Link> kept;
  for (size_t l = 0; l < links_.size(); ++l) {
    if (remap[l] < 0) continue;
    remap[l] = static_cast<int>(kept.size());
    kept.push_back(links_[l]);
  }
  for (Link& l : kept) if (l.prev >= 0) l.prev = remap[l.prev];
  for (size_t s = 0; s < score_.size(); ++s) hist_[s] = alive(score_[s]) && hist_[s] >= 0 ? remap[hist_[s]] : -1;
  end_hist_ = end_hist_ >= 0 ? remap[end_hist_] : -1;
  links_.swap(kept);
}

std::vector<RecognisedWord> Recognizer::finish() {
  std::vector<RecognisedWord> out;
  if (t_ > 0 && alive(end_score_)) {
    emit_chain(end_hist_, out);
  } else {
    int bs = -1;
    for (int s = 0; s < static_cast<int>(score_.size()); ++s) {
      if (alive(score_[s]) && (bs < 0 || score_[s] > score_[bs])) bs = s;
    }
    if (bs >= 0) {
      emit_chain(hist_[bs], out);
      int inst = 0;
      while (inst + 1 < static_cast<int>(insts_.size()) && insts_[inst + 1].begin <= bs) ++inst;
      if (start_[bs] < t_) {
        const double prev = hist_[bs] >= 0 ? links_[hist_[bs]].score : 0.0;
        out.push_back(RecognisedWord{insts_[inst].word, models_->words()[insts_[inst].word].name,
                                     start_[bs], t_ - 1, score_[bs] - prev - opt_.word_insertion_penalty});
      }
    }
  }
  reset();
  return out;
}

Expected<Alignment> force_align(const ModelSet& models, const std::vector<std::string>& labels,
                                const Eigen::MatrixXd& frames) {
  std::vector<int> wop;
  auto units = units_of_words(models, labels, &wop);
  if (!units) return units.error();
  if (frames.rows() != models.dim()) {
    return Error("alignment: frames have " + std::to_string(frames.rows()) + " channels, the models " +
                 std::to_string(models.dim()));
  }
  if (Status st = check_frames(frames, "alignment"); !st) return st.error();
  const Chain chain(models, *units);
  const EmissionTable table(models);
  Eigen::MatrixXd g, ll;
  table.compute(frames, chain.emission_states(), g, ll);
  Alignment al = align(chain, ll, wop);
  if (is_log_zero(al.log_likelihood)) {
    return Error("alignment: " + std::to_string(frames.cols()) + " frames cannot pass through the " +
                 std::to_string(labels.size()) + " labels");
  }
  return al;
}

Expected<std::vector<RecognisedWord>> recognise(const ModelSet& models, const Network& network,
                                                const Eigen::MatrixXd& frames,
                                                const RecognizerOptions& options) {
  auto rec = Recognizer::create(models, network, options);
  if (!rec) return rec.error();
  std::vector<RecognisedWord> out;
  for (Eigen::Index t = 0; t < frames.cols(); ++t) {
    auto w = rec->push(frames.col(t));
    if (!w) return w.error();
    out.insert(out.end(), w->begin(), w->end());
  }
  auto rest = rec->finish();
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

}  // namespace pbi::hmm
