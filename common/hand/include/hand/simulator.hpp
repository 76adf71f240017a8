// Simulated users: people who perform gesture sentences with a data glove and a wrist
// tracker, for training, testing and the demo, since no one here has a glove.
//
// A UserProfile is a person: hand size, how fast and how wide they move, their own way of
// shaping each posture, tremor, and their glove's sensor gains and offsets and noise. A
// Performer makes one hand of that person move at 60 Hz: each gesture of the vocabulary as
// a sequence of smooth (minimum-jerk) movements between key postures, starting from wherever
// the hand is (co-articulation), with holds, pauses, rests and stretches of random
// non-gesture motion. It records the true word boundaries and the true pointing targets.
// A GloveSimulator turns the true motion into what a calibrated glove and a tracker with a
// mis-measured transmitter offset report.
//
// Everything is seeded: the same profile, requests and seed give the same frames.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hand/calibration.hpp"
#include "hand/joints.hpp"
#include "hand/kinematics.hpp"

namespace pbi::hand {

inline constexpr double kRateHz = 60.0;  // CyberGlove and Polhemus rate (thesis 3.5)

// The key postures gestures are made of.
enum class Posture { kRest, kFlat, kPti, kPtl, kPtx, kGpw, kGpc, kOpn, kWaive, kBeckon, kKnob, kCount };

struct UserProfile {
    std::string id = "user";
    double size = 1.0;          // hand size, times the adult default
    double speed = 1.0;         // > 1 is faster: divides every duration
    double amplitude = 1.0;     // of waiving and turning
    double tremor = 0.006;      // rad, physiological tremor amplitude
    double tremor_hz = 9.0;
    double style_spread = 0.0;  // how far this person's postures are from the textbook ones (rad)
    std::vector<Angles> style;  // per Posture: this person's offsets from the textbook posture
    double variation = 0.05;    // rad, per-execution posture variation
    // Glove: raw = gain * angle + offset + noise.
    Angles gain = GloveCalibration::ones();
    Angles offset{};
    double sensor_noise = 0.006;    // rad
    double flat_error = 0.006;      // rad: how flat the "flat" calibration hand really is
    // Tracker noise (Polhemus-like): position m, orientation rad.
    double tracker_position_noise = 0.0008;
    double tracker_angle_noise = 0.0026;
    // Where the person stands and faces, and their shoulder height.
    Eigen::Vector2d position{0.0, -1.0};
    double facing = 0.0;  // rad, the direction they face in the world
    double shoulder_height = 1.45;

    // A person drawn at random from `seed` (anatomy, speed, style, glove errors).
    static UserProfile random(const std::string& id, std::uint64_t seed);
};

// The textbook posture (before a person's style).
Angles textbook_posture(Posture p);

struct TrueFrame {
    Angles angles{};
    Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();  // palm frame in the world
};

struct TruthWord {
    std::string symbol;
    int start = 0;  // first frame
    int end = 0;    // last frame, inclusive
    std::optional<Eigen::Vector3d> target;  // pointing gestures: the true floor target
};

struct GestureRequest {
    std::string symbol;                     // a vocabulary word other than GBG
    std::optional<Eigen::Vector2d> target;  // pointing: where on the floor (default: 2 m ahead)
    double hold = -1;                       // s, static gestures; < 0: the person's natural hold
    int cycles = 1;                         // waiving and turning: repetitions, one word each
};

class Performer {
public:
    // Borrows `user` (must outlive the performer). Starts at rest.
    Performer(const UserProfile& user, Side side, std::uint64_t seed);

    // Appends the frames of a gesture (cycles > 1: that many words). Throws
    // std::invalid_argument for a symbol not in the vocabulary or GBG (a programming error;
    // scripts are validated when parsed).
    void perform(const GestureRequest& request);
    // Random non-gesture motion for `seconds`, one GBG word.
    void garbage(double seconds);
    // The hand relaxes and rests for `seconds` (GBG for the recognizer).
    void rest(double seconds);
    // Keeps the current posture for `seconds` (a pause, part of the previous word).
    void hold(double seconds);

    const std::vector<TrueFrame>& frames() const { return frames_; }
    const std::vector<TruthWord>& truth() const { return truth_; }
    // The label sequence without boundaries, consecutive GBG merged: a training sentence's.
    std::vector<std::string> labels() const;
    Side side() const { return side_; }
    // The shoulder the hand hangs from, and where the hand rests, in the world.
    Eigen::Vector3d shoulder() const;
    Eigen::Isometry3d home_pose() const;

private:
    void move(const Angles& to, const Eigen::Isometry3d& pose, double seconds);
    void stay(double seconds);
    void emit(const Angles& clean, const Eigen::Isometry3d& pose);
    Angles posture(Posture p);
    double jitter(double spread = 0.15);
    void add_truth(const std::string& symbol, int start, std::optional<Eigen::Vector3d> target = {});
    void cycles(const std::string& symbol, const GestureRequest& r);

    const UserProfile* user_;
    const Side side_;
    std::mt19937_64 rng_;
    std::vector<TrueFrame> frames_;
    std::vector<TruthWord> truth_;
    Angles clean_{};                                         // without tremor
    Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();  // without tremor
    Angles tremor_phase_{};
    long t_ = 0;  // frames emitted
};

// What the glove and the tracker report for a true frame: calibrated angles (the flat-hand
// calibration is done at construction) and the wrist pose in the world computed with the
// configured transmitter offset, while the true transmitter sits at `true_mount`.
class GloveSimulator {
public:
    GloveSimulator(const UserProfile& user, Side side, const TransmitterMount& true_mount,
                   const TransmitterMount& configured_mount, std::uint64_t seed);

    struct Reading {
        Angles angles{};
        Eigen::Isometry3d wrist = Eigen::Isometry3d::Identity();
    };
    Reading measure(const TrueFrame& frame);
    const GloveCalibration& calibration() const { return calibration_; }

private:
    Angles raw(const Angles& angles);
    const UserProfile* user_;
    TransmitterMount true_mount_, configured_mount_;
    std::mt19937_64 rng_;
    GloveCalibration calibration_;
};

// A training or test sentence: one hand, a few gestures with garbage and pauses between.
struct SentenceOptions {
    int min_gestures = 2;
    int max_gestures = 7;
    double garbage_probability = 0.35;  // of a garbage stretch before each gesture and at the end
    double min_distance = 1.0;          // m, pointing targets from the person
    double max_distance = 4.0;
};

struct SimulatedSentence {
    Side side = Side::kRight;
    std::vector<TrueFrame> truth_frames;
    std::vector<GloveSimulator::Reading> readings;  // what the glove reports, per frame
    std::vector<TruthWord> truth;
    std::vector<std::string> labels;  // for embedded training (no boundaries)
};

SimulatedSentence simulate_sentence(const UserProfile& user, Side side, const SentenceOptions& options,
                                    std::uint64_t seed);
// One gesture between two rests (an isolated recording; no boundaries either).
SimulatedSentence simulate_isolated(const UserProfile& user, Side side, const std::string& symbol, std::uint64_t seed);
// Only garbage and rests, for `seconds`: what the false-alarm rate is measured on.
SimulatedSentence simulate_garbage(const UserProfile& user, Side side, double seconds, std::uint64_t seed);

}  // namespace pbi::hand
