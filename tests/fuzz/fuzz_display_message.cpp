// Browser messages to the GUI (services/display DisplayCore::on_client_message): any text
// a WebSocket client sends. A message is answered, never crashes the display, and what
// reaches the bus is well-formed.
#include "harness.hpp"

#include <cmath>

#include <pbi_idl/pbi_finite.hpp>

#include "display_service/core.hpp"
#include "web/hub.hpp"

namespace {

struct Sink : pbi::display_service::Outputs {
    void task(const pbi::msg::TaskRequest& r) override { check(r); }
    void program(const pbi::msg::ProgramCommand& c) override { check(c); }
    void response(const pbi::msg::SuggestionResponse& r) override { check(r); }
    // Every number sent on is finite.
    template <class T>
    static void check(const T& sample) {
        if (pbi::msg::first_non_finite(sample)) {
            __builtin_trap();
        }
    }
};

int run(const std::uint8_t* data, std::size_t size) {
    static pbi::web::Hub hub;
    static Sink sink;
    static pbi::display_service::DisplayCore core({}, hub, sink, [] { return int64_t{1'700'000'000'000'000'000}; }, "fuzz");
    const std::string reply = core.on_client_message("gui-1", pbi::fuzz::text(data, size));
    if (reply.empty()) {
        __builtin_trap();
    }
    return 0;
}

std::vector<std::string> seeds() {
    return {
        R"({"op":"goto","robot":"cye","x":1.0,"y":0.5})",
        R"({"op":"move","robot":"cye","velocity":0.3,"duration":2})",
        R"({"op":"stop","robot":"cye"})",
        R"({"op":"run_program","robot":"cye","name":"one"})",
        R"({"op":"save_program","name":"one","primitives":[{"primitive":"Goto","parameters":[{"name":"position","kind":"PARAMETER_POINTS","points":[{"x":1,"y":2,"z":0}]}]}]})",
        R"({"op":"respond","robot":"cye","suggestion_id":"s-1","answer":"accept"})",
    };
}

}  // namespace

PBI_FUZZ_TARGET(display_message, run, seeds)
