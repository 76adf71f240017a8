// pbi-bench-intention [--quick] [--seed N]
//   BENCH intention_step_<P> N ms            one observation through lambda_net of P programs
//                                             (10 states each: 8 Gotos + start + end), one core
//   BENCH intention_step_per_state N ns       slope of step time against states (linear fit)
//   BENCH intention_step_linearity N          largest / smallest time per state, sizes >= 1000
//   BENCH intention_step_10000_cone N ms      10,000 programs, every Goto's arc a cone
//   BENCH intention_restore_<N> N s           start-up: N stored models (2000; --quick 200)
//                                             restored, the first observation made
//   BENCH intention_observe_over_step N       Monitor::observe (step, trellis, offer rule)
//                                             over Network::step alone, 10,000 programs
// Suggestion quality, per library size L (5, 20, 100; --quick: 5) and setup (no suffix:
// the default Monitor; _thesis: the first version, Figure 15's a = 1/(P+1), the
// best-state rule; _mass: the fixed-mass garbage with the best-state rule; _cone: the
// default with a Goto's arc as a cone to its goal, ModelOptions::goal_arcs):
//   BENCH intention_false_per_min_<L> N /min  offers (distinct ids) per minute of driving
//                                             that follows no program: every one is false
//   BENCH intention_wrong_first_<L> N %       hand drives whose first offer does not name
//                                             the driven program (a list of candidates that
//                                             names it is right)
//   BENCH intention_first_right_p50_<L> N obs 5 Hz observations from the start of a hand
//   BENCH intention_first_right_p90_<L> N obs drive to the first offer that names it
//   BENCH intention_suggested_<L> N %         hand drives whose program was offered before
//                                             the drive ended
// Quality runs on the real simulator in deploy/worlds/lab.world with libraries of random
// Goto programs (3 Gotos each from home, --shared of them starting with an earlier one's
// first Goto), every program executed 3 times through intention::Monitor to build its
// model, exactly as pbi-interpret does (a run with a failed primitive teaches nothing,
// there or here). A hand drive is the first two Gotos of a program (a partial execution).
// The default's constants were chosen with --seed 100; the figures of record use seed 1.
// PBI_BENCH_VERBOSE=1 names each wrong first offer and each drive never offered;
// PBI_BENCH_TRACE=<program> prints every tick of that program's hand drive.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>

#include <CLI/CLI.hpp>
#include <pbi_idl/parameters.hpp>

#include "intention/monitor.hpp"
#include "intention/network.hpp"
#include "intention/simulate.hpp"

using namespace pbi;
using namespace pbi::intention;
using Clock = std::chrono::steady_clock;

namespace {

// A program of straight drives through random waypoints in a 20 m x 20 m area, its model
// built from two synthetic executions at 0.5 m/s, 5 Hz, with noise.
ProgramModel synthetic_program(const std::string& name, int gotos, std::mt19937_64& rng, const ModelOptions& options)
{
    std::uniform_real_distribution<double> u(0.0, 20.0);
    std::normal_distribution<double> g(0.0, 0.05);
    std::vector<std::array<double, 2>> pts = {{u(rng), u(rng)}};
    std::vector<msg::PrimitiveCall> calls;
    for (int i = 0; i < gotos; ++i) {
        pts.push_back({u(rng), u(rng)});
        calls.push_back(goto_call(pts.back()[0], pts.back()[1]));
    }
    std::vector<Execution> ex;
    for (int r = 0; r < 2; ++r) {
        Execution e;
        double t = 0;
        e.poses.push_back({t, pts[0][0], pts[0][1], 0});
        for (std::size_t i = 1; i < pts.size(); ++i) {
            const double dx = pts[i][0] - pts[i - 1][0], dy = pts[i][1] - pts[i - 1][1];
            const double th = std::atan2(dy, dx);
            const int steps = std::max(2, static_cast<int>(std::hypot(dx, dy) / 0.1));
            ActionSpan span{t + 0.1, 0};
            for (int s = 1; s <= steps; ++s) {
                t += 0.2;
                const double f = static_cast<double>(s) / steps;
                e.poses.push_back({t, pts[i - 1][0] + f * dx + g(rng), pts[i - 1][1] + f * dy + g(rng), th + g(rng)});
            }
            span.end = t;
            e.actions.push_back(span);
            t += 0.2;
        }
        ex.push_back(e);
    }
    auto m = ProgramModel::build(name, calls, ex, options);
    if (!m) {
        std::fprintf(stderr, "%s\n", m.error().message().c_str());
        std::exit(1);
    }
    return *m;
}

// `programs` synthetic programs "p0", "p1", ... of `gotos` Gotos each.
std::vector<ProgramModel> synthetic_library(std::size_t programs, int gotos, std::mt19937_64& rng,
                                            const ModelOptions& options = {})
{
    std::vector<ProgramModel> models;
    models.reserve(programs);
    for (std::size_t p = 0; p < programs; ++p) {
        models.push_back(synthetic_program("p" + std::to_string(p), gotos, rng, options));
    }
    return models;
}

// A Monitor whose library holds the models' programs, the models not yet restored.
Monitor monitor_for(const std::vector<ProgramModel>& models)
{
    std::map<std::string, std::vector<msg::PrimitiveCall>> library;
    for (const auto& model : models) {
        library[model.name()] = model.primitives();
    }
    Monitor m;
    m.set_library(library);
    return m;
}

void restore_all(Monitor& m, const std::vector<ProgramModel>& models)
{
    for (const auto& model : models) {
        if (auto ok = m.restore_model(model); !ok) {
            std::fprintf(stderr, "%s\n", ok.error().message().c_str());
            std::exit(1);
        }
    }
}

// pbi-interpret's start-up with `programs` stored models: every model restored into a
// Monitor, then the first observation (which builds and calibrates the network). Seconds.
double bench_restore(std::size_t programs, uint64_t seed)
{
    std::mt19937_64 rng(seed);
    const auto models = synthetic_library(programs, 3, rng);
    Monitor m = monitor_for(models);
    const auto t0 = Clock::now();
    restore_all(m, models);
    m.observe({0, 10, 10, 0});
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Monitor::observe per 5 Hz tick with `programs` models of 8 Gotos (the step, the trellis,
// the offer rule), against Network::step alone on the same network and poses. ms.
std::pair<double, double> bench_observe(std::size_t programs, int steps, uint64_t seed)
{
    std::mt19937_64 rng(seed + programs);
    const auto models = synthetic_library(programs, 8, rng);
    Monitor m = monitor_for(models);
    restore_all(m, models);
    m.observe({0, 10, 10, 0});
    Network net = m.network();
    std::vector<Observation> obs;
    for (int i = 1; i <= steps; ++i) {
        obs.push_back({0.2 * i, 10 + 0.05 * i, 10, 0.01 * i});
    }
    const auto t0 = Clock::now();
    std::size_t sink = 0;
    for (const auto& o : obs) {
        sink += m.observe(o) ? 1 : 0;
    }
    const auto t1 = Clock::now();
    for (const auto& o : obs) {
        net.step(o);
        sink += net.best();
    }
    const auto t2 = Clock::now();
    if (sink == 0xFFFFFFFF) {
        std::printf(" ");
    }
    return {std::chrono::duration<double, std::milli>(t1 - t0).count() / steps,
            std::chrono::duration<double, std::milli>(t2 - t1).count() / steps};
}

struct StepResult {
    std::size_t programs, states;
    double ms;
};

StepResult bench_step(std::size_t programs, int steps, uint64_t seed, const ModelOptions& options = {})
{
    std::mt19937_64 rng(seed + programs);
    const auto models = synthetic_library(programs, 8, rng, options);
    std::vector<const ProgramModel*> ptrs;
    for (const auto& m : models) {
        ptrs.push_back(&m);
    }
    Network net(ptrs);
    // A wandering observation sequence over the same area.
    std::vector<Observation> obs;
    double x = 10, y = 10, th = 0;
    std::normal_distribution<double> g(0.0, 0.3);
    for (int i = 0; i < steps; ++i) {
        th += g(rng);
        x = std::clamp(x + 0.1 * std::cos(th), 0.0, 20.0);
        y = std::clamp(y + 0.1 * std::sin(th), 0.0, 20.0);
        obs.push_back({0.2 * i, x, y, th});
    }
    for (int i = 0; i < std::min(steps, 20); ++i) {  // warm up
        net.step(obs[static_cast<std::size_t>(i)]);
    }
    const auto t0 = Clock::now();
    std::size_t sink = 0;
    for (const auto& o : obs) {
        net.step(o);
        sink += net.best();
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / steps;
    if (sink == 0xFFFFFFFF) {
        std::printf(" ");
    }
    return {programs, net.state_count(), ms};
}

// PBI_BENCH_TRACE=<program>: per tick of its hand drive, the pose, the four best
// programs' best states with their ln delta, the driven program's, and whether an offer came.
void trace(int tick, const Observation& o, const Tick& t, const std::string& driven)
{
    std::map<std::string, std::pair<double, std::string>> best;
    const auto& labels = *t.trellis.labels;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const std::string program = labels[i].substr(0, labels[i].find('/'));
        auto& b = best[program];
        if (b.second.empty() || t.trellis.log_scores[i] > b.first) {
            b = {t.trellis.log_scores[i], labels[i]};
        }
    }
    std::vector<std::pair<double, std::string>> order;
    for (const auto& [program, b] : best) {
        order.push_back(b);
    }
    std::sort(order.rbegin(), order.rend());
    std::printf("  %3d (%.2f, %.2f, %.2f)", tick, o.x, o.y, o.theta);
    for (std::size_t i = 0; i < std::min<std::size_t>(4, order.size()); ++i) {
        std::printf(" %s %.1f", order[i].second.c_str(), order[i].first);
    }
    std::printf("  driven %s %.1f%s\n", best[driven].second.c_str(), best[driven].first, t.suggestion ? " OFFER" : "");
}

struct Quality {
    std::vector<double> first;  // observations to the first right suggestion
    int drives = 0, suggested = 0, wrong_first = 0, ambiguous_first = 0;
    double random_minutes = 0;
    int random_suggestions = 0;  // distinct suggestion ids (an episode reissued is one)
};

// A library of `library` programs of 3 Gotos from home; with probability `shared` a
// program starts with the first Goto of an earlier one. Every program is executed 3 times
// through the Monitor (its model), then `drives` programs are driven by hand for their
// first two Gotos (partial executions: suggested? first offer right? when?), then
// `random_minutes` of driving that follows no program.
void quality(const robot::World& world, int library, double shared, int drives, double random_minutes, uint64_t seed,
             const MonitorConfig& config, Quality& q)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(world.room.min.x + 0.4, world.room.max.x - 0.4),
        uy(world.room.min.y + 0.4, world.room.max.y - 0.4), coin(0.0, 1.0);
    auto free_point = [&] {
        for (;;) {
            const robot::Vec2 p{ux(rng), uy(rng)};
            if (world.clearance(p) > 0.45 && p.norm() > 1.0) {
                return p;
            }
        }
    };
    std::map<std::string, std::vector<msg::PrimitiveCall>> lib;
    std::vector<msg::PrimitiveCall> firsts;
    for (int p = 0; p < library; ++p) {
        std::vector<msg::PrimitiveCall> calls;
        for (int k = 0; k < 3; ++k) {
            const auto v = free_point();
            calls.push_back(goto_call(v.x, v.y));
        }
        if (!firsts.empty() && coin(rng) < shared) {
            calls[0] = firsts[std::uniform_int_distribution<std::size_t>(0, firsts.size() - 1)(rng)];
        }
        firsts.push_back(calls[0]);
        lib["prog" + std::to_string(p)] = calls;
    }
    Monitor m(config);
    m.set_library(lib);
    double clock = 0;
    uint64_t run_seed = seed * 1000;
    auto shifted = [&](Execution e) {
        for (auto& o : e.poses) {
            o.t += clock;
        }
        for (auto& a : e.actions) {
            a.start += clock;
            a.end += clock;
        }
        clock = e.poses.back().t + 1;
        return e;
    };
    for (const auto& [name, calls] : lib) {
        for (int r = 0; r < 3; ++r) {
            RunOptions o;
            o.seed = ++run_seed;
            auto e = run_program(world, calls, o);
            if (!e) {
                continue;  // a primitive failed: pbi-interpret learns nothing from such a run either
            }
            Execution ex = shifted(*e);
            (void)m.program_started(name, ex.poses.front().t);
            for (const auto& obs : ex.poses) {
                m.observe(obs);
            }
            if (auto ok = m.program_ended(name, ex); !ok) {
                std::fprintf(stderr, "%s\n", ok.error().message().c_str());
            }
        }
    }
    // Hand drives: the first two Gotos of a stored program, no program started.
    int d = 0;
    for (const auto& [name, calls] : lib) {
        if (d++ >= drives) {
            break;
        }
        m.reset_recognition();  // each drive is a new simulation starting at home
        RunOptions o;
        o.seed = ++run_seed;
        o.require_success = false;
        auto e = run_program(world, {calls[0], calls[1]}, o);
        if (!e) {
            continue;
        }
        const Execution ex = shifted(*e);
        ++q.drives;
        int ticks = 0;
        bool first_seen = false, right = false;
        for (const auto& obs : ex.poses) {
            auto t = m.observe(obs);
            if (!t) {
                continue;
            }
            ++ticks;
            if (const char* tr = std::getenv("PBI_BENCH_TRACE"); tr && name == tr) {
                trace(ticks, obs, *t, name);
            }
            if (!t->suggestion || right) {
                continue;
            }
            const auto& c = t->suggestion->candidates;
            const bool names_it = std::any_of(c.begin(), c.end(), [&](const Candidate& k) { return k.program == name; });
            if (!first_seen) {
                q.wrong_first += names_it ? 0 : 1;
                q.ambiguous_first += c.size() > 1 ? 1 : 0;
                if (!names_it && std::getenv("PBI_BENCH_VERBOSE")) {
                    // How far apart the goals of the primitive under way are.
                    const auto& other = lib[t->suggestion->program];
                    const std::size_t k = std::min<std::size_t>(t->suggestion->state, 1);
                    const auto& a = calls[k].parameters()[0].points()[0];
                    const auto& b = other[k].parameters()[0].points()[0];
                    std::printf("  drive of %s: first suggestion %s (of %zu) state %u confidence %.2f at obs %d"
                                " (goals %.2f m apart)\n",
                                name.c_str(), t->suggestion->program.c_str(), c.size(), t->suggestion->state,
                                t->suggestion->confidence, ticks, std::hypot(a.x() - b.x(), a.y() - b.y()));
                }
            }
            first_seen = true;
            if (names_it) {
                right = true;
                q.first.push_back(ticks);
            }
        }
        q.suggested += right ? 1 : 0;
        if (!right && std::getenv("PBI_BENCH_VERBOSE")) {
            std::printf("  drive of %s: not suggested in %d observations\n", name.c_str(), ticks);
        }
    }
    // Random driving from random places, in one-minute pieces: every suggestion is false.
    const int segments = std::max(1, static_cast<int>(random_minutes));
    for (int s = 0; s < segments; ++s) {
        m.reset_recognition();
        RunOptions o;
        o.seed = ++run_seed;
        const auto p = free_point();
        o.start = {p.x, p.y, 0};
        auto e = random_drive(world, 60 * random_minutes / segments, o);
        if (!e) {
            continue;
        }
        const Execution ex = shifted(*e);
        std::string last_id;
        for (const auto& obs : ex.poses) {
            if (auto t = m.observe(obs); t && t->suggestion && t->suggestion->id != last_id) {
                last_id = t->suggestion->id;
                ++q.random_suggestions;
                if (std::getenv("PBI_BENCH_VERBOSE")) {
                    std::printf("  random driving: %s (of %zu) state %u confidence %.2f\n", t->suggestion->program.c_str(),
                                t->suggestion->candidates.size(), t->suggestion->state, t->suggestion->confidence);
                }
            }
        }
        q.random_minutes += (ex.poses.back().t - ex.poses.front().t) / 60;
    }
}

double percentile(std::vector<double> v, double p)
{
    if (v.empty()) {
        return NAN;
    }
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"pbi-bench-intention: intention recognition speed and suggestion quality"};
    bool quick = false;
    uint64_t seed = 1;
    app.add_flag("--quick", quick, "a few seconds instead of the full run");
    double shared = 0.3, minutes = 20;
    int drives = 40;
    std::string only;
    MonitorConfig defaults;
    app.add_option("--seed", seed, "seed of the random libraries");
    app.add_option("--shared", shared, "share of programs that start with another's first Goto");
    app.add_option("--minutes", minutes, "minutes of random driving per library");
    app.add_option("--drives", drives, "hand drives per library (at most one per program)");
    app.add_option("--only", only, "one setup: thesis, mass, default or cone");
    app.add_option("--quantile", defaults.garbage_quantile, "the default setup's garbage quantile");
    app.add_option("--posterior-power", defaults.posterior_power, "the default setup's posterior power");
    app.add_option("--min-posterior", defaults.min_posterior, "the default setup's threshold");
    app.add_option("--min-travel", defaults.min_travel, "the default setup's travel while an offer holds");
    app.add_option("--min-steps", defaults.min_steps, "the default setup's ticks an offer holds");
    app.add_option("--min-state", defaults.min_state, "the default setup's first primitive that may be offered (0-based)");
    app.add_option("--max-candidates", defaults.max_candidates, "the default setup's largest group offered");
    app.add_option("--start-offset", defaults.model.start_offset, "the cone setup's start offset of a Goto's cone (m)");
    app.add_option("--goal-radius", defaults.model.goal_radius, "the cone setup's goal radius (m)");
    app.add_option("--min-sigma", defaults.model.min_sigma, "the default setup's positional variance floor (m)");
    CLI11_PARSE(app, argc, argv);

    std::vector<std::size_t> sizes = {10, 100, 1000, 10000};
    std::printf("%10s %10s %14s %14s\n", "programs", "states", "ms/step", "ns/state");
    std::vector<StepResult> rs;
    for (std::size_t p : sizes) {
        const int steps = quick ? (p >= 10000 ? 20 : 100) : (p >= 10000 ? 300 : 2000);
        rs.push_back(bench_step(p, steps, seed));
        const auto& r = rs.back();
        std::printf("%10zu %10zu %14.4f %14.1f\n", r.programs, r.states, r.ms, 1e6 * r.ms / static_cast<double>(r.states));
    }
    // Least-squares slope of ms against states; linearity = the largest over the smallest
    // time per state for the sizes >= 1000: 1 is
    // exactly linear. (Below 1,000 programs the per-step fixed costs still show.)
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& r : rs) {
        const double x = static_cast<double>(r.states);
        sx += x;
        sy += r.ms;
        sxx += x * x;
        sxy += x * r.ms;
    }
    const double n = static_cast<double>(rs.size());
    const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    double lo = INFINITY, hi = 0;
    for (const auto& r : rs) {
        if (r.programs >= 1000) {
            const double per = r.ms / static_cast<double>(r.states);
            lo = std::min(lo, per);
            hi = std::max(hi, per);
        }
    }
    const double worst = hi / lo;

    auto world = robot::load_world(std::string(PBI_SOURCE_DIR) + "/deploy/worlds/lab.world");
    if (!world) {
        std::fprintf(stderr, "%s\n", world.error().message().c_str());
        return 1;
    }
    // The first version (the thesis's garbage, the best-state rule), the fixed-mass garbage
    // alone, and the default (fixed mass, posterior rule, candidates).
    struct Setup {
        const char* name;
        MonitorConfig config;
    };
    MonitorConfig thesis;
    thesis.network.garbage = Garbage::kThesis;
    thesis.rule = OfferRule::kBestState;
    thesis.garbage_quantile = 0;
    thesis.model.goal_arcs = false;
    MonitorConfig mass_only = defaults;
    mass_only.rule = OfferRule::kBestState;
    mass_only.model.goal_arcs = false;
    MonitorConfig cone = defaults;
    cone.model.goal_arcs = true;
    const std::vector<Setup> setups = {{"thesis", thesis}, {"mass", mass_only}, {"default", defaults}, {"cone", cone}};
    const std::vector<int> libraries = quick ? std::vector<int>{5} : std::vector<int>{5, 20, 100};
    std::printf("\n%8s %8s %7s %10s %9s %9s %9s %10s %11s\n", "setup", "library", "drives", "suggested", "first p50",
                "first p90", "wrong 1st", "ambiguous", "false /min");
    std::vector<std::string> bench;
    for (const auto& setup : setups) {
        if (!only.empty() && only != setup.name) {
            continue;
        }
        for (int lib : libraries) {
            Quality one;
            quality(*world, lib, shared, quick ? 3 : std::min(lib, drives), quick ? 1.0 : minutes,
                    seed + static_cast<uint64_t>(lib), setup.config, one);
            const double suggested = one.drives ? 100.0 * one.suggested / one.drives : 0.0;
            const double wrong = one.drives ? 100.0 * one.wrong_first / one.drives : 0.0;
            const double ambiguous = one.drives ? 100.0 * one.ambiguous_first / one.drives : 0.0;
            const double false_rate = one.random_minutes > 0 ? one.random_suggestions / one.random_minutes : 0.0;
            const double p50 = percentile(one.first, 0.5), p90 = percentile(one.first, 0.9);
            std::printf("%8s %8d %7d %9.0f%% %5.0f obs %5.0f obs %8.1f%% %9.1f%% %11.2f\n", setup.name, lib, one.drives,
                        suggested, p50, p90, wrong, ambiguous, false_rate);
            const std::string suffix = "_" + std::to_string(lib) + (std::string(setup.name) == "default" ? "" : "_" + std::string(setup.name));
            char line[512];
            std::snprintf(line, sizeof line,
                          "BENCH intention_false_per_min%s %.2f /min\nBENCH intention_wrong_first%s %.1f %%\n"
                          "BENCH intention_first_right_p50%s %.0f obs\nBENCH intention_first_right_p90%s %.0f obs\n"
                          "BENCH intention_suggested%s %.1f %%\n",
                          suffix.c_str(), false_rate, suffix.c_str(), wrong, suffix.c_str(), p50, suffix.c_str(), p90,
                          suffix.c_str(), suggested);
            bench.push_back(line);
        }
    }
    // The same 10,000 programs with every Goto's arc a cone (ModelOptions::goal_arcs).
    ModelOptions cones;
    cones.goal_arcs = true;
    const StepResult cone_step = bench_step(10000, quick ? 20 : 300, seed, cones);
    const std::size_t restored = quick ? 200 : 2000;
    const double restore_s = bench_restore(restored, seed);
    const auto [observe_ms, step_ms] = bench_observe(quick ? 1000 : 10000, quick ? 20 : 200, seed);
    std::printf("\n");
    for (const auto& r : rs) {
        std::printf("BENCH intention_step_%zu %.4f ms\n", r.programs, r.ms);
    }
    std::printf("BENCH intention_step_10000_cone %.4f ms\n", cone_step.ms);
    std::printf("BENCH intention_restore_%zu %.3f s\n", restored, restore_s);
    std::printf("BENCH intention_observe_over_step %.2f ratio\n", observe_ms / step_ms);
    std::printf("BENCH intention_step_per_state %.2f ns\n", b * 1e6);
    std::printf("BENCH intention_step_linearity %.3f ratio\n", worst);
    for (const auto& line : bench) {
        std::printf("%s", line.c_str());
    }
    return 0;
}
