// YAML service configs (common/app/config.hpp): loading, typed and ranged reads of
// nested keys, the unknown-key check. Keys read are those of the deploy/*.yaml files.
#include "harness.hpp"

#include "app/config.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    const std::string path = pbi::fuzz::scratch_file("config", data, size);
    try {
        pbi::app::ConfigFile f(path);
        double d = 0;
        long l = 0;
        int i = 0;
        bool b = false;
        std::string s;
        std::vector<double> vd;
        std::vector<std::string> vs;
        auto attempt = [](auto&& read) {
            try {
                read();
            } catch (const pbi::app::ConfigError&) {
            }
        };
        attempt([&] { f.read("log_level", s); });
        attempt([&] { f.read("port", l, {.min = 0, .max = 65535}); });
        attempt([&] { f.read("max_speed", d, {.min = 0}); });
        attempt([&] { f.read("priority.high", i); });
        attempt([&] { f.read("trail.spacing", d, {.min = 0, .max = 10}); });
        attempt([&] { f.read("run_accepted", b); });
        attempt([&] { f.read("pose", vd); });
        attempt([&] { f.read("words", vs); });
        attempt([&] { f.require("address", s); });
        attempt([&] { (void)f.where("port"); });
        attempt([&] { f.reject_unknown(); });
    } catch (const pbi::app::ConfigError&) {
    }
    return 0;
}

std::vector<std::string> seeds() {
    std::vector<std::string> out;
    for (const char* f : {"deploy/display.yaml", "deploy/robot.yaml", "deploy/arbiter.yaml", "deploy/interpret.yaml",
                          "deploy/speech.yaml", "deploy/glove.yaml", "deploy/gesture.yaml", "deploy/user.yaml",
                          "deploy/arbitration-policy.yaml", "deploy/scenarios/scenario1.yaml"}) {
        out.push_back(pbi::fuzz::repo_file(f));
    }
    return out;
}

}  // namespace

PBI_FUZZ_TARGET(config, run, seeds)
