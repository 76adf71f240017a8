// The messages tests, integration tests and benchmarks send, each in one expression, so
// that no test writes its own builder:
//   msg::TaskRequest q = testing::task_request("go", "Goto").robot("cye").priority(5)
//                            .primitives({msg::primitive_call("Goto", {...})});
//   msg::PrimitiveCommand c = testing::primitive_command("c1", goto_call).robot("cye");
#pragma once

#include <chrono>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <pbi_idl/parameters.hpp>
#include <pbi_idl/pbi.h>

namespace pbi::testing {

// Now on the wall clock, in ns since the epoch: the time messages are stamped with.
inline int64_t now_ns()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A TaskRequest with the defaults of a test: robot "cye", TASK_EXECUTE, priority 5,
// source "test"; each setter overrides one field.
class TaskRequestBuilder {
public:
    TaskRequestBuilder(const std::string& id, const std::string& task)
    {
        q_.robot_id("cye");
        q_.request_id(id);
        q_.action(msg::TASK_EXECUTE);
        q_.task(task);
        q_.priority(5);
        q_.source("test");
    }
    TaskRequestBuilder& robot(const std::string& r) { q_.robot_id(r); return *this; }
    TaskRequestBuilder& action(msg::TaskAction a) { q_.action(a); return *this; }
    TaskRequestBuilder& priority(int32_t p) { q_.priority(p); return *this; }
    TaskRequestBuilder& primitives(const std::vector<msg::PrimitiveCall>& p) { q_.primitives(p); return *this; }
    TaskRequestBuilder& preconditions(const std::vector<std::string>& p) { q_.preconditions(p); return *this; }
    TaskRequestBuilder& postcondition(const std::string& p) { q_.postcondition(p); return *this; }
    TaskRequestBuilder& program(const std::string& name) { q_.program_name(name); return *this; }
    TaskRequestBuilder& source(const std::string& s) { q_.source(s); return *this; }
    operator msg::TaskRequest() const { return q_; }  // NOLINT: a builder converts implicitly
    msg::TaskRequest build() const { return q_; }

private:
    msg::TaskRequest q_;
};

inline TaskRequestBuilder task_request(const std::string& id, const std::string& task) { return {id, task}; }

// A command of request "test" (the request a test's heartbeat() keeps alive) for `robot`.
inline msg::PrimitiveCommand primitive_command(const std::string& id, const msg::PrimitiveCall& call,
                                               const std::string& robot = "cye", const std::string& request = "test")
{
    msg::PrimitiveCommand c;
    c.robot_id(robot);
    c.command_id(id);
    c.request_id(request);
    c.call(call);
    return c;
}

// The arbiter's heartbeat for `robot`: its status with `request` running, which keeps the
// robot's deadman from stopping that request's commands.
inline msg::ArbitrationStatus heartbeat(const std::string& robot, const std::string& request = "test")
{
    msg::ArbitrationStatus s;
    s.robot_id(robot);
    msg::TaskSummary task;
    task.request_id(request);
    s.running({task});
    return s;
}

// A ProgramCommand `id` that saves program `name` of `calls` (source "test"; the program's
// robot kind is `kind`, empty unless given).
inline msg::ProgramCommand program_save(const std::string& id, const std::string& name,
                                        const std::vector<msg::PrimitiveCall>& calls, const std::string& kind = "")
{
    msg::ProgramCommand c;
    c.command_id(id);
    c.action(msg::PROGRAM_SAVE);
    c.source("test");
    msg::Program p;
    p.name(name);
    p.robot_kind(kind);
    p.primitives(calls);
    c.target(p);
    return c;
}

// An accepted utterance of `words` (0.3 s per word, confidence 0.9 each) starting at
// `start_ns`, with the grammar's `parse`; event_id and source_id are the caller's.
inline msg::SpeechEvent speech_event(const std::string& parse, const std::string& words, int64_t start_ns)
{
    constexpr int64_t kWord = 300'000'000;
    msg::SpeechEvent e;
    e.parse(parse);
    e.accepted(true);
    e.start_time(start_ns);
    std::istringstream in(words);
    std::vector<msg::RecognizedWord> ws;
    int64_t t = start_ns;
    for (std::string w; in >> w; t += kWord) {
        msg::RecognizedWord rw;
        rw.text(w);
        rw.start_time(t);
        rw.end_time(t + kWord);
        rw.confidence(0.9);
        ws.push_back(rw);
    }
    e.end_time(t);
    e.words(ws);
    e.confidence(0.9);
    return e;
}

}  // namespace pbi::testing
