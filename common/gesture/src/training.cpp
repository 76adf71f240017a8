#include "gesture/training.hpp"

#include <algorithm>
#include <cmath>

namespace pbi::gesture {

std::vector<hand::Angles> angles_of(const hand::SimulatedSentence& s)
{
    std::vector<hand::Angles> a;
    a.reserve(s.readings.size());
    for (const auto& r : s.readings) a.push_back(r.angles);
    return a;
}

hmm::Sentence to_sentence(const hand::SimulatedSentence& s, const std::string& name)
{
    return hmm::Sentence{name, features(angles_of(s)), s.labels};
}

std::vector<hand::UserProfile> training_users(const CorpusOptions& o)
{
    std::vector<hand::UserProfile> users;
    for (int u = 1; u <= o.users; ++u) {
        users.push_back(
            hand::UserProfile::random(hmm::numbered("train", u), o.base_seed + static_cast<std::uint64_t>(u)));
    }
    return users;
}

std::vector<hmm::Sentence> make_corpus(const CorpusOptions& o, int* isolated)
{
    const std::vector<hand::UserProfile> users = training_users(o);
    std::vector<hmm::Sentence> out;
    out.reserve(static_cast<size_t>(o.sentences + o.bootstrap));
    std::vector<std::string> symbols = hand::gesture_symbols();
    symbols.emplace_back(hand::kGarbage);
    for (int i = 0; i < o.bootstrap; ++i) {
        // The gesture recorded on its own: the recording starts and stops at its ends.
        const hand::UserProfile& u = users[static_cast<size_t>(i) % users.size()];
        const hand::Side side = (i / static_cast<int>(users.size())) % 2 == 0 ? hand::Side::kRight : hand::Side::kLeft;
        const std::string& sym = symbols[static_cast<size_t>(i) % symbols.size()];
        const std::uint64_t seed = o.base_seed * 104729 + static_cast<std::uint64_t>(i);
        const hand::SimulatedSentence iso = hand::simulate_isolated(u, side, sym, seed);
        const auto feats = features(angles_of(iso));
        // A waive or turn is recorded twice round: the second cycle starts without moving
        // into the gesture, which the preparation state's skip must learn.
        for (const hand::TruthWord& w : iso.truth) {
            if (w.symbol != sym) continue;
            out.push_back(hmm::Sentence{u.id + "/" + hmm::numbered("iso", i), feats.middleCols(w.start, w.end - w.start + 1),
                                        {sym}});
        }
    }
    if (isolated != nullptr) *isolated = static_cast<int>(out.size());
    for (int i = 0; i < o.sentences; ++i) {
        const hand::UserProfile& u = users[static_cast<size_t>(i) % users.size()];
        const hand::Side side = (i / static_cast<int>(users.size())) % 2 == 0 ? hand::Side::kRight : hand::Side::kLeft;
        const std::uint64_t seed = o.base_seed * 7919 + static_cast<std::uint64_t>(i);
        out.push_back(
            to_sentence(hand::simulate_sentence(u, side, o.sentence, seed), u.id + "/" + hmm::numbered("s", i)));
    }
    return out;
}

namespace {

// Keeps the skip of a preparation state alive: Baum-Welch never brings back a transition
// that reached zero.
void floor_entry_skips(hmm::ModelSet& ms, double floor)
{
    for (hmm::Unit& u : ms.mutable_units()) {
        if (u.num_states() < 2 || u.trans(0, 2) <= 0.0) continue;
        const double a = std::max(u.trans(0, 1), floor), b = std::max(u.trans(0, 2), floor);
        u.trans(0, 1) = a / (a + b);
        u.trans(0, 2) = b / (a + b);
    }
}

}  // namespace

base::Expected<hmm::ModelSet> train_models(const std::vector<hmm::Sentence>& corpus, const TrainPlan& plan,
                                           const Progress& progress)
{
    auto say = [&](const std::string& s) {
        if (progress) progress(s);
    };
    hmm::ModelSet ms = make_models(plan.shape);
    hmm::TrainOptions opt;
    opt.threads = plan.threads;
    opt.var_floor_fraction = plan.var_floor;
    auto stats = hmm::global_stats(corpus);
    if (!stats) return stats.error();
    hmm::flat_start(ms, *stats, opt);
    if (plan.bootstrap > 0) {
        const std::vector<hmm::Sentence> iso(corpus.begin(),
                                             corpus.begin() + std::min<long>(plan.bootstrap, static_cast<long>(corpus.size())));
        auto reports = hmm::train_isolated(ms, iso, plan.bootstrap_iterations, opt,
                                           [&](int it, const hmm::IterationReport& r) {
                                               say("isolated iteration " + std::to_string(it + 1) + ": log L/frame " +
                                                   std::to_string(r.per_frame()));
                                           });
        if (!reports) return reports.error();
        floor_entry_skips(ms, 0.2);
    } else if (base::Status s = hmm::init_uniform(ms, corpus, opt); !s) {
        return s.error();
    }
    int mixtures = plan.shape.mixtures;
    int stage = 0;
    for (;;) {
        for (int it = 0; it < plan.iterations; ++it) {
            auto r = hmm::embedded_iteration(ms, corpus, opt);
            if (!r) return r.error();
            floor_entry_skips(ms, 0.05);
            say("stage " + std::to_string(stage) + " iteration " + std::to_string(it + 1) + ": log L/frame " +
                std::to_string(r->per_frame()) + " over " + std::to_string(r->sentences) + " sentences, " +
                std::to_string(r->skipped) + " skipped");
        }
        if (mixtures >= plan.final_mixtures) break;
        mixtures = std::min(plan.final_mixtures, mixtures * 2);
        // split_mixtures splits every state; garbage keeps more components than that.
        hmm::split_mixtures(ms, mixtures);
        ++stage;
    }
    return ms;
}

base::Expected<hmm::MllrTransform> adapt_models(const hmm::ModelSet& base, const std::vector<hmm::Sentence>& data,
                                                const AdaptPlan& plan)
{
    hmm::MllrAdapter ad(base, plan.mllr);
    int used = 0;
    for (int pass = 0; pass < plan.passes; ++pass) {
        ad.restart();
        used = 0;
        for (const hmm::Sentence& s : data) {
            if (ad.add(s)) ++used;
        }
        ad.update();
    }
    if (used == 0) return base::Error("adaptation: none of the " + std::to_string(data.size()) +
                                      " sentences could be aligned to its labels");
    return ad.estimate();
}

}  // namespace pbi::gesture
