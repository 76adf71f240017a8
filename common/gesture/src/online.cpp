#include "gesture/online.hpp"

#include "gesture/features.hpp"
#include "hmm/recognizer.hpp"

namespace pbi::gesture {

OnlineAdaptation::OnlineAdaptation(const hmm::ModelSet& base, const Options& options)
    : base_(&base), options_(options), current_(std::make_shared<hmm::ModelSet>(base))
{
}

std::shared_ptr<const hmm::ModelSet> OnlineAdaptation::add(hand::Side side, const hand::Angles& angles)
{
    std::vector<hand::Angles>& buf = buffer_[side == hand::Side::kLeft ? 0 : 1];
    buf.push_back(angles);
    if (static_cast<int>(buf.size()) < options_.chunk_frames) return nullptr;
    hmm::Sentence chunk{"online", features(buf), {}};
    buf.clear();
    auto net = hmm::Network::word_loop(*current_);
    if (!net) return nullptr;
    hmm::RecognizerOptions ro;
    ro.word_insertion_penalty = options_.penalty;
    auto words = hmm::recognise(*current_, *net, chunk.frames, ro);
    if (!words || words->empty()) return nullptr;
    for (const auto& w : *words) chunk.labels.push_back(w.name);
    last_labels_ = chunk.labels;
    chunks_.push_back(std::move(chunk));
    while (static_cast<int>(chunks_.size()) > options_.max_chunks) chunks_.pop_front();
    auto t = adapt_diagonal(*base_, std::vector<hmm::Sentence>(chunks_.begin(), chunks_.end()), options_.diag);
    if (!t) return nullptr;
    auto adapted = hmm::apply(*base_, *t);
    if (!adapted) return nullptr;
    current_ = std::make_shared<hmm::ModelSet>(std::move(*adapted));
    ++updates_;
    return current_;
}

}  // namespace pbi::gesture
