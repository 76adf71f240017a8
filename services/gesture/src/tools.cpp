#include "gesture_service/tools.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "gesture/adapt.hpp"
#include "hmm/io.hpp"

namespace pbi::gesture_service {

namespace {

// The one line a failed tool prints, and its exit code.
int failed(const char* verb, const std::string& why)
{
    std::fprintf(stderr, "pbi-gesture %s: %s\n", verb, why.c_str());
    return 1;
}

}  // namespace

int train(const std::string& out, const gesture::CorpusOptions& co, int threads)
{
    int isolated = 0;
    std::fprintf(stderr, "simulating %d isolated recordings and %d sentences of %d training users\n", co.bootstrap,
                 co.sentences, co.users);
    const auto corpus = gesture::make_corpus(co, &isolated);
    gesture::TrainPlan plan;
    plan.bootstrap = isolated;
    plan.threads = threads;
    auto models = gesture::train_models(corpus, plan, [](const std::string& l) { std::fprintf(stderr, "  %s\n", l.c_str()); });
    if (!models) {
        return failed("train", models.error().message());
    }
    if (hmm::Status s = hmm::save_models(*models, out); !s) {
        return failed("train", s.error().message());
    }
    std::fprintf(stderr, "wrote %s\n", out.c_str());
    return 0;
}

std::vector<hmm::Sentence> user_sentences(int user_seed, int sentences, const gesture::CorpusOptions& co)
{
    if (user_seed < 0) {
        gesture::CorpusOptions c = co;
        c.sentences = sentences;
        c.bootstrap = 0;
        return gesture::make_corpus(c);
    }
    const hand::UserProfile user = hand::UserProfile::random(hmm::numbered("user", user_seed), static_cast<std::uint64_t>(user_seed));
    std::vector<hmm::Sentence> out;
    for (int i = 0; i < sentences; ++i) {
        out.push_back(gesture::to_sentence(
            hand::simulate_sentence(user, i % 2 ? hand::Side::kLeft : hand::Side::kRight, {},
                                    static_cast<std::uint64_t>(user_seed) * 1000003 + static_cast<std::uint64_t>(i)),
            hmm::numbered("s", i)));
    }
    return out;
}

int write_corpus(const std::string& dir, int user_seed, int sentences, const gesture::CorpusOptions& co)
{
    std::filesystem::create_directories(dir);
    std::ofstream manifest(std::filesystem::path(dir) / "manifest.txt");
    std::ofstream dict(std::filesystem::path(dir) / "dict.txt");
    dict << gesture::dictionary_text();
    int i = 0;
    for (const hmm::Sentence& s : user_sentences(user_seed, sentences, co)) {
        const std::string file = hmm::numbered("s", i++) + ".txt";
        if (hmm::Status st = hmm::write_frames(s.frames, (std::filesystem::path(dir) / file).string()); !st) {
            return failed("corpus", st.error().message());
        }
        manifest << file;
        for (const std::string& l : s.labels) manifest << ' ' << l;
        manifest << '\n';
    }
    if (!manifest || !dict) {
        return failed("corpus", dir + ": cannot write manifest.txt or dict.txt");
    }
    std::fprintf(stderr, "wrote %d sentences, manifest.txt and dict.txt to %s\n", i, dir.c_str());
    return 0;
}

int adapt(const std::string& models_path, int user_seed, int sentences, const std::string& out)
{
    auto models = hmm::load_models(models_path);
    if (!models) {
        return failed("adapt", models.error().message());
    }
    gesture::DiagonalAdaptReport rep;
    auto t = gesture::adapt_diagonal(*models, user_sentences(user_seed, sentences, {}), {}, &rep);
    if (!t) {
        return failed("adapt", t.error().message());
    }
    if (hmm::Status s = hmm::save_transform(*t, out); !s) {
        return failed("adapt", s.error().message());
    }
    std::fprintf(stderr, "wrote %s (%d sentences, %ld frames)\n", out.c_str(), rep.sentences_used, rep.frames);
    return 0;
}

}  // namespace pbi::gesture_service
