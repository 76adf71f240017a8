#include "gesture/decoder.hpp"

#include <algorithm>
#include <unordered_map>

namespace pbi::gesture {

namespace {
constexpr double kNone = hmm::kLogZero;
bool alive(double s) { return s > -1e299; }
}  // namespace

const SpottingDecoder::Token& SpottingDecoder::through_non_emitting(Word& x)
{
    const hmm::Chain& c = x.chain;
    x.pre[0] = Token{kNone, 0, -1};
    for (int n = 1; n < c.num_nodes(); ++n) {
        if (c.emitting(n)) continue;
        Token best{kNone, 0, -1};
        for (const int* a = c.in_begin(n); a != c.in_end(n); ++a) {
            const hmm::ChainArc& arc = c.arcs()[static_cast<size_t>(*a)];
            const Token& src = c.emitting(arc.from) ? x.tok[static_cast<size_t>(arc.from)] : x.pre[static_cast<size_t>(arc.from)];
            if (alive(src.score) && src.score + arc.logp > best.score) best = Token{src.score + arc.logp, src.start, src.link};
        }
        x.pre[static_cast<size_t>(n)] = best;
    }
    return x.pre[static_cast<size_t>(c.exit_node())];
}

base::Expected<SpottingDecoder> SpottingDecoder::create(const hmm::ModelSet& models, const DecoderOptions& options)
{
    if (models.words().empty()) return base::Error("spotting decoder: the model set has no words");
    if (base::Status s = models.validate(); !s) return s.error();
    SpottingDecoder d(models, options);
    for (const Word& w : d.words_) {
        // A word that can be passed without a frame would loop forever in one frame.
        bool emitting = false;
        for (const auto& n : w.chain.nodes()) emitting = emitting || n.row >= 0;
        if (!emitting) return base::Error("spotting decoder: a word has no emitting state");
    }
    return d;
}

SpottingDecoder::SpottingDecoder(const hmm::ModelSet& models, const DecoderOptions& options)
    : models_(&models), opt_(options), table_(models)
{
    for (int w = 0; w < static_cast<int>(models.words().size()); ++w) {
        const hmm::Word& word = models.words()[static_cast<size_t>(w)];
        Word x{hmm::Chain(models, word.units), {}, {}, {}};
        x.state.assign(static_cast<size_t>(x.chain.num_nodes()), -1);
        for (int n = 0; n < x.chain.num_nodes(); ++n) {
            const int row = x.chain.nodes()[static_cast<size_t>(n)].row;
            if (row >= 0) x.state[static_cast<size_t>(n)] = x.chain.emission_states()[static_cast<size_t>(row)];
        }
        words_.push_back(std::move(x));
        if (word.name == opt_.garbage) garbage_ = w;
    }
    reset();
}

void SpottingDecoder::reset()
{
    for (Word& w : words_) {
        w.tok.assign(static_cast<size_t>(w.chain.num_nodes()), Token{kNone, 0, -1});
        w.pre.assign(static_cast<size_t>(w.chain.num_nodes()), Token{kNone, 0, -1});
    }
    links_.clear();
    t_ = 0;
    decided_end_ = -1;
    decided_word_ = -1;
}

base::Expected<std::vector<hmm::RecognisedWord>> SpottingDecoder::push(const Eigen::Ref<const Eigen::VectorXd>& frame)
{
    if (frame.size() != models_->dim() || !frame.allFinite()) {
        return base::Error("spotting decoder: frame " + std::to_string(t_) + " has " + std::to_string(frame.size()) +
                           " values or a non-finite one; expected " + std::to_string(models_->dim()));
    }
    table_.compute_frame(frame, b_, scratch_);
    // Pass A: words that ended with the previous frame, through non-emitting nodes.
    Token start{kNone, t_, -1};
    int start_word = -1;
    if (t_ == 0) {
        start.score = 0.0;
    } else {
        for (int w = 0; w < static_cast<int>(words_.size()); ++w) {
            const Token& exit = through_non_emitting(words_[static_cast<size_t>(w)]);
            if (alive(exit.score) && exit.score > start.score) {
                start = exit;
                start_word = w;
            }
        }
        if (start_word >= 0) {
            links_.push_back(Link{start_word, start.start, t_ - 1, start.score, start.link});
            start.link = static_cast<int>(links_.size()) - 1;
            start.start = t_;
        }
    }
    // Pass B: into the emitting states for this frame.
    double best = kNone;
    for (Word& x : words_) {
        const hmm::Chain& c = x.chain;
        std::vector<Token> next(x.tok.size(), Token{kNone, 0, -1});
        x.pre[0] = alive(start.score) ? Token{start.score + opt_.word_insertion_penalty, t_, start.link} : Token{kNone, 0, -1};
        for (int n = 1; n < c.num_nodes(); ++n) {
            Token in{kNone, 0, -1};
            for (const int* a = c.in_begin(n); a != c.in_end(n); ++a) {
                const hmm::ChainArc& arc = c.arcs()[static_cast<size_t>(*a)];
                const Token& src = c.emitting(arc.from) ? x.tok[static_cast<size_t>(arc.from)] : x.pre[static_cast<size_t>(arc.from)];
                if (alive(src.score) && src.score + arc.logp > in.score) in = Token{src.score + arc.logp, src.start, src.link};
            }
            if (c.emitting(n)) {
                if (alive(in.score)) in.score += b_(x.state[static_cast<size_t>(n)]);
                next[static_cast<size_t>(n)] = in;
                best = std::max(best, in.score);
            } else {
                x.pre[static_cast<size_t>(n)] = in;
            }
        }
        x.tok.swap(next);
    }
    // Beam.
    for (Word& x : words_)
        for (Token& k : x.tok)
            if (alive(k.score) && k.score < best - opt_.beam) k.score = kNone;
    ++t_;
    std::vector<hmm::RecognisedWord> out;
    decide(out);
    if (t_ % 512 == 0) compact();
    return out;
}

bool SpottingDecoder::contains(const Token& t, const Link& w) const
{
    for (int l = t.link; l >= 0; l = links_[static_cast<size_t>(l)].prev) {
        const Link& k = links_[static_cast<size_t>(l)];
        if (k.end <= decided_end_) break;
        if (k.word == w.word && k.start <= w.end && w.start <= k.end) return true;
        if (k.end < w.start) break;
    }
    return false;
}

bool SpottingDecoder::in_garbage(int frames) const
{
    const Token* best = nullptr;
    const Word* best_word = nullptr;
    for (const Word& x : words_)
        for (const Token& k : x.tok)
            if (alive(k.score) && (best == nullptr || k.score > best->score)) best = &k, best_word = &x;
    if (best == nullptr) return true;
    if (best_word - words_.data() != garbage_ || t_ - best->start < frames) return false;
    // And nothing undecided before it.
    for (int l = best->link; l >= 0; l = links_[static_cast<size_t>(l)].prev) {
        const Link& k = links_[static_cast<size_t>(l)];
        if (covered(k)) break;
        if (k.word != garbage_) return false;
    }
    return true;
}

hmm::RecognisedWord SpottingDecoder::word_of(int l) const
{
    const Link& k = links_[static_cast<size_t>(l)];
    hmm::RecognisedWord r;
    r.word = k.word;
    r.name = models_->words()[static_cast<size_t>(k.word)].name;
    r.start = k.start;
    r.end = k.end;
    const double before = k.prev >= 0 ? links_[static_cast<size_t>(k.prev)].score : 0.0;
    r.score = k.score - before - opt_.word_insertion_penalty;
    return r;
}

void SpottingDecoder::decide(std::vector<hmm::RecognisedWord>& out)
{
    for (;;) {
        // The best token and the earliest undecided gesture on its history.
        const Token* best = nullptr;
        for (const Word& x : words_)
            for (const Token& k : x.tok)
                if (alive(k.score) && (best == nullptr || k.score > best->score)) best = &k;
        if (best == nullptr) return;
        int cand = -1;
        for (int l = best->link; l >= 0; l = links_[static_cast<size_t>(l)].prev) {
            const Link& k = links_[static_cast<size_t>(l)];
            if (covered(k)) break;
            if (k.word != garbage_) cand = l;
        }
        if (cand < 0) return;
        const Link w = links_[static_cast<size_t>(cand)];
        const double floor = best->score - opt_.margin;
        for (const Word& x : words_)
            for (const Token& k : x.tok)
                if (alive(k.score) && k.score >= floor && !contains(k, w)) return;
        out.push_back(word_of(cand));
        // Stay consistent with what was decided.
        for (Word& x : words_)
            for (Token& k : x.tok)
                if (alive(k.score) && !contains(k, w)) k.score = kNone;
        decided_end_ = w.end;
        decided_word_ = w.word;
    }
}

std::vector<hmm::RecognisedWord> SpottingDecoder::finish()
{
    std::vector<hmm::RecognisedWord> out;
    // As common/hmm: prefer hypotheses whose last word is complete (at a word's exit after
    // the last frame), else the best token with its word cut at the last frame.
    Token end{kNone, 0, -1};
    int end_word = -1;
    for (int w = 0; w < static_cast<int>(words_.size()); ++w) {
        const Token& e = through_non_emitting(words_[static_cast<size_t>(w)]);
        if (alive(e.score) && e.score > end.score) end = e, end_word = w;
    }
    if (end_word < 0) {
        for (int w = 0; w < static_cast<int>(words_.size()); ++w)
            for (const Token& k : words_[static_cast<size_t>(w)].tok)
                if (alive(k.score) && k.score > end.score) end = k, end_word = w;
    }
    if (end_word >= 0) {
        std::vector<int> chain;
        for (int l = end.link; l >= 0; l = links_[static_cast<size_t>(l)].prev) {
            if (covered(links_[static_cast<size_t>(l)])) break;
            chain.push_back(l);
        }
        for (auto it = chain.rbegin(); it != chain.rend(); ++it)
            if (links_[static_cast<size_t>(*it)].word != garbage_) out.push_back(word_of(*it));
        if (end_word != garbage_ && !(end_word == decided_word_ && end.start <= decided_end_)) {
            hmm::RecognisedWord r;
            r.word = end_word;
            r.name = models_->words()[static_cast<size_t>(end_word)].name;
            r.start = end.start;
            r.end = t_ - 1;
            r.score = end.score - (end.link >= 0 ? links_[static_cast<size_t>(end.link)].score : 0.0);
            out.push_back(r);
        }
    }
    reset();
    return out;
}

void SpottingDecoder::compact()
{
    // Links older than the last decision are never looked at again: cut the chains there.
    std::unordered_map<int, int> remap;
    std::vector<Link> kept;
    auto keep = [&](int l) {
        std::vector<int> path;
        while (l >= 0 && !remap.count(l)) {
            path.push_back(l);
            if (links_[static_cast<size_t>(l)].end <= decided_end_) break;
            l = links_[static_cast<size_t>(l)].prev;
        }
        for (auto it = path.rbegin(); it != path.rend(); ++it) {
            Link k = links_[static_cast<size_t>(*it)];
            if (k.end <= decided_end_ || k.prev < 0) {
                k.prev = -1;
            } else {
                k.prev = remap.at(k.prev);
            }
            remap[*it] = static_cast<int>(kept.size());
            kept.push_back(k);
        }
    };
    for (const Word& x : words_)
        for (const Token& k : x.tok)
            if (alive(k.score) && k.link >= 0) keep(k.link);
    for (Word& x : words_)
        for (Token& k : x.tok) k.link = alive(k.score) && k.link >= 0 ? remap.at(k.link) : -1;
    links_.swap(kept);
}

}  // namespace pbi::gesture
