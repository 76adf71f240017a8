// pbi-gesture: gesture spotting on pbi/glove, events on pbi/gesture (gesture_service/service.hpp).
//   pbi-gesture --config deploy/gesture.yaml [--echo]     the service
//   pbi-gesture train --out deploy/models/gesture.hmm     models from simulated training users
//   pbi-gesture corpus --out DIR                          the same data for `pbi model train`
//   pbi-gesture adapt --models M --user-seed S --out T    a new (simulated) user's transform
// The tools are gesture_service/tools.hpp.
#include <CLI/CLI.hpp>

#include "app/log.hpp"
#include "app/service_main.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "gesture_service/service.hpp"
#include "gesture_service/tools.hpp"

int main(int argc, char** argv)
{
    using namespace pbi;
    app::ShutdownSignal stop;
    CLI::App cli("pbi-gesture: spots gestures on pbi/glove and publishes them with parameters on pbi/gesture");
    std::string config_path, log_level, models;
    bool echo = false;
    cli.add_option("--config", config_path, "YAML config (deploy/gesture.yaml)");
    cli.add_option("--log-level", log_level, "trace, debug, info, warn or error (overrides the config)");
    cli.add_option("--models", models, "Model file (overrides the config)");
    cli.add_flag("--echo", echo, "Also print every event as a JSON line on stdout");

    gesture::CorpusOptions co;
    std::string out, models_in;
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
    auto* a = cli.add_subcommand("adapt", "A new simulated user's adaptation (diagonal MLLR, gesture/adapt.hpp)");
    a->add_option("--models", models_in, "Base model file")->required();
    a->add_option("--user-seed", user_seed, "The user's seed")->required();
    a->add_option("--sentences", sentences, "Adaptation sentences")->check(CLI::Range(1, 10000));
    a->add_option("--out", out, "Transform file to write")->required();
    CLI11_PARSE(cli, argc, argv);
    if (t->parsed()) return gesture_service::train(out, co, threads);
    if (c->parsed()) return gesture_service::write_corpus(out, user_seed, sentences, co);
    if (a->parsed()) return gesture_service::adapt(models_in, user_seed, sentences, out);

    return app::run_service("pbi-gesture", [&] {
        app::ConfigFile file = config_path.empty() ? app::ConfigFile() : app::ConfigFile(config_path);
        auto config = gesture_service::GestureConfig::load(file);
        if (!models.empty()) config.models = models;
        if (!log_level.empty()) config.log_level = log_level;
        app::init_logging("pbi-gesture", config.log_level);
        bus::Participant participant(bus::BusConfig::from_env("pbi-gesture"));
        gesture_service::GestureService service(config, participant, echo);
        return service.run(stop);
    });
}
