// The GUI's access token and the validation of every browser message: without
// the token a browser watches but its commands are refused, counted, and nothing reaches
// the bus; absurd or oversized values are refused with the field named.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "display_service/core.hpp"

namespace pbi::display_service {
namespace {

using json = nlohmann::json;

struct Captured : Outputs {
    int sent = 0;
    void task(const msg::TaskRequest&) override { ++sent; }
    void program(const msg::ProgramCommand&) override { ++sent; }
    void response(const msg::SuggestionResponse&) override { ++sent; }
};

struct Access : ::testing::Test {
    web::Hub hub;
    Captured out;
    DisplayConfig config;
    std::unique_ptr<DisplayCore> core;
    void make() { core = std::make_unique<DisplayCore>(config, hub, out, [] { return int64_t{1}; }, "disp"); }
    json send(const std::string& text) { return json::parse(core->on_client_message("gui-1", text))["data"]; }
};

const char* kToken = "0123456789abcdef0123";

std::vector<std::string> control_messages(const std::string& token_field) {
    return {
        R"({"op":"goto","robot":"cye","x":1,"y":2)" + token_field + "}",
        R"({"op":"move","robot":"cye","velocity":0.2,"duration":1)" + token_field + "}",
        R"({"op":"stop","robot":"cye")" + token_field + "}",
        R"({"op":"run_program","robot":"cye","name":"one")" + token_field + "}",
        R"({"op":"save_program","name":"p","primitives":[{"primitive":"Stop"}])" + token_field + "}",
        R"({"op":"respond","robot":"cye","suggestion_id":"s","answer":"accept")" + token_field + "}",
    };
}

TEST_F(Access, WithoutATokenConfiguredAnyoneCommands) {
    make();
    for (const auto& m : control_messages("")) {
        EXPECT_TRUE(send(m)["ok"]) << m;
    }
    EXPECT_EQ(out.sent, 6);
    EXPECT_EQ(core->refused(), 0u);
    EXPECT_TRUE(send(R"({"op":"auth"})")["control"]);
}

TEST_F(Access, WithATokenOnlyBrowsersThatSendItCommand) {
    config.access_token = kToken;
    make();
    for (const auto& m : control_messages("")) {
        const json r = send(m);
        EXPECT_FALSE(r["ok"]) << m;
        EXPECT_NE(r["error"].get<std::string>().find("no access token"), std::string::npos) << r;
    }
    for (const auto& m : control_messages(R"(,"token":"0123456789abcdef0124")")) {
        const json r = send(m);
        EXPECT_FALSE(r["ok"]) << m;
        EXPECT_NE(r["error"].get<std::string>().find("wrong access token"), std::string::npos) << r;
    }
    for (const auto& m : control_messages(R"(,"token":"0123456789abcdef012")")) {  // a prefix is not the token
        EXPECT_FALSE(send(m)["ok"]) << m;
    }
    for (const auto& m : control_messages(R"(,"token":7)")) {
        EXPECT_FALSE(send(m)["ok"]) << m;
    }
    EXPECT_EQ(out.sent, 0);
    EXPECT_EQ(core->refused(), 24u);
    EXPECT_EQ(core->refused_unauthorised(), 24u);
    for (const auto& m : control_messages(std::string(R"(,"token":")") + kToken + "\"")) {
        EXPECT_TRUE(send(m)["ok"]) << m;
    }
    EXPECT_EQ(out.sent, 6);
    EXPECT_FALSE(send(R"({"op":"auth","token":"nope"})")["ok"]);
    const json ok = send(std::string(R"({"op":"auth","token":")") + kToken + "\"}");
    EXPECT_TRUE(ok["ok"]);
    EXPECT_TRUE(ok["control"]);
}

TEST_F(Access, AbsurdAndOversizedValuesAreRefusedWithTheField) {
    make();
    auto refused = [&](const std::string& text, const std::string& why) {
        const json r = send(text);
        EXPECT_FALSE(r["ok"]) << text;
        EXPECT_NE(r.value("error", "").find(why), std::string::npos) << r;
    };
    refused(R"({"op":"goto","robot":"cye","x":1e300,"y":0})", "field 'x' must be within");
    refused(R"({"op":"goto","robot":"cye","x":0,"y":-1001})", "field 'y' must be within");
    refused(R"({"op":"goto","robot":"cye","x":1e999,"y":0})", "");  // parses to inf or fails: refused either way
    refused(R"({"op":"move","robot":"cye","velocity":50,"duration":1})", "field 'velocity' must be within");
    refused(R"({"op":"stop","robot":")" + std::string(201, 'r') + "\"}", "field 'robot' is longer than 200");
    refused(R"({"op":"run_program","robot":"cye","name":")" + std::string(300, 'n') + "\"}", "field 'name' is longer");
    refused(R"({"op":"stop","robot":"cye","tag":{"deep":[1,2,3]}})", "field 'tag'");
    refused(R"({"op":"save_program","name":"p","primitives":[{"primitive":"Goto","parameters":[{"name":"position",)"
            R"("kind":"PARAMETER_POINTS","points":[{"x":1e300,"y":0,"z":0}]}]}]})",
            "primitives[0].parameters[0].points");
    refused(R"({"op":"save_program","name":"p","primitives":[{"primitive":"Move","parameters":[{"name":"velocity",)"
            R"("kind":"PARAMETER_SCALAR","values":[-1e100]}]}]})",
            "primitives[0].parameters[0].values");
    std::string many = R"({"op":"save_program","name":"p","primitives":[)";
    for (int i = 0; i < 201; ++i) many += std::string(i ? "," : "") + R"({"primitive":"Stop"})";
    refused(many + "]}", "at most 200 primitives");
    refused(R"({"op":")" + std::string(40, 'o') + "\"}", "field 'op' is longer than 32");
    EXPECT_EQ(out.sent, 0);
    EXPECT_EQ(core->refused(), 11u);
    // Within the limits it goes through.
    EXPECT_TRUE(send(R"({"op":"goto","robot":"cye","x":-1000,"y":999.5,"tag":"t1"})")["ok"]);
    EXPECT_EQ(out.sent, 1);
}

}  // namespace
}  // namespace pbi::display_service
