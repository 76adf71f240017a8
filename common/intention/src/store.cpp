#include "intention/store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <pbi_idl/pbi_reflect.hpp>

#include "intention.pb.h"

namespace pbi::intention {

namespace {

void put(const ArcStats& a, proto::Arc* p)
{
    p->set_n(a.position.n);
    p->set_mean_x(a.position.mean.x());
    p->set_mean_y(a.position.mean.y());
    p->set_cov_xx(a.position.cov(0, 0));
    p->set_cov_xy(a.position.cov(0, 1));
    p->set_cov_yy(a.position.cov(1, 1));
    p->set_heading_n(a.heading.n);
    p->set_mean_cos(a.heading.mean_cos);
    p->set_mean_sin(a.heading.mean_sin);
}

ArcStats get(const proto::Arc& p)
{
    ArcStats a;
    a.position.n = p.n();
    a.position.mean = {p.mean_x(), p.mean_y()};
    a.position.cov << p.cov_xx(), p.cov_xy(), p.cov_xy(), p.cov_yy();
    a.heading.n = p.heading_n();
    a.heading.mean_cos = p.mean_cos();
    a.heading.mean_sin = p.mean_sin();
    return a;
}

void put(const GoalStats& g, proto::Goal* p)
{
    p->set_direction_n(g.direction.n);
    p->set_direction_cos(g.direction.mean_cos);
    p->set_direction_sin(g.direction.mean_sin);
    p->set_drive_n(g.drive.n);
    p->set_drive_cos(g.drive.mean_cos);
    p->set_drive_sin(g.drive.mean_sin);
    p->set_turning(g.turning);
}

GoalStats get(const proto::Goal& p)
{
    GoalStats g;
    g.direction = {p.direction_n(), p.direction_cos(), p.direction_sin()};
    g.drive = {p.drive_n(), p.drive_cos(), p.drive_sin()};
    g.turning = p.turning();
    return g;
}

std::string err(const std::string& path, const std::string& what) { return path + ": " + what + ": " + std::strerror(errno); }

}  // namespace

Expected<bool> save_models(const std::string& path, const std::vector<const ProgramModel*>& models, base::FileSystem& fs)
{
    return save_models(path, models, {}, fs);
}

Expected<bool> save_models(const std::string& path, const std::vector<const ProgramModel*>& models,
                           const std::map<std::string, Answers>& answers, base::FileSystem& fs)
{
    proto::ModelFile file;
    for (const auto& [program, a] : answers) {
        auto* p = file.add_answers();
        p->set_program(program);
        p->set_accepts(a.accepts);
        p->set_declines(a.declines);
        p->set_offset(a.offset);
    }
    file.set_version(kModelFileVersion);
    for (const ProgramModel* m : models) {
        auto* p = file.add_programs();
        p->set_name(m->name());
        for (const auto& c : m->primitives()) {
            p->add_primitives_json(msg::to_json(c).dump());
        }
        p->set_executions(m->executions());
        p->set_min_sigma(m->options().min_sigma);
        p->set_min_sigma_theta(m->options().min_sigma_theta);
        auto* g = p->mutable_goal_options();
        g->set_goal_arcs(m->options().goal_arcs);
        g->set_start_offset(m->options().start_offset);
        g->set_goal_radius(m->options().goal_radius);
        g->set_turn_limit(m->options().turn_limit);
        g->set_max_cone_spread(m->options().max_cone_spread);
        for (std::size_t k = 0; k < m->state_count(); ++k) {
            const auto& st = m->stats(k);
            auto* s = p->add_states();
            put(st.self, s->mutable_self());
            put(st.next, s->mutable_next());
            s->set_on(st.on);
            s->set_off(st.off);
            if (st.goal.direction.n > 0 || st.goal.drive.n > 0 || st.goal.turning > 0) {
                put(st.goal, s->mutable_goal());
            }
        }
    }
    std::string bytes;
    if (!file.SerializeToString(&bytes)) {
        return Error{path + ": cannot serialise the models"};
    }
    if (const base::Status s = base::replace_file(fs, path, bytes); !s) {
        return Error{s.error().message()};
    }
    return true;
}

namespace {

Expected<proto::ModelFile> read_file(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return Error{err(path, "cannot open")};
    }
    std::ostringstream os;
    os << in.rdbuf();
    proto::ModelFile file;
    if (!file.ParseFromString(os.str())) {
        return Error{path + ": not a program model file (protobuf parse failed)"};
    }
    if (file.version() == 0 || file.version() > kModelFileVersion) {
        return Error{path + ": version " + std::to_string(file.version()) + " (this build reads 1.." +
                     std::to_string(kModelFileVersion) + ")"};
    }
    return file;
}

}  // namespace

Expected<std::map<std::string, Answers>> load_answers(const std::string& path)
{
    auto file = read_file(path);
    if (!file) {
        return file.error();
    }
    std::map<std::string, Answers> out;
    for (const auto& a : file->answers()) {
        if (!std::isfinite(a.offset())) {
            return Error{path + ": answers of program '" + a.program() + "': offset " + std::to_string(a.offset()) +
                         " is not a finite number"};
        }
        out[a.program()] = Answers{a.accepts(), a.declines(), a.offset()};
    }
    return out;
}

Expected<std::vector<ProgramModel>> load_models(const std::string& path)
{
    auto read = read_file(path);
    if (!read) {
        return read.error();
    }
    const proto::ModelFile& file = *read;
    std::vector<ProgramModel> out;
    for (int i = 0; i < file.programs_size(); ++i) {
        const auto& p = file.programs(i);
        std::vector<msg::PrimitiveCall> calls;
        for (int k = 0; k < p.primitives_json_size(); ++k) {
            msg::PrimitiveCall c;
            try {
                msg::from_json(nlohmann::ordered_json::parse(p.primitives_json(k)), c, "primitive");
            } catch (const std::exception& e) {
                return Error{path + ": program '" + p.name() + "' primitive " + std::to_string(k) + ": " + e.what()};
            }
            calls.push_back(c);
        }
        std::vector<StateStats> states;
        for (const auto& s : p.states()) {
            StateStats st;
            st.self = get(s.self());
            st.next = get(s.next());
            st.on = s.on();
            st.off = s.off();
            if (s.has_goal()) {
                st.goal = get(s.goal());
            }
            states.push_back(st);
        }
        ModelOptions o;
        o.min_sigma = p.min_sigma();
        o.min_sigma_theta = p.min_sigma_theta();
        if (!(o.min_sigma > 0) || !(o.min_sigma_theta > 0)) {
            return Error{path + ": program '" + p.name() + "': density floors " + std::to_string(o.min_sigma) + ", " +
                         std::to_string(o.min_sigma_theta) + " must be > 0"};
        }
        if (p.has_goal_options()) {
            const auto& g = p.goal_options();
            o.goal_arcs = g.goal_arcs();
            o.start_offset = g.start_offset();
            o.goal_radius = g.goal_radius();
            o.turn_limit = g.turn_limit();
            if (g.has_max_cone_spread()) {
                o.max_cone_spread = g.max_cone_spread();
            }
            if (!(o.start_offset > 0) || !(o.goal_radius >= 0) || !(o.turn_limit > 0) || !std::isfinite(o.goal_radius) ||
                !(o.max_cone_spread >= 0)) {
                return Error{path + ": program '" + p.name() + "': goal options start_offset " +
                             std::to_string(o.start_offset) + ", goal_radius " + std::to_string(o.goal_radius) +
                             ", turn_limit " + std::to_string(o.turn_limit) + ", max_cone_spread " +
                             std::to_string(o.max_cone_spread) + " are not usable"};
            }
        }
        auto m = ProgramModel::from_stats(p.name(), calls, states, p.executions(), o);
        if (!m) {
            return Error{path + ": " + m.error().message()};
        }
        out.push_back(std::move(*m));
    }
    return out;
}

}  // namespace pbi::intention
