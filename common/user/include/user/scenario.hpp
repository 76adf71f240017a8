// What a simulated person does in a scenario: hand steps (hand/script.hpp), speech, and
// waiting for what the robot does, one step a line:
//
//   right PTI at 2.0 1.5 hold 1.5 saying "go there" [after 0.4]
//   say "program one"
//   wait [on ROBOT] until idle | moving | bumper | running PROGRAM | suggestion
//                         | near X Y [R] | vacuum on|off   [timeout S]
//   pause 1.0
//   place box XMIN YMIN XMAX YMAX [as ID]      (into the simulated room; ID default "box")
//   remove box ID
//
// A hand step may say something while it is performed (`after` seconds from its start,
// default 0.3); `say` speaks with both hands at rest; `wait until` rests the hands until
// the condition holds (or fails the scenario after `timeout`, default 60 s). `idle` holds
// once the robot and the arbiter have both been heard from about it and no task runs: the
// first `wait until idle` is the proof that a request made now reaches an arbiter that
// knows the robot (a secure bus may take seconds to authenticate each pair). `on ROBOT`
// watches that robot (its robot_id) instead of the person's own (pbi-user's robot_id):
// "wait on green until idle" when two robots share the room.
#pragma once

#include <string>
#include <vector>

#include "base/status.hpp"
#include "hand/script.hpp"

namespace pbi::user {

struct Condition {
    enum class Kind { kIdle, kMoving, kBumper, kRunning, kSuggestion, kNear, kVacuum };
    Kind kind = Kind::kIdle;
    std::string robot;    // whose state; empty: the person's robot
    std::string program;  // kRunning
    bool vacuum_on = true;  // kVacuum
    double x = 0, y = 0, radius = 0.3;  // kNear, m
    double timeout = 60;  // s
};

struct ScenarioStep {
    enum class Kind { kHands, kSay, kWait, kObstacle };
    Kind kind = Kind::kHands;
    hand::ScriptStep hands;  // kHands
    std::string speech;      // kHands (optional) and kSay
    double speech_after = 0.3;  // s after the step starts
    Condition condition;     // kWait
    std::string obstacle_id = "box";     // kObstacle
    bool present = true;                 // kObstacle: place (true) or remove
    double box[4] = {0, 0, 0, 0};        // kObstacle: x_min y_min x_max y_max, m
    std::string text;        // as written
};

// One step; the error quotes it and says what was expected.
base::Expected<ScenarioStep> parse_scenario_step(const std::string& text);
// Every step; the error names the step's number (1-based).
base::Expected<std::vector<ScenarioStep>> parse_scenario(const std::vector<std::string>& steps);

// What the person sees of the system (of one robot), for `wait until`.
struct Observation {
    bool robot_known = false;   // a RobotState has arrived
    double x = 0, y = 0;        // robot position, m
    bool bumper = false;        // in contact now
    bool vacuum_on = false;     // the robot's vacuum
    long bumps = 0;             // contacts begun so far (a bump lasts a few tens of ms)
    bool arbiter_known = false;  // an ArbitrationStatus for the robot has arrived: the arbiter
                                 // has its capabilities and this person hears the arbiter
    bool task_running = false;  // the arbiter runs a task for the robot
    std::string running_program;  // the program it runs, if any
    long suggestions = 0;       // suggestions seen so far
};

// True when `c` holds now; `start` is what was seen when the wait began (a bump or a
// suggestion counts only if it came after).
bool holds(const Condition& c, const Observation& now, const Observation& start);

}  // namespace pbi::user
