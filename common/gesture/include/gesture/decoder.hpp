// A streaming token-passing decoder for the spotting network (Figure 9: any word, looped)
// that decides a gesture as soon as every likely hypothesis agrees it happened and ended.
//
// Why not hmm::Recognizer: it decides a word when every surviving token descends from the
// same word link, i.e. when even the exact last frame of the word is agreed by every token
// within the (wide) pruning beam; or it forces a decision max_delay frames after the word's
// end and drops the disagreeing tokens, garbage words included, which deletes gestures whose
// first frames still looked like garbage. On glove data the first waits ~12 frames (200 ms)
// after a gesture ends, the second with a short delay loses a third of the gestures.
//
// Here the search is the same (Viterbi token passing over the words' unit chains built with
// hmm::Chain, emissions from hmm::EmissionTable, word insertion penalty, beam pruning), and
// the decision rule is: the earliest undecided non-garbage word W on the best token's
// history is decided once every token within `margin` of the best has a word with W's name
// overlapping W in its own history (ended, not still going on). Tokens that contradict a
// decided word are then dropped, so later decisions stay consistent with it. Garbage words
// are never decided and never force anything.
//
// Borrowed: the ModelSet must outlive the decoder. Not thread-safe.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "base/status.hpp"
#include "hmm/chain.hpp"
#include "hmm/emission.hpp"
#include "hmm/model.hpp"
#include "hmm/recognizer.hpp"

namespace pbi::gesture {

struct DecoderOptions {
    double beam = 300.0;                  // log units below the best token
    double margin = 40.0;                 // log units: tokens that must agree before a decision
    double word_insertion_penalty = -10;  // log
    std::string garbage = "GBG";          // never decided
};

class SpottingDecoder {
public:
    // Every word of `models`, looped.
    static base::Expected<SpottingDecoder> create(const hmm::ModelSet& models, const DecoderOptions& options = {});

    // One frame; the gestures decided by it (frames counted from the first push after reset).
    base::Expected<std::vector<hmm::RecognisedWord>> push(const Eigen::Ref<const Eigen::VectorXd>& frame);
    // The undecided gestures of the best hypothesis; then reset().
    std::vector<hmm::RecognisedWord> finish();
    void reset();
    int frames() const { return t_; }
    // Whether the best token has been in the garbage word for at least `frames` frames, with
    // no undecided gesture before it (nothing would be lost by finishing here), e.g. to swap
    // models.
    bool in_garbage(int frames) const;

private:
    SpottingDecoder(const hmm::ModelSet& models, const DecoderOptions& options);

    struct Link {
        int word, start, end;
        double score;  // total at the word's end
        int prev;
    };
    struct Token {
        double score;
        int start;  // first frame of the current word
        int link;   // last completed word, -1 none
    };
    struct Word {
        hmm::Chain chain;
        std::vector<int> state;  // per node: global emitting state, -1 non-emitting
        std::vector<Token> tok;  // per node, tokens after the last frame (emitting nodes)
        std::vector<Token> pre;  // per node, scratch for non-emitting nodes
    };

    // Carries x's tokens through its non-emitting nodes (into x.pre); returns the token at
    // its exit node, the word just ended.
    static const Token& through_non_emitting(Word& x);
    bool contains(const Token& t, const Link& w) const;  // an overlapping same-name word, ended
    // Decided already: ends by the last decided word's end, or is that word with another end.
    bool covered(const Link& k) const
    {
        return k.end <= decided_end_ || (k.word == decided_word_ && k.start <= decided_end_);
    }
    void decide(std::vector<hmm::RecognisedWord>& out);
    hmm::RecognisedWord word_of(int link) const;
    void compact();

    const hmm::ModelSet* models_;
    DecoderOptions opt_;
    hmm::EmissionTable table_;
    std::vector<Word> words_;
    int garbage_ = -1;
    std::vector<Link> links_;
    int t_ = 0;
    int decided_end_ = -1;  // last frame of the last decided word
    int decided_word_ = -1;
    Eigen::VectorXd b_, scratch_;
};

}  // namespace pbi::gesture
