// A SampleLog filled by a reader the test can ask about its matches. ServiceRig::log hides
// its reader; on an event topic (pbi/primitive/status, pbi/speech: a late reader misses what
// was written before it matched) a test proves the match before it makes the service write:
//   ReaderLog<msg::PrimitiveStatus> statuses{rig.bus(), bus::topics::kPrimitiveStatus};
//   ASSERT_TRUE(statuses.reader.wait_for_matched(1, 20s));
//   primitive_end(statuses.log, "g1", 40s);
// Its disposals log has what a writer disposed (a deleted program on pbi/program/library).
// Lifetime: the participant is borrowed and must outlive the ReaderLog.
#pragma once

#include "bus/bus.hpp"
#include "sample_log.hpp"

namespace pbi::testing {

template <class T>
struct ReaderLog {
    ReaderLog(bus::Participant& participant, const bus::Topic<T>& topic)
        : reader(participant.subscriber(topic, [this](const T& s, const bus::SampleInfo& i) {
              if (i.valid_data) {
                  log.add(s);
              } else {
                  disposals.add(s);
              }
          }))
    {
    }
    ReaderLog(const ReaderLog&) = delete;
    ReaderLog& operator=(const ReaderLog&) = delete;

    SampleLog<T> log;             // every valid sample
    SampleLog<T> disposals;       // every disposal of an instance (valid_data false)
    bus::Subscriber<T> reader;    // after the log: it goes first
};

}  // namespace pbi::testing
