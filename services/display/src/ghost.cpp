#include "display_service/ghost.hpp"

#include <cmath>

#include <pbi_idl/pbi_reflect.hpp>

#include "robot/mobile_executor.hpp"

namespace pbi::display_service {

namespace {
std::string state_name(msg::PrimitiveState s)
{
    return to_json(s).get<std::string>().substr(std::string("PRIMITIVE_").size());
}
}  // namespace

GhostRun simulate_ghost(const msg::GridMap* map, const msg::Pose2& start,
                        const std::vector<msg::PrimitiveCall>& remaining, const GhostParams& params)
{
    robot::World world;
    robot::MobileParams mp;
    if (map && map->width() > 0 && map->height() > 0 && map->resolution() > 0 &&
        map->occupancy().size() == static_cast<std::size_t>(map->width()) * map->height()) {
        const double r = map->resolution();
        const robot::Vec2 o{map->origin().x(), map->origin().y()};
        world.room = {o, {o.x + r * map->width(), o.y + r * map->height()}};
        mp.map.resolution = r;
        mp.map.origin = o;
        mp.map.width = static_cast<int>(map->width());
        mp.map.height = static_cast<int>(map->height());
        for (uint32_t j = 0; j < map->height(); ++j) {
            for (uint32_t i = 0; i < map->width(); ++i) {
                if (map->occupancy()[static_cast<std::size_t>(j) * map->width() + i] > params.occupied_above) {
                    const robot::Vec2 lo{o.x + r * i, o.y + r * j};
                    world.obstacles.push_back({lo, {lo.x + r, lo.y + r}});
                }
            }
        }
    } else {
        world.room = {{start.x() - 5, start.y() - 5}, {start.x() + 5, start.y() + 5}};
        mp.map.resolution = 0.05;
        mp.map.origin = world.room.min;
        mp.map.width = mp.map.height = 200;
    }
    world.source = "ghost";
    robot::SimParams sp;
    sp.start = {start.x(), start.y(), start.theta()};
    sp.odometry.noise = 0;
    sp.odometry.scale_error_left = sp.odometry.scale_error_right = 0;
    mp.drive = sp.drive;
    robot::SimulatedRobot* sim = nullptr;
    auto exec = robot::make_simulated_executor(world, sp, mp, &sim);

    GhostRun run;
    const double dt = 1.0 / params.control_rate_hz;
    const int per_sample = std::max(1, static_cast<int>(std::lround(params.sample_period / dt)));
    long ticks = 0;
    const long max_ticks = static_cast<long>(params.max_time / dt);
    auto sample = [&] {
        msg::RobotState s;
        exec->fill_state(s);
        run.poses.push_back(s.pose());
    };
    sample();
    run.complete = true;
    for (std::size_t k = 0; k < remaining.size(); ++k) {
        const auto& call = remaining[k];
        const std::string id = "ghost-" + std::to_string(k);
        GhostStep step{call.primitive(), run.poses.size() - 1, "RUNNING", ""};
        bool done = false;
        auto absorb = [&](const robot::Updates& ups) {
            for (const auto& u : ups) {
                if (u.command_id == id && u.state != msg::PRIMITIVE_ACCEPTED && u.state != msg::PRIMITIVE_RUNNING) {
                    step.state = state_name(u.state);
                    step.message = u.message;
                    done = true;
                }
            }
        };
        absorb(exec->submit(id, call));
        while (!done && ticks < max_ticks) {
            absorb(exec->step(dt));
            if (++ticks % per_sample == 0) {
                sample();
            }
        }
        run.steps.push_back(step);
        if (!done) {
            run.complete = false;
            break;
        }
    }
    // Let the robot come to rest after the last primitive (bounded).
    for (int i = 0; i < 2 * static_cast<int>(params.control_rate_hz) && exec->active() && ticks < max_ticks; ++i) {
        exec->step(dt);
        if (++ticks % per_sample == 0) {
            sample();
        }
    }
    sample();
    run.duration = static_cast<double>(ticks) * dt;
    return run;
}

}  // namespace pbi::display_service
