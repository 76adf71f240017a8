// pbi-interpret: interpretation (thesis 5.2), the program library and intention
// recognition (thesis 6) over the bus, on one app::ServiceLoop.
//
//   reads   pbi/speech               SpeechEvent       } each through its app::EntryGate:
//           pbi/gesture              GestureEvent      } a non-finite one refused (counted,
//           pbi/program/command      ProgramCommand    } logged), an absurd SpeechEvent too
//           pbi/task/status          ArbitrationStatus } (entry_gate.hpp); a GestureEvent
//           pbi/intention/suggestion Suggestion        } over its user's rate or beyond the
//           pbi/intention/response   SuggestionResponse} waiting bound dropped (gesture_gate.hpp);
//           pbi/robot/state          RobotState        } the rest into the one inbox, in
//           pbi/primitive/status     PrimitiveStatus   } arrival order. The last two only
//                                                        with intention on.
//   writes  pbi/task/request, pbi/interpretation, pbi/intention/response,
//           pbi/intention/suggestion, pbi/intention/trellis, pbi/program/library (BusOutputs,
//           one writer each)
// What goes where is Core's (core.hpp). Before the first sample: the program library
// loaded and on its topic, the intention models restored.
//
// The loop hands each inbox sample to the Core (a sample that throws is logged and
// skipped), then ticks it, and sleeps until the interpreter's next deadline, at most
// 100 ms (the seam's late runs). Gesture drops are logged at the first and then at most
// once a second. On SIGINT / SIGTERM: the exit lines and up to 1 s per reliable topic for
// its samples to be acknowledged; exit 0. A failure of the loop ends it the same way with 1.
#pragma once

#include <memory>
#include <string>

#include "app/refusals.hpp"
#include "app/shutdown.hpp"
#include "bus/bus.hpp"
#include "interpret_service/bus_adapter.hpp"
#include "interpret_service/config.hpp"
#include "interpret_service/core.hpp"
#include "interpret_service/entry_gate.hpp"
#include "interpret_service/gesture_gate.hpp"
#include "store/library.hpp"

namespace pbi::interpret_service {

class InterpretService {
public:
    // Loads the semantics database and the program library (either bad: app::ConfigError
    // naming the file, line and what to fix), publishes the library, restores the models,
    // then subscribes; samples that arrive before run() wait in the inbox. `participant` is
    // borrowed: it must outlive the service.
    InterpretService(const InterpretConfig& config, bus::Participant& participant);

    // Runs until SIGINT or SIGTERM (0) or a failure of the loop (1); returns the exit code.
    int run(app::ShutdownSignal& stop);

private:
    // The database first (its errors before the library's), then the rest.
    InterpretService(const InterpretConfig& config, interpretation::Semantics semantics, bus::Participant& participant);
    void drain();
    void log_gesture_drops(const char* what) const;

    const InterpretConfig config_;
    store::ProgramLibrary library_;
    BusOutputs outputs_;
    Core core_;
    Inbox inbox_;
    app::Refusals refusals_;
    GestureGate gestures_;
    const StopInputs stops_;  // what goes on the inbox's stop lane
    GestureLane gesture_lane_;
    std::unique_ptr<Subscriptions> subscriptions_;  // last: they go first
};

}  // namespace pbi::interpret_service
