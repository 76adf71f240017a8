// The shipped semantics database has every row of thesis Table 5 with its priority, and
// a malformed database is one line naming the file, the line and the rule.
#include <fstream>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "interpretation/semantics.hpp"
#include "thrown.hpp"

namespace pbi::interpretation {
namespace {

const std::string kShipped = std::string(PBI_SOURCE_DIR) + "/deploy/semantics.xml";

TEST(Semantics, ShippedFileHasEveryTable5RowWithItsPriority)
{
    const Semantics s = Semantics::load(kShipped);
    EXPECT_EQ(s.priority("high"), 10);
    EXPECT_EQ(s.priority("medium"), 5);
    EXPECT_EQ(s.priority("low"), 3);
    // Table 5, row by row: rule -> task, priority level.
    const std::vector<std::tuple<std::string, std::string, int>> rows = {
        {"stop", "Stop", 10}, {"stop_fists", "Stop", 10},                        // "Stop" or two closed fists
        {"goto_deictic", "Goto", 5},                                              // "Go" + deictic + Point
        {"move_forward", "Move", 5}, {"move_back", "Move", 5}, {"move_right", "Move", 5}, {"move_left", "Move", 5},
        {"move_waive_forward", "Move", 5}, {"move_waive_backward", "Move", 5},   // 'Waive'
        {"move_waive_forward_voice", "Move", 5}, {"move_waive_backward_voice", "Move", 5},  // "Go" + 'Waive'
        {"go_home", "GoHome", 5},
        {"vacuum_on", "Vacuum", 5}, {"vacuum_off", "Vacuum", 5},
        {"turn", "Turn", 5}, {"turn_right", "Turn", 5},
        {"cover_area", "AreaCoverage", 5},
        {"program", "", 3}, {"complete", "", 3}, {"execute_program", "", 3}};
    for (const auto& [name, task, priority] : rows) {
        const Rule* r = s.find(name);
        ASSERT_NE(r, nullptr) << name;
        EXPECT_EQ(r->task, task) << name;
        EXPECT_EQ(r->priority, priority) << name;
    }
    EXPECT_EQ(s.find("program")->action, Rule::Action::kStartProgramming);
    EXPECT_EQ(s.find("complete")->action, Rule::Action::kFinishProgramming);
    EXPECT_EQ(s.find("execute_program")->action, Rule::Action::kExecuteProgram);
    EXPECT_EQ(s.find("stop_fists")->gesture->symbol, "GP2");
    EXPECT_EQ(s.find("cover_area")->gesture->symbol, "PT2");
}

// The database and the speech grammar agree: every <speech parse> is a public rule of
// deploy/speech/commands.gram, and every spoken command of the grammar has a rule.
TEST(Semantics, EveryParseIsARuleOfTheSpeechGrammar)
{
    std::ifstream in(std::string(PBI_SOURCE_DIR) + "/deploy/speech/commands.gram");
    ASSERT_TRUE(in);
    std::set<std::string> grammar;
    const std::regex rule(R"(^public <(\w+)>)");
    for (std::string line; std::getline(in, line);) {
        std::smatch m;
        if (std::regex_search(line, m, rule) && m[1] != "command") {
            grammar.insert(m[1]);
        }
    }
    ASSERT_GE(grammar.size(), 14u);
    const Semantics s = Semantics::load(kShipped);
    std::set<std::string> parses;
    for (const Rule& r : s.rules()) {
        if (r.parse) {
            EXPECT_TRUE(grammar.count(*r.parse)) << r.name << ": parse '" << *r.parse << "' is not in the grammar";
            parses.insert(*r.parse);
        }
    }
    EXPECT_EQ(parses, grammar);
}

std::string error_of(const std::string& xml)
{
    return testing::thrown<SemanticsError>([&] { Semantics::parse(xml, "bad.xml"); });
}

TEST(Semantics, MalformedDatabasesNameFileLineAndRule)
{
    EXPECT_EQ(error_of("<semantics>\n<rule name=\"a\" task=\"Stop\" priority=\"high\">\n<speech parse=\"stop\"/>\n"
                       "<call primitive=\"Stop\">\n</rule>\n</semantics>\n")
                  .substr(0, 10),
              "bad.xml:4:");  // the <call> left open
    EXPECT_EQ(error_of("<semantics>\n<rule name=\"go\" task=\"Goto\" priority=\"medium\">\n<speech parse=\"goto_deictic\"/>\n"
                       "<gesture class=\"Point\"/>\n<call primitive=\"Goto\"><point name=\"position\" param=\"target\"/></call>\n"
                       "</rule>\n</semantics>\n"),
              "bad.xml:5: rule 'go': <point> needs from=\"gesture\"");
    EXPECT_EQ(error_of("<semantics>\n\n<rule name=\"s\" task=\"Stop\" priority=\"urgent\">\n<speech parse=\"stop\"/>\n"
                       "<call primitive=\"Stop\"/>\n</rule>\n</semantics>\n"),
              "bad.xml:3: rule 's': priority \"urgent\" is not high, medium, low or a number");
    EXPECT_EQ(error_of("<semantics>\n<rule name=\"s\" task=\"Stop\" priority=\"high\" colour=\"red\">\n<speech parse=\"stop\"/>\n"
                       "<call primitive=\"Stop\"/>\n</rule>\n</semantics>\n"),
              "bad.xml:2: rule 's': <rule> has unknown attribute 'colour' (allowed: name task priority postcondition action)");
    EXPECT_EQ(error_of("<semantics>\n<rule name=\"s\" task=\"Stop\" priority=\"high\">\n<speech parse=\"stop\"/>\n"
                       "<call primitive=\"Stop\"/>\n</rule>\n<rule name=\"s\" task=\"Stop\" priority=\"high\">\n"
                       "<speech parse=\"stop\"/><call primitive=\"Stop\"/></rule>\n</semantics>\n"),
              "bad.xml:6: rule 's': a second rule of this name");
    EXPECT_EQ(error_of("<semantics>\n<rule name=\"m\" task=\"Move\" priority=\"medium\">\n<speech parse=\"move\"/>\n</rule>\n</semantics>\n"),
              "bad.xml:2: rule 'm': the rule has no <call>");
    EXPECT_EQ(error_of("<semantics>\n<rule name=\"m\" task=\"Move\" priority=\"medium\">\n<speech parse=\"move\"/>\n"
                       "<call primitive=\"Move\"><scalar name=\"velocity\" value=\"fast\"/></call>\n</rule>\n</semantics>\n"),
              "bad.xml:4: rule 'm': value: expected a number, got \"fast\"");
    EXPECT_EQ(error_of("<semantics>\n<rule name=\"w\" task=\"Move\" priority=\"medium\">\n"
                       "<call primitive=\"Move\"><scalar name=\"velocity\" from=\"gesture\" param=\"speed\"/></call>\n"
                       "</rule>\n</semantics>\n"),
              "bad.xml:3: rule 'w': parameter 'velocity' binds from the gesture, but the rule has no <gesture> (put it first)");
    EXPECT_EQ(error_of("<rules/>"), "bad.xml:1: the root element must be <semantics>");
    EXPECT_EQ(error_of("<semantics>\n</semantics>\n"), "bad.xml:1: no <rule>");
    EXPECT_EQ(testing::thrown<SemanticsError>([] { Semantics::load("/nonexistent/semantics.xml"); }),
              "/nonexistent/semantics.xml:0: cannot read the semantics database");
}

}  // namespace
}  // namespace pbi::interpretation
