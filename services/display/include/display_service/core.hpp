// pbi-display's logic, between the bus adapter and the web server (no DDS in here):
//
//   reads   pbi/robot/state          RobotState per robot: pose (at most max_state_rate_hz
//                                    to browsers) and a trail (a point every trail_spacing m)
//           pbi/robot/map            GridMap: the occupancy grid, sent as bytes (base64)
//           pbi/robot/path           RobotPath: the planned path of the running primitive
//           pbi/robot/capabilities   what each robot can do (the editor's palette)
//           pbi/task/status          running / suspended / queued, last decision and reason
//           pbi/primitive/status     the feed (primitives ending)
//           pbi/speech, pbi/gesture, pbi/interpretation   the feed of words, gestures and
//                                    what was understood or not
//           pbi/program/library      the programs and their steps
//           pbi/intention/trellis    the live plot
//           pbi/intention/suggestion the suggestion, and its ghost (ghost.hpp)
//           pbi/intention/response   any answer to the shown suggestion clears it everywhere
//   writes  pbi/task/request         Goto (click), Move (drag), Stop, program execution;
//                                    source "gui"
//           pbi/program/command      PROGRAM_SAVE from the iconic editor; source "gui"
//           pbi/intention/response   Accept / Decline, responder = the browser's id
//
// Browser channels (web/hub.hpp frames): states "robot/state", "robot/trail", "robot/map",
// "robot/path", "robot/capabilities", "task/status", "program", "intention/trellis",
// "intention/suggestion", "intention/ghost" keyed by robot id (programs by name); events
// "speech", "gesture", "interpretation", "primitive", "intention/response", "gui".
// Before any sample the page shows an empty map and no robot.
//
// Browser messages (JSON text), each answered to that browser with a "reply" frame
// {"ch":"reply","data":{"ok":bool,"op":...,"id":...,"error":...}}:
//   {"op":"goto","robot":"cye","x":1.0,"y":0.5}
//   {"op":"move","robot":"cye","velocity":0.3,"duration":2}
//   {"op":"stop","robot":"cye"}
//   {"op":"run_program","robot":"cye","name":"one"}
//   {"op":"save_program","name":"one","primitives":[<PrimitiveCall as JSON>...]}
//   {"op":"respond","robot":"cye","suggestion_id":"...","answer":"accept"|"decline"}
//     with "program":"three" an accept picks one of the suggestion's candidates (refused,
//     naming them, when it is none of them)
//   {"op":"auth","token":"..."}   answered with "control": whether this token may command
// With an access token configured, each of the control messages above carries
// "token":"..." too (the page takes it from its URL, /?token=...); without it, or with a
// wrong one, the message is refused and counted. Every message is validated: a JSON
// object under the server's size limit, known op, fields of the right type, strings at
// most max_text characters, numbers finite and within DisplayConfig's limits
// (config.hpp), strict PrimitiveCall JSON for the editor. A malformed message changes nothing and is answered
// with ok=false and the reason.
//
// Thread-safe: on_* (bus side) and on_client_message (server side) may run on different
// threads; one mutex guards the little state the core keeps.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "display_service/config.hpp"
#include "display_service/ghost.hpp"
#include "web/hub.hpp"

namespace pbi::display_service {

// Where the GUI's commands go (the adapter hands them to DDS publishers).
class Outputs {
public:
    virtual ~Outputs() = default;
    virtual void task(const msg::TaskRequest& r) = 0;
    virtual void program(const msg::ProgramCommand& c) = 0;
    virtual void response(const msg::SuggestionResponse& r) = 0;
};

class DisplayCore {
public:
    using Clock = std::function<int64_t()>;  // nanoseconds since the epoch

    // `hub` and `out` are borrowed for the core's lifetime. `instance` makes request ids
    // unique across displays (e.g. "pbi-display@host:pid").
    DisplayCore(DisplayConfig config, web::Hub& hub, Outputs& out, Clock now, std::string instance);

    void on_robot_state(const msg::RobotState& s);
    void on_map(const msg::GridMap& m);
    void on_path(const msg::RobotPath& p);
    void on_capabilities(const msg::RobotCapabilities& c);
    void on_task_status(const msg::ArbitrationStatus& s);
    void on_primitive_status(const msg::PrimitiveStatus& s);
    void on_speech(const msg::SpeechEvent& e);
    void on_gesture(const msg::GestureEvent& e);
    void on_interpretation(const msg::Interpretation& i);
    void on_program(const msg::Program& p);
    // A program deleted from the library (its instance disposed: only the name is set).
    void on_program_removed(const msg::Program& p);
    void on_trellis(const msg::IntentionTrellis& t);
    // Shows the suggestion at once, then simulates its ghost (may take a while).
    void on_suggestion(const msg::Suggestion& s);
    void on_response(const msg::SuggestionResponse& r);

    // One browser message; returns the reply frame for that browser.
    std::string on_client_message(const std::string& client_id, const std::string& text);

    // Browser messages refused so far (malformed, out of range, or without the token).
    uint64_t refused() const;
    uint64_t refused_unauthorised() const;

    // The map as the browser gets it: occupancy 0..255 per cell, base64.
    static std::string encode_map(const msg::GridMap& m);

private:
    struct RobotView {
        msg::Pose2 pose;
        bool have_pose = false;
        std::vector<std::pair<double, double>> trail;
        int64_t last_state_ns = 0;
        int64_t last_trail_ns = 0;
        bool trail_dirty = false;
        std::string kind;
        std::string suggestion_id;   // shown now, empty when none
        msg::Suggestion suggestion;
        std::unique_ptr<msg::GridMap> map;
    };
    void clear_suggestion(const msg::SuggestionResponse& r);
    std::string next_id(const std::string& client_id);
    msg::TaskRequest request(const std::string& client_id, const std::string& robot, const std::string& task,
                             long priority, std::vector<msg::PrimitiveCall> calls);

    const DisplayConfig config_;
    web::Hub& hub_;
    Outputs& out_;
    const Clock now_;
    const std::string instance_;
    std::mutex mutex_;
    std::map<std::string, RobotView> robots_;  // guarded by mutex_
    uint64_t counter_ = 0;                     // guarded by mutex_
    std::atomic<uint64_t> refused_{0}, unauthorised_{0};
};

}  // namespace pbi::display_service
