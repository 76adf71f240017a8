// pbi: the command line of PBI (topics, benchmarks, models).
#include <iostream>

#include <CLI/CLI.hpp>

#include "bench_verbs.hpp"
#include "bus/config.hpp"
#include "topic_verbs.hpp"
#include "up_verb.hpp"
#ifdef PBI_HAVE_MODEL_VERBS
#include "model_verbs.hpp"
#endif
#ifdef PBI_HAVE_RECORD_VERBS
#include "record_verbs.hpp"
#endif
#ifdef PBI_HAVE_PROGRAM_VERBS
#include "program_verbs.hpp"
#endif

int main(int argc, char** argv)
{
    CLI::App app("pbi: Programming by Interaction, the command line", "pbi");
    app.require_subcommand(1);
    int domain = -1;
    std::string partition;
    app.add_option("--domain", domain, "DDS domain id (default: PBI_DOMAIN, else 0)");
    app.add_option("--partition", partition, "DDS partition (default: PBI_PARTITION, else pbi)");
    int exit_code = 0;
    pbi::bus::BusConfig config;
    pbi::cli::add_topic_verbs(app, config, exit_code);
    pbi::cli::add_bench_verbs(app, exit_code);
    pbi::cli::add_up_verb(app, exit_code);
#ifdef PBI_HAVE_MODEL_VERBS
    pbi::cli::add_model_verbs(app);
#endif
#ifdef PBI_HAVE_RECORD_VERBS
    pbi::cli::add_record_verbs(app, config, exit_code);
#endif
#ifdef PBI_HAVE_PROGRAM_VERBS
    pbi::cli::add_program_verbs(app, config, exit_code);
#endif
    // The bus settings are read before any verb's callback runs.
    app.parse_complete_callback([&] {
        config = pbi::bus::BusConfig::from_env("pbi");
        if (domain >= 0) {
            config.domain_id = domain;
        }
        if (!partition.empty()) {
            config.partition = partition;
        }
        config.validate();
    });
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    } catch (const pbi::bus::ConfigError& e) {
        std::cerr << "pbi: " << e.what() << '\n';
        return 2;
    }
    return exit_code;
}
