// pbi-gesture: gesture spotting on pbi/glove, events on pbi/gesture (gesture_service.hpp).
//   pbi-gesture --config deploy/gesture.yaml [--echo]     the service
//   pbi-gesture train --out deploy/models/gesture.hmm     models from simulated training users
//   pbi-gesture corpus --out DIR                          the same data for `pbi model train`
//   pbi-gesture adapt --models M --user-seed S --out T    a new (simulated) user's transform
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>
#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>
#include <spdlog/spdlog.h>

#include "app/log.hpp"
#include "app/refusals.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "gesture_service.hpp"
#include "hand/adapt.hpp"
#include "hand/training.hpp"
#include "hmm/io.hpp"

namespace {

using namespace pbi;

std::int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

int serve(app::ShutdownSignal& shutdown, const std::string& config_path, const std::string& log_level,
          const std::string& models, bool echo)
{
    gesture::GestureConfig config;
    std::unique_ptr<gesture::GestureService> service;
    try {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        config = gesture::GestureConfig::load(file);
        if (!models.empty()) config.models = models;
        if (!log_level.empty()) config.log_level = log_level;
        app::init_logging("pbi-gesture", config.log_level);
        service = gesture::GestureService::create(config);
    } catch (const std::exception& e) {
        std::cerr << "pbi-gesture: " << e.what() << "\n";
        return 2;
    }
    spdlog::info("models {} loaded{}", config.models, config.transform.empty() ? "" : ", transform " + config.transform);

    std::mutex mu;
    std::condition_variable cv;
    std::deque<std::pair<msg::GloveSample, std::int64_t>> queue;  // guarded by mu
    bool stop = false;                                            // guarded by mu
    bus::Participant participant(bus::BusConfig::from_env("pbi-gesture"));
    auto pub = participant.publisher(bus::topics::kGesture);
    // The entry gate: a sample with a NaN or infinite field, or an absurd value
    // (gesture::absurd), is refused here, counted and logged, before it is queued.
    app::Refusals refusals;
    auto sub = participant.subscriber(bus::topics::kGlove, [&](const msg::GloveSample& s, const bus::SampleInfo& info) {
        if (!info.valid_data) return;
        constexpr const char* kind = msg::TypeName<msg::GloveSample>::value;
        if (refusals.non_finite(kind, s) || refusals.refuse(kind, gesture::absurd(s))) return;
        {
            std::lock_guard<std::mutex> lock(mu);
            queue.emplace_back(s, now_ns());
        }
        cv.notify_one();
    });
    std::thread waiter([&] {
        shutdown.wait();
        {
            std::lock_guard<std::mutex> lock(mu);
            stop = true;
        }
        cv.notify_one();
    });
    std::printf("ready\n");
    std::fflush(stdout);
    auto publish = [&](const std::vector<msg::GestureEvent>& events) {
        for (const msg::GestureEvent& e : events) {
            const char* hand = e.hand() == msg::HAND_LEFT ? "left" : e.hand() == msg::HAND_RIGHT ? "right" : "both";
            spdlog::info("gesture {} hand={} score={:.2f} parameters={}", e.symbol(), hand, e.score(), e.parameters().size());
            if (const bus::Status st = pub.write(e); !st) spdlog::warn("could not publish a gesture: {}", st.message);
            if (echo) {
                std::printf("%s\n", msg::to_json(e).dump().c_str());
                std::fflush(stdout);
            }
        }
    };
    for (;;) {
        std::deque<std::pair<msg::GloveSample, std::int64_t>> batch;
        {
            std::unique_lock<std::mutex> lock(mu);
            cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return stop || !queue.empty(); });
            if (stop) break;
            batch.swap(queue);
        }
        for (const auto& [sample, at] : batch) publish(service->on_sample(sample, at));
        if (batch.empty()) publish(service->on_idle(now_ns()));
    }
    waiter.join();
    const auto& c = service->counters();
    spdlog::info("stopped: {} samples, {} dropped, {} events", c.samples, c.dropped, c.events);
    if (refusals.total() > 0) {
        spdlog::warn("stopped refused={} (samples with a non-finite or absurd value)", refusals.total());
    }
    return 0;
}

int train(const std::string& out, const hand::CorpusOptions& co, int threads)
{
    int isolated = 0;
    std::fprintf(stderr, "simulating %d isolated recordings and %d sentences of %d training users\n", co.bootstrap,
                 co.sentences, co.users);
    const auto corpus = hand::make_corpus(co, &isolated);
    hand::TrainPlan plan;
    plan.bootstrap = isolated;
    plan.threads = threads;
    auto models = hand::train_models(corpus, plan, [](const std::string& l) { std::fprintf(stderr, "  %s\n", l.c_str()); });
    if (!models) {
        std::fprintf(stderr, "pbi-gesture train: %s\n", models.error().message().c_str());
        return 1;
    }
    if (hmm::Status s = hmm::save_models(*models, out); !s) {
        std::fprintf(stderr, "pbi-gesture train: %s\n", s.error().message().c_str());
        return 1;
    }
    std::fprintf(stderr, "wrote %s\n", out.c_str());
    return 0;
}

// Sentences of one simulated user (user_seed >= 0) or of the training users.
std::vector<hmm::Sentence> user_sentences(int user_seed, int sentences, const hand::CorpusOptions& co)
{
    if (user_seed < 0) {
        hand::CorpusOptions c = co;
        c.sentences = sentences;
        c.bootstrap = 0;
        return hand::make_corpus(c);
    }
    const hand::UserProfile user = hand::UserProfile::random(hmm::numbered("user", user_seed), static_cast<std::uint64_t>(user_seed));
    std::vector<hmm::Sentence> out;
    for (int i = 0; i < sentences; ++i) {
        out.push_back(hand::to_sentence(
            hand::simulate_sentence(user, i % 2 ? hand::Side::kLeft : hand::Side::kRight, {},
                                    static_cast<std::uint64_t>(user_seed) * 1000003 + static_cast<std::uint64_t>(i)),
            hmm::numbered("s", i)));
    }
    return out;
}

int corpus(const std::string& dir, int user_seed, int sentences, const hand::CorpusOptions& co)
{
    std::filesystem::create_directories(dir);
    std::ofstream manifest(std::filesystem::path(dir) / "manifest.txt");
    std::ofstream dict(std::filesystem::path(dir) / "dict.txt");
    dict << hand::dictionary_text();
    int i = 0;
    for (const hmm::Sentence& s : user_sentences(user_seed, sentences, co)) {
        const std::string file = hmm::numbered("s", i++) + ".txt";
        if (hmm::Status st = hmm::write_frames(s.frames, (std::filesystem::path(dir) / file).string()); !st) {
            std::fprintf(stderr, "pbi-gesture corpus: %s\n", st.error().message().c_str());
            return 1;
        }
        manifest << file;
        for (const std::string& l : s.labels) manifest << ' ' << l;
        manifest << '\n';
    }
    if (!manifest || !dict) {
        std::fprintf(stderr, "pbi-gesture corpus: %s: cannot write manifest.txt or dict.txt\n", dir.c_str());
        return 1;
    }
    std::fprintf(stderr, "wrote %d sentences, manifest.txt and dict.txt to %s\n", i, dir.c_str());
    return 0;
}

int adapt(const std::string& models_path, int user_seed, int sentences, const std::string& out)
{
    auto models = hmm::load_models(models_path);
    if (!models) {
        std::fprintf(stderr, "pbi-gesture adapt: %s\n", models.error().message().c_str());
        return 1;
    }
    hand::DiagonalAdaptReport rep;
    auto t = hand::adapt_diagonal(*models, user_sentences(user_seed, sentences, {}), {}, &rep);
    if (!t) {
        std::fprintf(stderr, "pbi-gesture adapt: %s\n", t.error().message().c_str());
        return 1;
    }
    if (hmm::Status s = hmm::save_transform(*t, out); !s) {
        std::fprintf(stderr, "pbi-gesture adapt: %s\n", s.error().message().c_str());
        return 1;
    }
    std::fprintf(stderr, "wrote %s (%d sentences, %ld frames)\n", out.c_str(), rep.sentences_used, rep.frames);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    pbi::app::ShutdownSignal shutdown;
    CLI::App cli("pbi-gesture: spots gestures on pbi/glove and publishes them with parameters on pbi/gesture");
    std::string config_path, log_level, models;
    bool echo = false;
    cli.add_option("--config", config_path, "YAML config (deploy/gesture.yaml)");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    cli.add_option("--models", models, "Model file (overrides the config)");
    cli.add_flag("--echo", echo, "Also print every event as a JSON line on stdout");

    pbi::hand::CorpusOptions co;
    std::string out;
    int threads = 2, user_seed = -1, sentences = 10;
    auto* t = cli.add_subcommand("train", "Train gesture models on simulated training users (thesis 4.2.3)");
    t->add_option("--out", out, "Model file to write")->required();
    t->add_option("--sentences", co.sentences, "Continuous sentences")->check(CLI::Range(1, 1000000));
    t->add_option("--isolated", co.bootstrap, "Isolated recordings first")->check(CLI::Range(0, 1000000));
    t->add_option("--users", co.users, "Training users")->check(CLI::Range(1, 100));
    t->add_option("--seed", co.base_seed, "Seed of the training users");
    t->add_option("--threads", threads, "Training threads")->check(CLI::Range(1, 64));
    auto* c = cli.add_subcommand("corpus", "Write simulated sentences for `pbi model train` / `pbi model adapt`");
    c->add_option("--out", out, "Folder to write")->required();
    c->add_option("--sentences", sentences, "Sentences")->check(CLI::Range(1, 1000000));
    c->add_option("--user-seed", user_seed, "A new user's seed (default: the training users)");
    std::string models_in;
    auto* a = cli.add_subcommand("adapt", "A new simulated user's adaptation (diagonal MLLR, hand/adapt.hpp)");
    a->add_option("--models", models_in, "Base model file")->required();
    a->add_option("--user-seed", user_seed, "The user's seed")->required();
    a->add_option("--sentences", sentences, "Adaptation sentences")->check(CLI::Range(1, 10000));
    a->add_option("--out", out, "Transform file to write")->required();
    CLI11_PARSE(cli, argc, argv);
    if (t->parsed()) return train(out, co, threads);
    if (c->parsed()) return corpus(out, user_seed, sentences, co);
    if (a->parsed()) return adapt(models_in, user_seed, sentences, out);
    return serve(shutdown, config_path, log_level, models, echo);
}
