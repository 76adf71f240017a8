// What thesis scenario 1 (Figure 25, deploy/scenarios/scenario1.yaml) must leave behind,
// for every test that runs it (here under one `pbi up`, in tests/e2e/multihost across
// hosts): the stored program (two Gotos at the pointed targets), the arbiter's decisions
// (the program preempted by the waive's Move, resumed and completed; the accepted
// suggestion's task completed), a bump into the box and the robot's final pose near the
// second point: its true pose (pbi/sim/truth) and the one it believes (RobotState).
#pragma once

#include <cmath>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bus/bus.hpp"
#include "e2e_run.hpp"
#include "store/library.hpp"

namespace pbi::testing::scenario1 {

constexpr double kP1x = 1.5, kP1y = -0.5, kP2x = 3.2, kP2y = 0.2;  // deploy/scenarios/scenario1.yaml

// Records the arbiter's decisions, the robot's state and its ground truth on a participant.
class Observer {
public:
    explicit Observer(bus::Participant& participant)
        : truth_(participant), status_(participant.subscriber(bus::topics::kTaskStatus,
                                         [this](const msg::ArbitrationStatus& s, const bus::SampleInfo& i) {
                                             std::lock_guard lock(m_);
                                             if (i.valid_data && (decisions_.empty() ||
                                                                  decisions_.back().last_outcome() != s.last_outcome() ||
                                                                  decisions_.back().last_request_id() != s.last_request_id())) {
                                                 decisions_.push_back(s);
                                             }
                                         })),
          states_(participant.subscriber(bus::topics::kRobotState, [this](const msg::RobotState& s, const bus::SampleInfo& i) {
              std::lock_guard lock(m_);
              if (!i.valid_data) return;
              last_ = s;
              seen_ = true;
              bumps_ += s.bumper() && !touching_;
              touching_ = s.bumper();
          }))
    {
    }

    bool robot_seen() const
    {
        std::lock_guard lock(m_);
        return seen_;
    }

    // The checks; call after the person is done.
    void expect_scenario1(const std::filesystem::path& library) const
    {
        const auto programs = store::ProgramLibrary::read(library);
        ASSERT_EQ(programs.count("one"), 1u) << "no program 'one' in " << library;
        const msg::Program& one = programs.at("one");
        ASSERT_EQ(one.primitives().size(), 2u);
        const double targets[2][2] = {{kP1x, kP1y}, {kP2x, kP2y}};
        for (int k = 0; k < 2; ++k) {
            const auto& call = one.primitives()[static_cast<std::size_t>(k)];
            EXPECT_EQ(call.primitive(), "Goto");
            ASSERT_FALSE(call.parameters().empty());
            ASSERT_FALSE(call.parameters()[0].points().empty());
            const auto& p = call.parameters()[0].points()[0];
            EXPECT_LT(std::hypot(p.x() - targets[k][0], p.y() - targets[k][1]), 0.25)
                << "Goto " << k << " at " << p.x() << ", " << p.y();
        }

        std::lock_guard lock(m_);
        std::string program_request, trace;
        bool preempted = false, resumed = false, completed = false, suggestion_ran = false;
        for (const auto& d : decisions_) {
            trace += std::to_string(d.last_outcome()) + " " + d.last_request_id() + " " + d.last_reason() + "\n";
            if (!d.running().empty() && d.running()[0].program_name() == "one") program_request = d.running()[0].request_id();
            if (d.last_outcome() == msg::ARBITRATION_PREEMPTION && !d.suspended().empty() &&
                d.suspended()[0].program_name() == "one") {
                preempted = true;
            }
            if (d.last_outcome() == msg::ARBITRATION_COMPLETE &&
                d.last_reason().find("'Suggestion' completed") != std::string::npos) {
                suggestion_ran = true;
            }
            if (!program_request.empty() && d.last_request_id() == program_request) {
                resumed |= d.last_outcome() == msg::ARBITRATION_RESUME;
                completed |= d.last_outcome() == msg::ARBITRATION_COMPLETE && resumed;
            }
        }
        EXPECT_TRUE(preempted) << trace;
        EXPECT_TRUE(resumed) << trace;
        EXPECT_TRUE(completed) << trace;
        EXPECT_TRUE(suggestion_ran) << "the accepted suggestion's task did not complete\n" << trace;
        EXPECT_GE(bumps_, 1) << "the robot never touched the box";
        EXPECT_LT(std::hypot(last_.pose().x() - kP2x, last_.pose().y() - kP2y), 0.35)
            << "the robot believes it ended at " << last_.pose().x() << ", " << last_.pose().y();
        const auto truth = truth_.last(last_.robot_id());
        ASSERT_TRUE(truth) << "no pbi/sim/truth from the simulated robot '" << last_.robot_id() << "'";
        EXPECT_LT(std::hypot(truth->pose().x() - kP2x, truth->pose().y() - kP2y), 0.35)
            << "the robot truly ended at " << truth->pose().x() << ", " << truth->pose().y();
        EXPECT_LT(std::hypot(truth->pose().x() - last_.pose().x(), truth->pose().y() - last_.pose().y()), 0.3)
            << "odometry drifted from the truth by more than 0.3 m";
        EXPECT_FALSE(truth->vacuum_on()) << "scenario 1 never turns the vacuum on";
    }

private:
    mutable std::mutex m_;
    std::vector<msg::ArbitrationStatus> decisions_;
    msg::RobotState last_;
    bool seen_ = false;
    int bumps_ = 0;
    bool touching_ = false;
    e2e::TruthObserver truth_;
    bus::Subscriber<msg::ArbitrationStatus> status_;
    bus::Subscriber<msg::RobotState> states_;
};

}  // namespace pbi::testing::scenario1
