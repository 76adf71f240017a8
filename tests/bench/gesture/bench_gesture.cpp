// pbi-bench-gesture [--quick] [--model FILE] [--save-model FILE]
//
// Trains gesture models as in thesis 4.2.3 on simulated training users (full: ~4,000
// sentences from three users; --quick: 300), then, on five simulated users never used in
// training (each its own seed and anatomy), streams glove samples through the spotter and
// prints, at the end, one line per figure:
//   BENCH gesture_word_accuracy_before <%>     HResults %Accuracy (insertions counted), base models
//   BENCH gesture_word_accuracy_after <%>      after supervised MLLR on 10 sentences per user
//   BENCH gesture_false_per_minute <1/min>     gestures spotted in garbage-only hand motion
//   BENCH gesture_pointing_error_median <cm>   floor target error, targets 1-4 m away
//   BENCH gesture_pointing_error_p90 <cm>
//   BENCH gesture_spotting_delay_median <ms>   true end of a gesture to its decision
//   BENCH gesture_spotting_delay_p99 <ms>
//   BENCH gesture_cpu_two_hands <%>            share of one core for two hands at 60 Hz
// Accuracy counts gestures only: garbage is not a word a person means.
//
// --validation scores five other held-out users (other seeds, other sentences) instead of
// the test users: training choices (variance floor, states, mixtures) are made on those, so
// the test users' figures stay an honest estimate (README.md, "Choosing the defaults").
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gesture/adapt.hpp"
#include "gesture/spotter.hpp"
#include "gesture/training.hpp"
#include "hmm/io.hpp"
#include "hmm/score.hpp"

using namespace pbi;
using namespace pbi::gesture;
using namespace pbi::hand;

namespace {

double thread_cpu_seconds()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wall_seconds()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double percentile(std::vector<double> v, double p)
{
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const double idx = p * static_cast<double>(v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(idx));
    const size_t hi = std::min(v.size() - 1, lo + 1);
    return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

constexpr std::int64_t kFrameNs = 16'666'667;

std::vector<HandSample> samples_of(const SimulatedSentence& s, std::int64_t t0, const std::string& user)
{
    std::vector<HandSample> out;
    for (size_t k = 0; k < s.readings.size(); ++k) {
        HandSample h;
        h.side = s.side;
        h.user_id = user;
        h.stamp_ns = t0 + static_cast<std::int64_t>(k) * kFrameNs;
        h.seq = static_cast<std::uint32_t>(k);
        h.angles = s.readings[k].angles;
        h.wrist = s.readings[k].wrist;
        out.push_back(h);
    }
    return out;
}

struct Figures {
    hmm::Scorer scorer;
    std::vector<double> delays_ms, point_err_cm;
    long false_alarms = 0;
    double garbage_minutes = 0;
};

// Streams one sentence through a fresh spotter; scores and measures it.
void run_sentence(const hmm::ModelSet& models, const SpotterOptions& so, const SimulatedSentence& s,
                  const std::string& user, Figures& fig)
{
    auto spotter = HandSpotter::create(models, s.side, so);
    if (!spotter) {
        std::fprintf(stderr, "%s\n", spotter.error().message().c_str());
        std::exit(1);
    }
    std::vector<SpottedGesture> got;
    for (const HandSample& h : samples_of(s, 1'000'000'000'000, user)) {
        for (auto& g : (*spotter)->push(h)) got.push_back(std::move(g));
    }
    for (auto& g : (*spotter)->finish()) got.push_back(std::move(g));
    std::vector<std::string> ref, hyp;
    for (const TruthWord& w : s.truth) {
        if (w.symbol != kGarbage) ref.push_back(w.symbol);
    }
    for (const SpottedGesture& g : got) hyp.push_back(g.symbol);
    fig.scorer.add(ref, hyp);
    for (const SpottedGesture& g : got) {
        // The true word of the same symbol that overlaps it most.
        const TruthWord* best = nullptr;
        long best_overlap = 0;
        for (const TruthWord& w : s.truth) {
            if (w.symbol != g.symbol) continue;
            const long overlap = std::min<long>(w.end, g.end_frame) - std::max<long>(w.start, g.start_frame) + 1;
            if (overlap > best_overlap) best = &w, best_overlap = overlap;
        }
        if (best == nullptr) continue;
        // decided_frame is the sample at which the decision came (features lag 2 frames).
        fig.delays_ms.push_back(static_cast<double>(g.decided_frame - best->end) * 1000.0 / kRateHz);
        if (best->target) {
            if (const Param* t = g.param("target")) fig.point_err_cm.push_back(100.0 * (t->points[0] - *best->target).norm());
        }
    }
}

void run_garbage(const hmm::ModelSet& models, const SpotterOptions& so, const SimulatedSentence& s, Figures& fig)
{
    auto spotter = HandSpotter::create(models, s.side, so);
    long n = 0;
    for (const HandSample& h : samples_of(s, 1'000'000'000'000, "garbage")) n += static_cast<long>((*spotter)->push(h).size());
    n += static_cast<long>((*spotter)->finish().size());
    fig.false_alarms += n;
    fig.garbage_minutes += static_cast<double>(s.readings.size()) / kRateHz / 60.0;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app("Gesture spotting benchmark on simulated users never used in training");
    bool quick = false;
    std::string model_path, save_path;
    int test_sentences = 0, train_sentences = 0;
    SpotterOptions so;
    app.add_flag("--quick", quick, "A short run (seconds to a minute)");
    app.add_option("--model", model_path, "Use this model file instead of training");
    app.add_option("--save-model", save_path, "Write the trained models here");
    app.add_option("--train-sentences", train_sentences, "Training sentences (default 4000, quick 300)");
    app.add_option("--test-sentences", test_sentences, "Test sentences per user (default 100, quick 15)");
    app.add_option("--penalty", so.word_insertion_penalty, "Word insertion penalty");
    app.add_option("--beam", so.beam, "Beam");
    app.add_option("--max-delay", so.max_delay, "Frames (hmm::Recognizer)");
    app.add_option("--margin", so.decision_margin, "Decision margin, log units (<= 0: hmm::Recognizer decides)");
    AdaptPlan aplan;
    app.add_option("--mllr-classes", aplan.mllr.max_classes, "MLLR regression classes");
    app.add_option("--mllr-occupancy", aplan.mllr.min_occupancy, "MLLR min occupancy");
    bool no_var = false;
    std::string adapt_kind = "diagonal-global";
    app.add_option("--adapt", adapt_kind, "diagonal-global, diagonal-units or mllr (common/hmm's full transforms)");
    app.add_flag("--mllr-no-variances", no_var, "Adapt means only");
    TrainPlan plan;
    app.add_option("--iterations", plan.iterations, "BW iterations per stage");
    app.add_option("--mixtures", plan.final_mixtures, "Final mixtures");
    app.add_option("--var-floor", plan.var_floor, "Variance floor, fraction of the global variance");
    app.add_option("--static-states", plan.shape.static_states, "Emitting states of a posture unit");
    app.add_option("--stroke-states", plan.shape.stroke_states, "Emitting states of a stroke (waive, turn)");
    app.add_option("--garbage-mixtures", plan.shape.garbage_mixtures, "Gaussians per garbage state");
    app.add_option("--threads", plan.threads, "Training threads");
    bool validation = false;
    app.add_flag("--validation", validation, "Score held-out validation users, not the test users");
    CorpusOptions co;
    app.add_option("--bootstrap", co.bootstrap, "Isolated-gesture sentences first");
    CLI11_PARSE(app, argc, argv);
    aplan.mllr.adapt_variances = !no_var;
    if (train_sentences <= 0) train_sentences = quick ? 300 : 4000;
    if (test_sentences <= 0) test_sentences = quick ? 15 : 100;
    const double garbage_seconds = quick ? 60 : 300;

    hmm::ModelSet models;
    if (!model_path.empty()) {
        auto m = hmm::load_models(model_path);
        if (!m) {
            std::fprintf(stderr, "%s\n", m.error().message().c_str());
            return 1;
        }
        models = std::move(*m);
    } else {
        co.sentences = train_sentences;
        const double t0 = wall_seconds();
        int isolated = 0;
        const auto corpus = make_corpus(co, &isolated);
        long frames = 0, words = 0;
        for (const auto& s : corpus) frames += s.frames.cols(), words += static_cast<long>(s.labels.size());
        std::fprintf(stderr, "corpus: %zu sentences, %ld labels, %ld frames (%.1f s)\n", corpus.size(), words, frames,
                     wall_seconds() - t0);
        plan.bootstrap = isolated;
        auto m = train_models(corpus, plan, [](const std::string& l) { std::fprintf(stderr, "  %s\n", l.c_str()); });
        if (!m) {
            std::fprintf(stderr, "%s\n", m.error().message().c_str());
            return 1;
        }
        models = std::move(*m);
        std::fprintf(stderr, "trained in %.1f s\n", wall_seconds() - t0);
        if (!save_path.empty()) {
            if (auto st = hmm::save_models(models, save_path); !st) std::fprintf(stderr, "%s\n", st.error().message().c_str());
        }
    }

    Figures before, after;
    // Test users 5000 + 31 u; validation users 6000 + 37 u, and other sentence seeds.
    const std::uint64_t vs = validation ? 1 : 0;
    for (int u = 0; u < 5; ++u) {
        const UserProfile user =
            validation ? UserProfile::random(hmm::numbered("val", u + 1), 6000 + static_cast<std::uint64_t>(u) * 37)
                       : UserProfile::random(hmm::numbered("test", u + 1), 5000 + static_cast<std::uint64_t>(u) * 31);
        std::vector<hmm::Sentence> adapt;
        for (int i = 0; i < 10; ++i) {
            adapt.push_back(to_sentence(simulate_sentence(user, i % 2 ? Side::kLeft : Side::kRight, {},
                                                          900000 + vs * 50000 + static_cast<std::uint64_t>(u * 100 + i)),
                                        "adapt"));
        }
        DiagonalAdaptOptions dop;
        dop.per_unit = adapt_kind == "diagonal-units";
        auto t = adapt_kind == "mllr" ? adapt_models(models, adapt, aplan) : adapt_diagonal(models, adapt, dop);
        if (!t) {
            std::fprintf(stderr, "%s\n", t.error().message().c_str());
            return 1;
        }
        auto adapted = hmm::apply(models, *t);
        if (!adapted) {
            std::fprintf(stderr, "%s\n", adapted.error().message().c_str());
            return 1;
        }
        for (int i = 0; i < test_sentences; ++i) {
            const SimulatedSentence s =
                simulate_sentence(user, i % 2 ? Side::kLeft : Side::kRight, {},
                                  700000 + vs * 3000000 + static_cast<std::uint64_t>(u) * 10000 + static_cast<std::uint64_t>(i));
            run_sentence(models, so, s, user.id, before);
            run_sentence(*adapted, so, s, user.id, after);
        }
        const SimulatedSentence g = simulate_garbage(user, u % 2 ? Side::kLeft : Side::kRight, garbage_seconds,
                                                  800000 + vs * 40000 + static_cast<std::uint64_t>(u));
        run_garbage(*adapted, so, g, after);
        std::fprintf(stderr, "%s: accuracy so far %.2f%% before, %.2f%% after; %ld false in %.1f min\n", user.id.c_str(),
                     before.scorer.result().percent_accuracy(), after.scorer.result().percent_accuracy(), after.false_alarms,
                     after.garbage_minutes);
    }
    const hmm::ScoreResult rb = before.scorer.result(), ra = after.scorer.result();
    std::fprintf(stderr, "before adaptation:\n%s", rb.report().c_str());
    std::fprintf(stderr, "after adaptation:\n%s", ra.report().c_str());

    // CPU: two hands of 60 Hz through the two-hand spotter.
    const UserProfile cpu_user = UserProfile::random("cpu", 4242);
    const SimulatedSentence l = simulate_sentence(cpu_user, Side::kLeft, {.min_gestures = 6, .max_gestures = 8}, 11);
    const SimulatedSentence r = simulate_sentence(cpu_user, Side::kRight, {.min_gestures = 6, .max_gestures = 8}, 12);
    auto both = GestureSpotter::create(models, so);
    const auto ls = samples_of(l, 0, "cpu"), rs = samples_of(r, 0, "cpu");
    const size_t n = std::min(ls.size(), rs.size());
    const int reps = quick ? 3 : 20;
    const double c0 = thread_cpu_seconds();
    for (int rep = 0; rep < reps; ++rep) {
        for (size_t k = 0; k < n; ++k) {
            HandSample a = ls[k], b = rs[k];
            a.stamp_ns = b.stamp_ns = (static_cast<std::int64_t>(rep * n + k)) * kFrameNs;
            (void)(*both)->push(a);
            (void)(*both)->push(b);
        }
    }
    const double cpu = thread_cpu_seconds() - c0;
    const double simulated = static_cast<double>(reps) * static_cast<double>(n) / kRateHz;

    std::printf("BENCH gesture_word_accuracy_before %.2f %%\n", rb.percent_accuracy());
    std::printf("BENCH gesture_word_accuracy_after %.2f %%\n", ra.percent_accuracy());
    std::printf("BENCH gesture_false_per_minute %.3f 1/min\n", static_cast<double>(after.false_alarms) / after.garbage_minutes);
    std::printf("BENCH gesture_pointing_error_median %.2f cm\n", percentile(after.point_err_cm, 0.5));
    std::printf("BENCH gesture_pointing_error_p90 %.2f cm\n", percentile(after.point_err_cm, 0.9));
    std::printf("BENCH gesture_spotting_delay_median %.1f ms\n", percentile(after.delays_ms, 0.5));
    std::printf("BENCH gesture_spotting_delay_p99 %.1f ms\n", percentile(after.delays_ms, 0.99));
    std::printf("BENCH gesture_cpu_two_hands %.3f %%\n", 100.0 * cpu / simulated);
    return 0;
}
