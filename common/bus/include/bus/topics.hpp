// Every PBI topic: its name, its type and what it is for (DESIGN.md's table).
// Services name topics through these constants, never by string.
#pragma once

#include <pbi_idl/pbi.h>

#include "bus/qos.hpp"

namespace pbi::bus {

template <class T>
struct Topic {
    using Type = T;
    const char* name;
    Intent intent;
};

namespace topics {
inline constexpr Topic<msg::GloveSample> kGlove{"pbi/glove", Intent::kSensorStream};
inline constexpr Topic<msg::AudioChunk> kAudio{"pbi/audio", Intent::kSensorStream};
inline constexpr Topic<msg::GestureEvent> kGesture{"pbi/gesture", Intent::kEvent};
inline constexpr Topic<msg::SpeechEvent> kSpeech{"pbi/speech", Intent::kEvent};
inline constexpr Topic<msg::TaskRequest> kTaskRequest{"pbi/task/request", Intent::kCommand};
inline constexpr Topic<msg::ArbitrationStatus> kTaskStatus{"pbi/task/status", Intent::kState};
inline constexpr Topic<msg::PrimitiveCommand> kPrimitiveCommand{"pbi/primitive/command", Intent::kCommand};
inline constexpr Topic<msg::PrimitiveStatus> kPrimitiveStatus{"pbi/primitive/status", Intent::kEvent};
inline constexpr Topic<msg::RobotState> kRobotState{"pbi/robot/state", Intent::kSensorStream};
inline constexpr Topic<msg::RobotCapabilities> kRobotCapabilities{"pbi/robot/capabilities", Intent::kState};
inline constexpr Topic<msg::GridMap> kRobotMap{"pbi/robot/map", Intent::kState};
inline constexpr Topic<msg::RobotPath> kRobotPath{"pbi/robot/path", Intent::kState};
inline constexpr Topic<msg::SimObstacle> kSimObstacle{"pbi/sim/obstacle", Intent::kState};
inline constexpr Topic<msg::SimTruth> kSimTruth{"pbi/sim/truth", Intent::kSensorStream};
inline constexpr Topic<msg::Program> kProgramLibrary{"pbi/program/library", Intent::kState};
inline constexpr Topic<msg::ProgramCommand> kProgramCommand{"pbi/program/command", Intent::kCommand};
inline constexpr Topic<msg::Interpretation> kInterpretation{"pbi/interpretation", Intent::kEvent};
inline constexpr Topic<msg::Suggestion> kSuggestion{"pbi/intention/suggestion", Intent::kEvent};
inline constexpr Topic<msg::SuggestionResponse> kSuggestionResponse{"pbi/intention/response", Intent::kCommand};
inline constexpr Topic<msg::IntentionTrellis> kTrellis{"pbi/intention/trellis", Intent::kSensorStream};
}  // namespace topics

// Calls f(topic) for every topic above, e.g. to build the `pbi topic` table.
template <class F>
void for_each_topic(F&& f)
{
    using namespace topics;
    f(kGlove), f(kAudio), f(kGesture), f(kSpeech), f(kTaskRequest), f(kTaskStatus);
    f(kPrimitiveCommand), f(kPrimitiveStatus), f(kRobotState), f(kRobotCapabilities);
    f(kRobotMap), f(kRobotPath), f(kSimObstacle), f(kSimTruth), f(kProgramLibrary), f(kProgramCommand);
    f(kInterpretation), f(kSuggestion), f(kSuggestionResponse), f(kTrellis);
}

}  // namespace pbi::bus
