// World files (common/robot/world.hpp), deploy/worlds/*.world.
#include "harness.hpp"

#include "robot/world.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    auto w = pbi::robot::parse_world(pbi::fuzz::text(data, size), "fuzz.world");
    if (w.ok()) {
        // A file of n bytes makes a bounded world (pellets_around_boxes is capped).
        if (w.value().pellets.size() > 5000 * 4 * (w.value().obstacles.size() + 1) + size) {
            __builtin_trap();
        }
        // What the simulation asks of a world.
        (void)w.value().collides({0, 0}, 0.2);
        (void)w.value().clearance({0.5, -0.5});
    }
    return 0;
}

std::vector<std::string> seeds() { return {pbi::fuzz::repo_file("deploy/worlds/lab.world")}; }

}  // namespace

PBI_FUZZ_TARGET(world, run, seeds)
