// Token-passing recognition over a word network (HTK's HVite), streaming.
//
// A Network is a graph of word nodes and null (non-emitting) nodes with a start and an end
// node; loops, optional words (an arc around them) and a garbage word are ordinary parts of
// it. Every word is expanded into the Chain of its units. Each frame, tokens move along the
// chains; a token that leaves a word records a word link (word, start, end, score); entering
// a word costs the word insertion penalty. Tokens further than `beam` below the best are
// dropped.
//
// Streaming: push() one frame and get back the words that are decided: a word is decided
// when every surviving token descends from it (no later frame can change it), or, at the
// latest, max_delay frames after it ended (then tokens that disagree are dropped).
// finish() returns the rest of the best hypothesis. Borrowed: the ModelSet must outlive the
// Recognizer and not change while it runs. Not thread-safe.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "hmm/chain.hpp"
#include "hmm/emission.hpp"
#include "hmm/model.hpp"
#include "hmm/status.hpp"

namespace pbi::hmm {

class Network {
 public:
  int add_null();
  int add_word(int word);  // index into ModelSet::words()
  void link(int from, int to);
  void set_start(int n) { start_ = n; }
  void set_end(int n) { end_ = n; }

  // start -> each word -> end -> start: any sequence of the words (all words if empty),
  // for continuous spotting. Error names an unknown word.
  static Expected<Network> word_loop(const ModelSet& models, const std::vector<std::string>& words = {});
  // start -> w1 -> w2 -> ... -> end: one fixed sequence (words in `optional` may be skipped).
  static Expected<Network> sequence(const ModelSet& models, const std::vector<std::string>& words,
                                    const std::vector<bool>& optional = {});

  struct Node {
    int word = -1;  // -1: null node
  };
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<std::vector<int>>& next() const { return next_; }
  int start() const { return start_; }
  int end() const { return end_; }

  // Words exist and none can be passed without a frame; no cycle of null nodes only; start
  // and end are null nodes.
  Status validate(const ModelSet& models) const;

 private:
  std::vector<Node> nodes_;
  std::vector<std::vector<int>> next_;
  int start_ = -1, end_ = -1;
};

struct RecognizerOptions {
  double beam = 300.0;                 // log units below the best token; <= 0: no pruning
  double word_insertion_penalty = 0.0; // log, added on entering a word (negative: fewer words)
  int max_delay = 120;                 // frames after its end by which a word is decided (>= 1)
};

struct RecognisedWord {
  int word = -1;      // index into ModelSet::words()
  std::string name;
  int start = 0;      // first frame (0-based, counted from the first push after reset)
  int end = 0;        // last frame, inclusive
  double score = 0;   // log likelihood of the word's frames (penalty not included)
};

class Recognizer {
 public:
  // Validates the network; errors name the offending word or node.
  static Expected<Recognizer> create(const ModelSet& models, const Network& network,
                                     const RecognizerOptions& options = {});

  // One frame of models.dim() values. Returns the words decided by this frame, or an error
  // for a frame of the wrong size or with a non-finite value (the frame is then ignored).
  Expected<std::vector<RecognisedWord>> push(const Eigen::Ref<const Eigen::VectorXd>& frame);
  // The undecided rest of the best hypothesis (ending at the network end if any token got
  // there, else the best token with its current word cut at the last frame); then reset().
  std::vector<RecognisedWord> finish();
  void reset();
  int frames() const { return t_; }
  int active_tokens() const { return active_; }

 private:
  Recognizer(const ModelSet& models, const Network& network, const RecognizerOptions& options);

  struct Link {
    int word, start, end;
    double score;  // total score at the end of the word
    double prev_score;
    int prev, depth;
  };
  struct Inst {
    int node;        // network node
    int word;
    int begin;       // first global token slot
    int size;
  };
  int new_link(int inst, int word_start, int hist, double score);
  void decide(std::vector<RecognisedWord>& out);
  void emit_chain(int link, std::vector<RecognisedWord>& out);
  void compact();
  void start_tokens();

  const ModelSet* models_;
  Network net_;
  RecognizerOptions opt_;
  EmissionTable table_;
  std::vector<Chain> chains_;    // per instance
  std::vector<Inst> insts_;
  std::vector<int> inst_of_node_;  // network node -> instance or -1
  std::vector<int> null_order_;    // null nodes in topological order
  std::vector<std::vector<int>> prev_;  // network predecessors
  // Flattened chains: per slot
  std::vector<int> slot_state_;    // global emission state or -1
  std::vector<int> arc_begin_;     // per slot, into arc_from_/arc_logp_
  std::vector<int> arc_from_;      // slot
  std::vector<double> arc_logp_;
  // Tokens, current and next
  std::vector<double> score_, nscore_;
  std::vector<int> start_, nstart_, hist_, nhist_;
  std::vector<Link> links_;
  int decided_depth_ = 0;
  int t_ = 0;
  int active_ = 0;
  // per network node after the word-end step of the current frame
  std::vector<double> node_score_;
  std::vector<int> node_hist_;
  double end_score_ = kLogZero;
  int end_hist_ = -1;
  Eigen::VectorXd b_, scratch_;
};

// Forced alignment of a known label sequence (HVite -a): unit and word segments.
Expected<Alignment> force_align(const ModelSet& models, const std::vector<std::string>& labels,
                                const Eigen::MatrixXd& frames);

// Whole-utterance recognition: push every frame, then finish().
Expected<std::vector<RecognisedWord>> recognise(const ModelSet& models, const Network& network,
                                                const Eigen::MatrixXd& frames,
                                                const RecognizerOptions& options = {});

}  // namespace pbi::hmm
