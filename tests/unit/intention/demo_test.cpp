// The demonstration of thesis section 6.2 (Figures 21-23), in the simulated lab: three
// programs like Phi1, Phi2, Phi3, each run four times with path variation to build
// lambda_1..3, then the three test sequences. Writes the log delta_t(i) and delta_t(i)
// images, the observations and the training runs as PNGs into $PBI_ARTIFACTS (or the
// working directory) and prints their paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

#include <pbi_idl/parameters.hpp>

#include "intention/network.hpp"
#include "intention/plot.hpp"
#include "intention/simulate.hpp"

namespace pbi::intention {
namespace {

msg::PrimitiveCall vacuum(const std::string& s) { return msg::primitive_call("Vacuum", {msg::word_parameter("state", s)}); }
msg::PrimitiveCall area(double x0, double y0, double x1, double y1)
{
    return msg::primitive_call("AreaCoverage", {msg::point_parameter("p0", x0, y0), msg::point_parameter("p1", x1, y1)});
}
msg::PrimitiveCall go_home() { return msg::primitive_call("GoHome"); }

// Figure 21's positions, placed in deploy/worlds/lab.world (boxes at x 2.5..3.3, y 0.8..1.6
// and x 3.8..4.6, y -1.7..-0.9).
constexpr double P1[2] = {1.0, -1.2}, P2[2] = {0.7, -2.1}, P3[2] = {2.0, -1.1};
constexpr double S1[2] = {1.5, 1.9}, S2[2] = {4.0, 2.0}, S3[2] = {4.9, 0.5}, S4[2] = {5.9, 1.8};
constexpr double T1[2] = {5.6, -2.0}, T2[2] = {5.6, -0.2}, T3[2] = {3.2, -0.2};

std::vector<msg::PrimitiveCall> phi1()
{
    return {goto_call(P1[0], P1[1]), vacuum("on"), area(P2[0], P2[1], P3[0], P3[1]), vacuum("off"), go_home()};
}
std::vector<msg::PrimitiveCall> phi2()
{
    return {vacuum("on"), goto_call(S1[0], S1[1]), goto_call(S2[0], S2[1]), area(S3[0], S3[1], S4[0], S4[1]), go_home()};
}
std::vector<msg::PrimitiveCall> phi3() { return {goto_call(T1[0], T1[1]), goto_call(T2[0], T2[1]), goto_call(T3[0], T3[1])}; }

std::filesystem::path artifacts()
{
    const char* a = std::getenv("PBI_ARTIFACTS");
    std::filesystem::path dir = a && *a ? a : std::filesystem::current_path();
    std::filesystem::create_directories(dir);
    return dir;
}

void save(const Image& img, const std::string& name)
{
    const auto path = artifacts() / name;
    auto r = write_png(path.string(), img);
    ASSERT_TRUE(r) << r.error().message();
    std::printf("PNG %s\n", path.c_str());
}

struct Demo {
    robot::World world;
    std::vector<ProgramModel> models;
    std::map<std::string, std::vector<Execution>> runs;
};

const Demo& demo()
{
    static const Demo d = [] {
        Demo out;
        auto w = robot::load_world(std::string(PBI_SOURCE_DIR) + "/deploy/worlds/lab.world");
        if (!w) {
            throw std::runtime_error(w.error().message());
        }
        out.world = *w;
        const std::vector<std::pair<std::string, std::vector<msg::PrimitiveCall>>> programs = {
            {"phi1", phi1()}, {"phi2", phi2()}, {"phi3", phi3()}};
        uint64_t seed = 100;
        for (const auto& [name, calls] : programs) {
            std::vector<Execution> runs;
            for (int r = 0; r < 4; ++r) {
                RunOptions o;
                o.seed = ++seed;
                o.require_success = false;  // a GoHome may miss the station after drift
                auto e = run_program(out.world, calls, o);
                if (!e) {
                    throw std::runtime_error(name + " run " + std::to_string(r) + ": " + e.error().message());
                }
                runs.push_back(*e);
            }
            auto m = ProgramModel::build(name, calls, runs);
            if (!m) {
                throw std::runtime_error(m.error().message());
            }
            out.models.push_back(*m);
            out.runs[name] = runs;
        }
        return out;
    }();
    return d;
}

const ProgramModel& model(const std::string& name)
{
    for (const auto& m : demo().models) {
        if (m.name() == name) {
            return m;
        }
    }
    throw std::runtime_error("no model " + name);
}

struct Result {
    std::vector<std::string> program;    // per step: program of the best state, "" for s00
    std::vector<uint32_t> index;         // its index in the program
    std::vector<std::vector<double>> log_delta, delta;
};

Result recognise(const std::vector<Observation>& obs, const std::string& tag)
{
    const Demo& d = demo();
    std::vector<const ProgramModel*> ptrs;
    for (const auto& m : d.models) {
        ptrs.push_back(&m);
    }
    Network net(ptrs);
    Result r;
    for (const auto& o : obs) {
        net.step(o);
        const int p = net.program_of(net.best());
        r.program.push_back(p < 0 ? "" : net.program_name(static_cast<std::size_t>(p)));
        r.index.push_back(net.index_in_program(net.best()));
        std::vector<double> l;
        for (double v : net.tokens()) {
            l.push_back(v > 0 ? std::log(v) : std::log(1e-300));
        }
        r.log_delta.push_back(l);
        // delta_t(i) / max_i delta_t(i): the best state of each step is white (s00 shares
        // its token with every start state, so its own delta is 1 / (P + 1) in garbage).
        std::vector<double> rel = net.tokens();
        const double mx = *std::max_element(rel.begin(), rel.end());
        for (auto& v : rel) {
            v /= mx;
        }
        r.delta.push_back(rel);
    }
    std::vector<std::size_t> rows;
    for (std::size_t p = 0; p < net.program_count(); ++p) {
        rows.push_back(net.program_offset(p));
    }
    save(trellis_image(r.log_delta, -60, 0, 3, 10, rows), "intention_" + tag + "_log_delta.png");
    save(trellis_image(r.delta, 0, 1, 3, 10, rows), "intention_" + tag + "_delta.png");
    save(trajectory_image(d.world, obs), "intention_" + tag + "_observations.png");
    std::string line;
    for (std::size_t t = 0; t < r.program.size(); ++t) {
        line += r.program[t].empty() ? "0" : r.program[t].substr(3) + ":" + std::to_string(r.index[t]);
        line += ' ';
    }
    std::printf("%s best states: %s\n", tag.c_str(), line.c_str());
    return r;
}

double fraction(const Result& r, const std::string& program, std::size_t from = 0, std::size_t to = SIZE_MAX)
{
    to = std::min(to, r.program.size());
    std::size_t n = 0;
    for (std::size_t t = from; t < to; ++t) {
        n += r.program[t] == program ? 1 : 0;
    }
    return to > from ? static_cast<double>(n) / static_cast<double>(to - from) : 0;
}

// True when the program's states, where it is the best, go forward only, ignoring
// hesitations shorter than 4 steps (0.8 s): the index sequence after a running median
// of 7 never decreases.
bool in_order(const Result& r, const std::string& program, std::size_t from = 0, std::size_t to = SIZE_MAX)
{
    to = std::min(to, r.program.size());
    std::vector<uint32_t> seq;
    for (std::size_t t = from; t < to; ++t) {
        if (r.program[t] == program) {
            seq.push_back(r.index[t]);
        }
    }
    uint32_t last = 0;
    for (std::size_t i = 0; i < seq.size(); ++i) {
        std::vector<uint32_t> w(seq.begin() + static_cast<long>(i < 3 ? 0 : i - 3),
                                seq.begin() + static_cast<long>(std::min(seq.size(), i + 4)));
        std::nth_element(w.begin(), w.begin() + static_cast<long>(w.size() / 2), w.end());
        const uint32_t m = w[w.size() / 2];
        if (m < last) {
            return false;
        }
        last = m;
    }
    return true;
}

std::size_t distinct_states(const Result& r, const std::string& program)
{
    std::set<uint32_t> s;
    for (std::size_t t = 0; t < r.program.size(); ++t) {
        if (r.program[t] == program) {
            s.insert(r.index[t]);
        }
    }
    return s.size();
}

TEST(IntentionDemo, TrainingRunsAndDensities)
{
    const Demo& d = demo();
    for (const auto& [name, runs] : d.runs) {
        std::vector<std::vector<Observation>> all;
        for (const auto& e : runs) {
            all.push_back(e.poses);
        }
        save(trajectory_image(d.world, all), "intention_train_" + name + ".png");
    }
    ASSERT_EQ(d.models.size(), 3u);
    EXPECT_EQ(d.models[0].state_count(), 7u);  // 5 primitives + start + end
    EXPECT_EQ(d.models[2].state_count(), 5u);
    // lambda_3's Goto(T2) arc is centred between T1 and T2.
    const auto& g = d.models[2].self_arc(2).position.mean();
    EXPECT_NEAR(g.x(), 0.5 * (T1[0] + T2[0]), 0.3);
    EXPECT_NEAR(g.y(), 0.5 * (T1[1] + T2[1]), 0.4);
}

TEST(IntentionDemo, Test1TrainingRunFollowsLambda1InOrder)
{
    const auto& obs = demo().runs.at("phi1")[0].poses;
    const Result r = recognise(obs, "test1");
    EXPECT_GE(fraction(r, "phi1"), 0.9);
    EXPECT_TRUE(in_order(r, "phi1"));
    EXPECT_GE(distinct_states(r, "phi1"), 5u);  // most of s10..s1e
}

TEST(IntentionDemo, Test2Lambda2ThenLambda3)
{
    const Demo& d = demo();
    RunOptions o;
    o.seed = 999;
    auto e = run_program(d.world,
                         {goto_call(S1[0], S1[1]), goto_call(S2[0], S2[1]), goto_call(T3[0], T3[1]), goto_call(T1[0], T1[1]),
                          goto_call(T2[0], T2[1]), goto_call(T3[0], T3[1])},
                         o);
    ASSERT_TRUE(e) << e.error().message();
    const Result r = recognise(e->poses, "test2");
    // Steps of each part, from the primitive spans.
    auto step_at = [&](double t) {
        std::size_t i = 0;
        while (i < e->poses.size() && e->poses[i].t < t) {
            ++i;
        }
        return i;
    };
    std::size_t left_home = 0;  // every program starts at home: no program is told apart there
    while (left_home < e->poses.size() && std::hypot(e->poses[left_home].x, e->poses[left_home].y) < 0.5) {
        ++left_home;
    }
    const std::size_t s2_end = step_at(e->actions[1].end);     // Home -> S1 -> S2
    const std::size_t t1_end = step_at(e->actions[3].end);     // ... -> T3 -> T1
    EXPECT_GE(fraction(r, "phi2", left_home, s2_end), 0.8);
    EXPECT_GE(fraction(r, "phi3", t1_end, SIZE_MAX), 0.8);     // T1 -> T2 -> T3
    EXPECT_TRUE(in_order(r, "phi2", 0, s2_end));
    EXPECT_TRUE(in_order(r, "phi3", t1_end));
    // lambda_2 first, then lambda_3: the programs that held the best state for 2 s or
    // more (10 steps, the Monitor's default before it suggests), in the order they did,
    // read phi2 ... phi2 phi3 ... phi3.
    std::vector<std::string> runs;
    // Only primitive states count (every program's start state sits at home).
    std::vector<std::string> on_primitive(r.program.size());
    for (std::size_t t = 0; t < r.program.size(); ++t) {
        const auto* m = r.program[t].empty() ? nullptr : &model(r.program[t]);
        if (m && r.index[t] >= 1 && r.index[t] + 1 < m->state_count()) {
            on_primitive[t] = r.program[t];
        }
    }
    for (std::size_t t = 0, n = 0; t < on_primitive.size(); ++t) {
        n = t > 0 && on_primitive[t] == on_primitive[t - 1] ? n + 1 : 1;
        if (n == 10 && !on_primitive[t].empty() && (runs.empty() || runs.back() != on_primitive[t])) {
            runs.push_back(on_primitive[t]);
        }
    }
    EXPECT_EQ(runs, (std::vector<std::string>{"phi2", "phi3"}));
}

TEST(IntentionDemo, Test3RandomTrajectoryIsGarbage)
{
    const Demo& d = demo();
    RunOptions o;
    o.seed = 4242;
    o.start = {3.0, 0.0, 1.0};  // away from home, where every program starts
    auto e = random_drive(d.world, 60, o);
    ASSERT_TRUE(e) << e.error().message();
    const Result r = recognise(e->poses, "test3");
    EXPECT_GE(fraction(r, ""), 0.8);
}

}  // namespace
}  // namespace pbi::intention
