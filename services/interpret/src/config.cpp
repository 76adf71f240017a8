#include "interpret_service/config.hpp"

#include <cstdlib>

namespace pbi::interpret_service {

namespace fs = std::filesystem;

fs::path default_library()
{
    if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) {
        return fs::path(x) / "pbi" / "programs.pb";
    }
    const char* home = std::getenv("HOME");
    return fs::path(home && *home ? home : ".") / ".local" / "share" / "pbi" / "programs.pb";
}

InterpretConfig InterpretConfig::load(const Flags& flags)
{
    if (flags.config.empty()) {
        app::ConfigFile none;
        return load(none, fs::path(PBI_DEPLOY_DIR), flags);
    }
    app::ConfigFile file(flags.config);
    return load(file, fs::absolute(flags.config).parent_path(), flags);
}

InterpretConfig InterpretConfig::load(app::ConfigFile& file, const fs::path& dir, const Flags& flags)
{
    InterpretConfig c;
    file.read("log_level", c.log_level);
    std::string semantics = "semantics.xml", library;
    file.read("semantics", semantics);
    file.read("library", library);
    interpretation::InterpreterConfig& i = c.interpreter;
    file.read("binding_window", i.binding_window, {.min = 0, .max = 30});
    file.read("gesture_latency", i.gesture_latency, {.min = 0, .max = 10});
    file.read("gesture_history", i.history, {.min = 1, .max = 3600});
    file.read("gesture_rate", c.gestures.rate, {.min = 0, .max = 1e6});
    file.read("gesture_burst", c.gestures.burst, {.min = 1, .max = 1e6});
    long lane = static_cast<long>(c.gestures.lane);
    file.read("inbox_gestures", lane, {.min = 1, .max = 10'000'000});
    c.gestures.lane = static_cast<std::size_t>(lane);
    std::vector<std::string> robots = {"cye"};
    file.read("robots", robots);
    if (robots.empty()) {
        throw app::ConfigError(file.where("robots") + "at least one robot");
    }
    i.robots.clear();
    for (const std::string& id : robots) {
        std::vector<std::string> names = {id};
        file.read("names." + id, names);
        i.robots.push_back({id, names});
    }
    file.read("address_words", i.address_words);

    file.read("intention.enable", c.intention);
    intention::MonitorSeamConfig& s = c.seam;
    file.read("intention.min_confidence", s.monitor.min_confidence, {.min = 0, .max = 1});
    file.read("intention.min_steps", s.monitor.min_steps, {.min = 1, .max = 10000});
    file.read("intention.min_posterior", s.monitor.min_posterior, {.min = 0, .max = 1});
    file.read("intention.goal_arcs", s.monitor.model.goal_arcs);
    int min_state = static_cast<int>(s.monitor.min_state);
    file.read("intention.min_state", min_state, {.min = 0, .max = 1000});
    s.monitor.min_state = static_cast<uint32_t>(min_state);
    file.read("intention.priority", s.priority, {.min = 0, .max = 100});
    file.read("intention.reset_jump", s.jump, {.min = 0.01});
    std::string models;
    file.read("intention.models", models);
    file.reject_unknown();

    if (!flags.log_level.empty()) {
        c.log_level = flags.log_level;
    }
    c.semantics = (dir / semantics).string();
    const fs::path lib = !flags.library.empty() ? fs::path(flags.library)
                         : library.empty()      ? default_library()
                                                : dir / library;
    c.library = lib.string();
    s.models_file = models.empty() ? (lib.parent_path() / (lib.stem().string() + ".models.pb")).string()
                                   : (dir / models).string();
    return c;
}

}  // namespace pbi::interpret_service
