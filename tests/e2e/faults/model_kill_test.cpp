// The intention model files survive kill -9 during a save. pbi-test-model-saver
// saves models again and again (intention::save_models: temporary file, fsync, rename);
// it is SIGKILLed at a random moment, 150 times, and after every kill the file must load
// (intention::load_models) and hold exactly one model, the last reported save or the one
// after it (written but killed before it could say so), never an older one.
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "intention/store.hpp"
#include "process.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

TEST(ModelKill, ModelFileSurvivesKillDuringSave)
{
    const fs::path dir = fs::temp_directory_path() / ("pbi-model-kill-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "programs.models.pb";
    std::mt19937 rng(15);
    std::uniform_int_distribution<int> delay_us(0, 30000);
    long last = 0;  // the save the file must hold at least; 0: none yet
    int kills_mid_run = 0;
    for (int round = 0; round < 150; ++round) {
        const long first = (round + 1) * 1000000L;
        Process saver({bin_dir() + "/pbi-test-model-saver", file.string(), std::to_string(first)});
        long reported = 0;
        if (round % 3 != 0) {  // every third kill lands before the first save finished
            auto line = saver.read_line(10s);
            ASSERT_TRUE(line && line->rfind("saved ", 0) == 0) << "round " << round;
            reported = std::stol(line->substr(6));
        }
        std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
        saver.signal(SIGKILL);
        ASSERT_EQ(saver.wait(10s), std::optional<int>(128 + SIGKILL)) << "round " << round;
        while (auto line = saver.read_line(1s)) {
            ASSERT_EQ(line->rfind("saved ", 0), 0u) << *line;
            reported = std::stol(line->substr(6));
        }
        if (last == 0 && reported == 0 && !fs::exists(file)) continue;  // killed before any save
        auto models = intention::load_models(file.string());
        ASSERT_TRUE(models) << "round " << round << ": " << models.error().message();
        ASSERT_EQ(models->size(), 1u) << "round " << round;
        const std::string name = models->front().name();
        ASSERT_EQ(name.rfind("save-", 0), 0u) << name;
        const long held = std::stol(name.substr(5));
        if (reported > 0) {
            EXPECT_TRUE(held == reported || held == reported + 1)
                << "round " << round << ": holds save " << held << ", the last reported was " << reported;
            ++kills_mid_run;
        } else {
            EXPECT_TRUE(held == last || held == first) << "round " << round << ": holds save " << held;
        }
        EXPECT_EQ(models->front().executions(), static_cast<std::size_t>(held % 7 + 1)) << name;
        EXPECT_EQ(models->front().primitives().size(), 2u) << name;
        last = held;
    }
    EXPECT_GE(kills_mid_run, 90) << "too few kills landed while saves were going on";
    fs::remove_all(dir);
}

}  // namespace
}  // namespace pbi::testing
