#include "store/library.hpp"

#include "library.pb.h"

namespace pbi::store {

namespace fs = std::filesystem;

namespace {

void to_pb(const msg::Program& p, pb::Program& out)
{
    out.set_name(p.name());
    out.set_robot_kind(p.robot_kind());
    out.set_created(p.created());
    out.set_modified(p.modified());
    out.set_revision(p.revision());
    out.set_author(p.author());
    for (const auto& c : p.primitives()) {
        pb::PrimitiveCall* pc = out.add_primitives();
        pc->set_primitive(c.primitive());
        for (const auto& par : c.parameters()) {
            pb::Parameter* pp = pc->add_parameters();
            pp->set_name(par.name());
            pp->set_kind(static_cast<int32_t>(par.kind()));
            for (double v : par.values()) {
                pp->add_values(v);
            }
            for (const auto& q : par.points()) {
                pb::Point3* pq = pp->add_points();
                pq->set_x(q.x());
                pq->set_y(q.y());
                pq->set_z(q.z());
            }
            pp->set_word(par.word());
        }
    }
}

msg::Program from_pb(const pb::Program& p, const std::string& origin)
{
    msg::Program out;
    out.name(p.name());
    out.robot_kind(p.robot_kind());
    out.created(p.created());
    out.modified(p.modified());
    out.revision(p.revision());
    out.author(p.author());
    std::vector<msg::PrimitiveCall> calls;
    for (const auto& pc : p.primitives()) {
        msg::PrimitiveCall c;
        c.primitive(pc.primitive());
        std::vector<msg::Parameter> params;
        for (const auto& pp : pc.parameters()) {
            if (pp.kind() < static_cast<int32_t>(msg::PARAMETER_SCALAR) || pp.kind() > static_cast<int32_t>(msg::PARAMETER_WORD)) {
                throw StoreError(origin + ": program '" + p.name() + "': parameter '" + pp.name() + "' has kind " +
                                 std::to_string(pp.kind()));
            }
            msg::Parameter par;
            par.name(pp.name());
            par.kind(static_cast<msg::ParameterKind>(pp.kind()));
            par.values(std::vector<double>(pp.values().begin(), pp.values().end()));
            std::vector<msg::Point3> pts;
            for (const auto& q : pp.points()) {
                msg::Point3 m;
                m.x(q.x());
                m.y(q.y());
                m.z(q.z());
                pts.push_back(m);
            }
            par.points(std::move(pts));
            par.word(pp.word());
            params.push_back(std::move(par));
        }
        c.parameters(std::move(params));
        calls.push_back(std::move(c));
    }
    out.primitives(std::move(calls));
    return out;
}

}  // namespace

std::string ProgramLibrary::encode(const std::map<std::string, msg::Program>& programs)
{
    pb::Library lib;
    lib.set_format(1);
    for (const auto& [name, p] : programs) {
        to_pb(p, *lib.add_programs());
    }
    std::string bytes;
    if (!lib.SerializeToString(&bytes)) {
        throw StoreError("program library: cannot encode");
    }
    return bytes;
}

std::map<std::string, msg::Program> ProgramLibrary::decode(const std::string& bytes, const std::string& origin)
{
    pb::Library lib;
    if (!lib.ParseFromString(bytes)) {
        throw StoreError(origin + ": not a program library (protobuf parse failed, " + std::to_string(bytes.size()) +
                         " bytes)");
    }
    if (lib.format() != 1) {
        throw StoreError(origin + ": unknown library format " + std::to_string(lib.format()));
    }
    std::map<std::string, msg::Program> out;
    for (const auto& p : lib.programs()) {
        if (p.name().empty()) {
            throw StoreError(origin + ": a program without a name");
        }
        out[p.name()] = from_pb(p, origin);
    }
    return out;
}

std::map<std::string, msg::Program> ProgramLibrary::read(const fs::path& file, base::FileSystem& files)
{
    auto bytes = files.read_file(file.string());
    if (!bytes) {
        throw StoreError(bytes.error().message());
    }
    if (!bytes->has_value()) {
        return {};
    }
    return decode(**bytes, file.string());
}

ProgramLibrary::ProgramLibrary(fs::path file, base::FileSystem& files) : file_(std::move(file)), fs_(files)
{
    programs_ = read(file_, fs_);
    // A leftover of a writer that died mid-save; failing to remove it costs only space.
    (void)base::remove_stale_temporaries(fs_, file_.string());
}

base::Status ProgramLibrary::commit(std::map<std::string, msg::Program> next)
{
    if (file_.has_parent_path()) {
        std::error_code ec;
        fs::create_directories(file_.parent_path(), ec);
        if (ec) {
            return base::Error(file_.parent_path().string() + ": cannot create directory: " + ec.message());
        }
    }
    if (base::Status s = base::replace_file(fs_, file_.string(), encode(next)); !s) {
        return s;
    }
    programs_ = std::move(next);
    return base::Status::Ok();
}

base::Expected<msg::Program> ProgramLibrary::save(msg::Program p, int64_t now_ns)
{
    if (p.name().empty()) {
        return base::Error("save: the program has no name");
    }
    auto next = programs_;
    const auto it = programs_.find(p.name());
    if (it == programs_.end()) {
        p.revision(1);
        p.created(now_ns);
    } else {
        p.revision(it->second.revision() + 1);
        p.created(it->second.created());
    }
    p.modified(now_ns);
    next[p.name()] = p;
    if (base::Status s = commit(std::move(next)); !s) {
        return s.error();
    }
    return p;
}

base::Status ProgramLibrary::remove(const std::string& name)
{
    if (!programs_.count(name)) {
        return base::Error("no program '" + name + "'" + (programs_.empty() ? " (the library is empty)" : ""));
    }
    auto next = programs_;
    next.erase(name);
    return commit(std::move(next));
}

base::Expected<msg::Program> ProgramLibrary::rename(const std::string& from, const std::string& to, int64_t now_ns)
{
    const auto it = programs_.find(from);
    if (it == programs_.end()) {
        return base::Error("no program '" + from + "'");
    }
    if (to.empty()) {
        return base::Error("rename '" + from + "': the new name is empty");
    }
    if (programs_.count(to)) {
        return base::Error("rename '" + from + "': a program '" + to + "' exists");
    }
    auto next = programs_;
    msg::Program p = it->second;
    next.erase(from);
    p.name(to);
    p.revision(p.revision() + 1);
    p.modified(now_ns);
    next[to] = p;
    if (base::Status s = commit(std::move(next)); !s) {
        return s.error();
    }
    return p;
}

const msg::Program* ProgramLibrary::find(const std::string& name) const
{
    const auto it = programs_.find(name);
    return it == programs_.end() ? nullptr : &it->second;
}

std::vector<std::string> ProgramLibrary::names() const
{
    std::vector<std::string> v;
    for (const auto& [k, p] : programs_) {
        v.push_back(k);
    }
    return v;
}

}  // namespace pbi::store
