#include "hand/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hand/vocabulary.hpp"

namespace pbi::hand {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Fingers: MCP, PIP, DIP of index, middle, ring, pinkie.
constexpr int kFingerMcp[4] = {kIndexMcp, kMiddleMcp, kRingMcp, kPinkieMcp};

void set_finger(Angles& a, int finger, double mcp, double pip, double dip)
{
    a[kFingerMcp[finger]] = mcp;
    a[kFingerMcp[finger] + 1] = pip;
    a[kFingerMcp[finger] + 2] = dip;
}

void set_thumb(Angles& a, double roll, double mcp, double ip, double abduction)
{
    a[kThumbRoll] = roll;
    a[kThumbMcp] = mcp;
    a[kThumbIp] = ip;
    a[kThumbAbduction] = abduction;
}

void set_abductions(Angles& a, double mi, double rm, double pr)
{
    a[kMiddleIndexAbduction] = mi;
    a[kRingMiddleAbduction] = rm;
    a[kPinkieRingAbduction] = pr;
}

double min_jerk(double s)
{
    s = std::clamp(s, 0.0, 1.0);
    return s * s * s * (10 - 15 * s + 6 * s * s);
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s)
{
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.translation() = (1 - s) * a.translation() + s * b.translation();
    const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
    out.linear() = qa.slerp(s, qb).toRotationMatrix();
    return out;
}

Angles clamp_to_range(Angles a)
{
    for (int j = 0; j < kNumJoints; ++j) {
        const JointRange r = joint_range(j);
        a[j] = std::clamp(a[j], r.min + 0.05, r.max - 0.05);
    }
    return a;
}

bool is_pointing(const std::string& s) { return s == "PTI" || s == "PTL" || s == "PTX"; }

Posture static_posture(const std::string& s)
{
    if (s == "PTI") return Posture::kPti;
    if (s == "PTL") return Posture::kPtl;
    if (s == "PTX") return Posture::kPtx;
    if (s == "GPW") return Posture::kGpw;
    if (s == "GPC") return Posture::kGpc;
    return Posture::kOpn;
}

}  // namespace

Angles textbook_posture(Posture p)
{
    Angles a{};
    switch (p) {
    case Posture::kFlat:
        break;
    case Posture::kRest:
        set_thumb(a, 0.35, 0.30, 0.20, 0.45);
        set_finger(a, 0, 0.30, 0.40, 0.20);
        set_finger(a, 1, 0.35, 0.45, 0.25);
        set_finger(a, 2, 0.40, 0.50, 0.25);
        set_finger(a, 3, 0.45, 0.55, 0.30);
        set_abductions(a, 0.12, 0.08, 0.12);
        a[kPalmArch] = 0.15;
        a[kWristPitch] = 0.15;
        break;
    case Posture::kPti:
        set_thumb(a, 0.90, 0.70, 0.60, 0.20);
        set_finger(a, 0, 0.05, 0.05, 0.05);
        for (int f = 1; f < 4; ++f) set_finger(a, f, 1.45, 1.55, 0.90);
        set_abductions(a, 0.25, 0.05, 0.05);
        a[kPalmArch] = 0.30;
        break;
    case Posture::kPtl:
        set_thumb(a, 0.10, 0.00, 0.00, 0.95);
        set_finger(a, 0, 0.05, 0.05, 0.05);
        for (int f = 1; f < 4; ++f) set_finger(a, f, 1.45, 1.55, 0.90);
        set_abductions(a, 0.25, 0.05, 0.05);
        a[kPalmArch] = 0.15;
        break;
    case Posture::kPtx:
        set_thumb(a, 0.10, 0.00, 0.00, 0.95);
        set_finger(a, 0, 0.05, 0.05, 0.05);
        set_finger(a, 1, 0.05, 0.05, 0.05);
        for (int f = 2; f < 4; ++f) set_finger(a, f, 1.45, 1.55, 0.90);
        set_abductions(a, 0.02, 0.35, 0.05);
        a[kPalmArch] = 0.20;
        break;
    case Posture::kGpw:
        set_thumb(a, 1.00, 0.80, 0.90, 0.30);
        for (int f = 0; f < 4; ++f) set_finger(a, f, 1.50, 1.70, 1.00);
        set_abductions(a, 0.02, 0.02, 0.02);
        a[kPalmArch] = 0.50;
        break;
    case Posture::kGpc:
        set_thumb(a, 1.10, 0.40, 0.30, 0.60);
        set_finger(a, 0, 0.80, 0.90, 0.50);
        set_finger(a, 1, 0.90, 1.00, 0.60);
        set_finger(a, 2, 1.00, 1.10, 0.70);
        set_finger(a, 3, 1.05, 1.15, 0.70);
        set_abductions(a, 0.05, 0.05, 0.08);
        a[kPalmArch] = 0.40;
        break;
    case Posture::kOpn:
        set_thumb(a, 0.15, 0.00, 0.00, 1.10);
        for (int f = 0; f < 4; ++f) set_finger(a, f, -0.05, 0.00, 0.00);
        set_abductions(a, 0.40, 0.35, 0.45);
        a[kWristPitch] = -0.25;
        break;
    case Posture::kWaive:  // open, fingers together, the flapping is on the wrist pitch
        set_thumb(a, 0.30, 0.10, 0.10, 0.30);
        for (int f = 0; f < 4; ++f) set_finger(a, f, 0.05, 0.05, 0.05);
        set_abductions(a, 0.02, 0.02, 0.02);
        break;
    case Posture::kBeckon:  // open and palm up; the fingers curl and open
        set_thumb(a, 0.20, 0.10, 0.10, 0.80);
        for (int f = 0; f < 4; ++f) set_finger(a, f, 0.10, 0.10, 0.05);
        set_abductions(a, 0.10, 0.08, 0.10);
        a[kWristPitch] = -0.30;
        break;
    case Posture::kKnob:  // a loose cupped hand, as on a large knob
        set_thumb(a, 0.80, 0.30, 0.30, 0.70);
        for (int f = 0; f < 4; ++f) set_finger(a, f, 0.60, 0.55, 0.30);
        set_abductions(a, 0.20, 0.15, 0.20);
        a[kPalmArch] = 0.35;
        break;
    case Posture::kCount:
        break;
    }
    return a;
}

UserProfile UserProfile::random(const std::string& id, std::uint64_t seed)
{
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 17);
    std::normal_distribution<double> z(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    UserProfile p;
    p.id = id;
    p.size = std::clamp(1.0 + 0.07 * z(rng), 0.85, 1.15);
    p.speed = 0.8 + 0.45 * u(rng);
    p.amplitude = 0.85 + 0.3 * u(rng);
    p.tremor = 0.003 + 0.006 * u(rng);
    p.tremor_hz = 8.0 + 3.0 * u(rng);
    p.style_spread = 0.06;
    p.style.resize(static_cast<size_t>(Posture::kCount));
    for (Angles& s : p.style) {
        for (double& v : s) v = p.style_spread * z(rng);
    }
    for (int j = 0; j < kNumJoints; ++j) {
        p.gain[j] = std::clamp(1.0 + 0.08 * z(rng), 0.8, 1.25);
        p.offset[j] = 0.15 * z(rng);
    }
    p.sensor_noise = 0.004 + 0.004 * u(rng);
    p.position = Eigen::Vector2d(0.5 * z(rng), -1.0 + 0.3 * z(rng));
    p.facing = 0.2 * z(rng);
    p.shoulder_height = 1.35 + 0.2 * u(rng);
    return p;
}

// ---------------------------------------------------------------- Performer

Performer::Performer(const UserProfile& user, Side side, std::uint64_t seed) : user_(&user), side_(side), rng_(seed)
{
    std::uniform_real_distribution<double> ph(0, 2 * kPi);
    for (double& p : tremor_phase_) p = ph(rng_);
    clean_ = posture(Posture::kRest);
    pose_ = home_pose();
}

Eigen::Vector3d Performer::shoulder() const
{
    const double lateral = side_ == Side::kRight ? -0.18 : 0.18;  // y is left in the person's frame
    const Eigen::Rotation2Dd r(user_->facing);
    const Eigen::Vector2d off = r * Eigen::Vector2d(0.0, lateral);
    return Eigen::Vector3d(user_->position.x() + off.x(), user_->position.y() + off.y(), user_->shoulder_height);
}

Eigen::Isometry3d Performer::home_pose() const
{
    const Eigen::Matrix3d facing = Eigen::AngleAxisd(user_->facing, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = shoulder() + facing * Eigen::Vector3d(0.35, 0.0, -0.35);
    // Palm down, fingers forward: a right palm frame has z up, a left one z down.
    p.linear() = side_ == Side::kRight ? facing : Eigen::Matrix3d(facing * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
    return p;
}

double Performer::jitter(double spread)
{
    std::uniform_real_distribution<double> u(1 - spread, 1 + spread);
    return u(rng_);
}

Angles Performer::posture(Posture p)
{
    std::normal_distribution<double> z(0.0, user_->variation);
    Angles a = textbook_posture(p);
    const auto& style = user_->style;
    for (int j = 0; j < kNumJoints; ++j) {
        a[j] += (style.size() > static_cast<size_t>(p) ? style[static_cast<size_t>(p)][j] : 0.0) + z(rng_);
    }
    if (p == Posture::kFlat) {
        return Angles{};
    }
    return clamp_to_range(a);
}

void Performer::emit(const Angles& clean, const Eigen::Isometry3d& pose)
{
    TrueFrame f;
    const double t = static_cast<double>(t_) / kRateHz;
    for (int j = 0; j < kNumJoints; ++j) {
        f.angles[j] = clean[j] + user_->tremor * std::sin(2 * kPi * user_->tremor_hz * t + tremor_phase_[j]);
    }
    f.palm = pose;
    f.palm.translation() += Eigen::Vector3d(0.0006, 0.0006, 0.0006) * std::sin(2 * kPi * user_->tremor_hz * t + tremor_phase_[0]);
    frames_.push_back(f);
    ++t_;
}

void Performer::move(const Angles& to, const Eigen::Isometry3d& pose, double seconds)
{
    const int n = std::max(1, static_cast<int>(std::lround(seconds * kRateHz)));
    const Angles from = clean_;
    const Eigen::Isometry3d from_pose = pose_;
    for (int i = 1; i <= n; ++i) {
        const double s = min_jerk(static_cast<double>(i) / n);
        Angles a;
        for (int j = 0; j < kNumJoints; ++j) a[j] = (1 - s) * from[j] + s * to[j];
        emit(a, interpolate(from_pose, pose, s));
    }
    clean_ = to;
    pose_ = pose;
}

void Performer::stay(double seconds)
{
    const int n = static_cast<int>(std::lround(seconds * kRateHz));
    for (int i = 0; i < n; ++i) emit(clean_, pose_);
}

void Performer::add_truth(const std::string& symbol, int start, std::optional<Eigen::Vector3d> target)
{
    truth_.push_back(TruthWord{symbol, start, static_cast<int>(frames_.size()) - 1, target});
}

void Performer::hold(double seconds)
{
    stay(seconds);
    if (!truth_.empty()) truth_.back().end = static_cast<int>(frames_.size()) - 1;
}

void Performer::perform(const GestureRequest& r)
{
    const GestureDef* g = find_gesture(r.symbol);
    if (g == nullptr || g->cls == GestureClass::kGarbage) {
        throw std::invalid_argument("Performer::perform: '" + r.symbol + "' is not a gesture of the vocabulary");
    }
    const double sp = user_->speed;
    if (g->cls == GestureClass::kWaive || g->cls == GestureClass::kTurn) {
        cycles(r.symbol, r);
        return;
    }
    const int start = static_cast<int>(frames_.size());
    const Angles target_posture = posture(static_posture(r.symbol));
    Eigen::Isometry3d pose = home_pose();
    std::optional<Eigen::Vector3d> target;
    if (is_pointing(r.symbol)) {
        const Eigen::Vector2d t2 = r.target.value_or(
            user_->position + Eigen::Rotation2Dd(user_->facing) * Eigen::Vector2d(2.0, 0.0));
        target = Eigen::Vector3d(t2.x(), t2.y(), 0.0);
        const Eigen::Vector3d sh = shoulder();
        const Eigen::Vector3d wrist = sh + 0.55 * (*target - sh).normalized();
        const Ray palm_ray = index_ray_in_palm(target_posture, side_, HandGeometry{}.scaled(user_->size));
        std::normal_distribution<double> roll(0.0, 0.15);
        pose = aim_palm(palm_ray, side_, wrist, *target, roll(rng_));
    } else {
        pose.translation() += Eigen::Vector3d(0, 0, 0.1);
    }
    move(target_posture, pose, 0.42 / sp * jitter());
    std::uniform_real_distribution<double> natural(0.35, 0.9);
    stay((r.hold >= 0 ? r.hold : natural(rng_) / sp));
    add_truth(r.symbol, start, target);
    if (r.symbol == "OPN") {
        std::uniform_real_distribution<double> pause(0.0, 0.15);
        stay(pause(rng_));
        truth_.back().end = static_cast<int>(frames_.size()) - 1;
    }
}

void Performer::cycles(const std::string& symbol, const GestureRequest& r)
{
    const double sp = user_->speed;
    const double amp = user_->amplitude;
    const int n = std::max(1, r.cycles);
    const Eigen::Matrix3d facing = Eigen::AngleAxisd(user_->facing, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d base = home_pose();
    base.translation() += Eigen::Vector3d(0, 0, 0.15);
    if (symbol == "WVF" || symbol == "WVB") {
        const bool forward = symbol == "WVF";
        Angles open = posture(forward ? Posture::kWaive : Posture::kBeckon);
        const double a = (forward ? 0.55 : 1.0) * amp * jitter(0.1);
        const Eigen::Vector3d ahead = facing * Eigen::Vector3d(forward ? 0.05 : -0.03, 0, 0) * amp;
        // First: where the stroke starts.
        Angles back = open, out = open;
        if (forward) {
            back[kWristPitch] = open[kWristPitch] - a;
            out[kWristPitch] = open[kWristPitch] + a;
        } else {
            for (int f = 0; f < 4; ++f) {
                out[kFingerMcp[f]] = open[kFingerMcp[f]] + a;
                out[kFingerMcp[f] + 1] = open[kFingerMcp[f] + 1] + 1.1 * a;
                out[kFingerMcp[f] + 2] = open[kFingerMcp[f] + 2] + 0.5 * a;
            }
        }
        Eigen::Isometry3d p_back = base, p_out = base;
        p_out.translation() += ahead;
        int start = static_cast<int>(frames_.size());
        move(back, p_back, 0.35 / sp * jitter());
        for (int c = 0; c < n; ++c) {
            if (c > 0) start = static_cast<int>(frames_.size());
            const double stroke = 0.26 / sp * jitter(0.1);
            move(out, p_out, stroke);
            move(back, p_back, stroke * jitter(0.1));
            add_truth(symbol, start);
        }
        std::uniform_real_distribution<double> pause(0.0, 0.12);
        hold(pause(rng_));
        return;
    }
    // Turning: the wrist draws a circle, pitch = A cos(phi), yaw = A sin(phi); clockwise
    // (TNO) runs phi downwards.
    const Angles knob = posture(Posture::kKnob);
    const double a = 0.35 * amp * jitter(0.1);
    const double dir = symbol == "TNO" ? -1.0 : 1.0;
    auto at = [&](double phi) {
        Angles x = knob;
        x[kWristPitch] = knob[kWristPitch] + a * std::cos(phi);
        x[kWristYaw] = knob[kWristYaw] + a * std::sin(phi);
        return x;
    };
    int start = static_cast<int>(frames_.size());
    move(at(0), base, 0.35 / sp * jitter());
    for (int c = 0; c < n; ++c) {
        if (c > 0) start = static_cast<int>(frames_.size());
        const double half = 0.36 / sp * jitter(0.1);
        for (int h = 0; h < 2; ++h) {
            const int frames = std::max(2, static_cast<int>(std::lround(half * kRateHz)));
            for (int i = 1; i <= frames; ++i) {
                const double phi = dir * kPi * (h + static_cast<double>(i) / frames);
                clean_ = at(phi);
                emit(clean_, pose_);
            }
        }
        add_truth(symbol, start);
    }
}

void Performer::garbage(double seconds)
{
    const int start = static_cast<int>(frames_.size());
    const int until = start + static_cast<int>(std::lround(seconds * kRateHz));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> z(0.0, 1.0);
    const Angles rest = textbook_posture(Posture::kRest);
    while (static_cast<int>(frames_.size()) < until) {
        // A random posture, somewhere between the rest posture and anywhere comfortable.
        Angles a{};
        const double w = u(rng_);
        for (int j = 0; j < kNumJoints; ++j) {
            double lo = 0.0, hi = 1.3;
            if (j == kWristPitch) lo = -0.6, hi = 0.6;
            if (j == kWristYaw) lo = -0.3, hi = 0.3;
            if (j == kThumbAbduction || j == kMiddleIndexAbduction || j == kRingMiddleAbduction ||
                j == kPinkieRingAbduction)
                lo = 0.0, hi = 0.45;
            a[j] = (1 - w) * rest[j] + w * (lo + (hi - lo) * u(rng_));
        }
        // Fingers move together more often than not.
        const double common = 0.6 * u(rng_);
        for (int f = 0; f < 4; ++f) {
            a[kFingerMcp[f]] = 0.6 * a[kFingerMcp[f]] + common;
            a[kFingerMcp[f] + 1] = 0.6 * a[kFingerMcp[f] + 1] + common;
        }
        Eigen::Isometry3d p = home_pose();
        p.translation() += Eigen::Vector3d(0.12 * z(rng_), 0.12 * z(rng_), 0.08 * z(rng_));
        p.linear() = p.linear() * Eigen::AngleAxisd(0.3 * z(rng_), Eigen::Vector3d(z(rng_), z(rng_), z(rng_)).normalized())
                                      .toRotationMatrix();
        move(clamp_to_range(a), p, (0.3 + 0.6 * u(rng_)) / user_->speed);
        if (u(rng_) < 0.15) stay(0.12 * u(rng_));
    }
    add_truth(std::string(kGarbage), start);
}

void Performer::rest(double seconds)
{
    const int start = static_cast<int>(frames_.size());
    const double relax = std::min(seconds, 0.45 / user_->speed);
    move(posture(Posture::kRest), home_pose(), relax);
    stay(seconds - relax);
    add_truth(std::string(kGarbage), start);
}

std::vector<std::string> Performer::labels() const
{
    std::vector<std::string> out;
    for (const TruthWord& w : truth_) {
        if (w.symbol == kGarbage && !out.empty() && out.back() == kGarbage) continue;
        out.push_back(w.symbol);
    }
    return out;
}

// ---------------------------------------------------------------- GloveSimulator

GloveSimulator::GloveSimulator(const UserProfile& user, Side, const TransmitterMount& true_mount,
                               const TransmitterMount& configured_mount, std::uint64_t seed)
    : user_(&user), true_mount_(true_mount), configured_mount_(configured_mount), rng_(seed)
{
    // The flat-hand calibration: two seconds on the table, flat up to flat_error.
    std::normal_distribution<double> z(0.0, 1.0);
    Angles flat{};
    for (double& v : flat) v = user.flat_error * z(rng_);
    std::vector<Angles> readings;
    for (int i = 0; i < 120; ++i) readings.push_back(raw(flat));
    (void)calibrate_flat(readings, calibration_, 1.0);
}

Angles GloveSimulator::raw(const Angles& angles)
{
    std::normal_distribution<double> z(0.0, user_->sensor_noise);
    Angles r;
    for (int j = 0; j < kNumJoints; ++j) r[j] = user_->gain[j] * angles[j] + user_->offset[j] + z(rng_);
    return r;
}

GloveSimulator::Reading GloveSimulator::measure(const TrueFrame& frame)
{
    Reading out;
    out.angles = calibration_.apply(raw(frame.angles));
    std::normal_distribution<double> zp(0.0, user_->tracker_position_noise), za(0.0, user_->tracker_angle_noise);
    Eigen::Isometry3d in_tx = true_mount_.to_transmitter(frame.palm);
    in_tx.translation() += Eigen::Vector3d(zp(rng_), zp(rng_), zp(rng_));
    in_tx.linear() = in_tx.linear() * (Eigen::AngleAxisd(za(rng_), Eigen::Vector3d::UnitX()) *
                                       Eigen::AngleAxisd(za(rng_), Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(za(rng_), Eigen::Vector3d::UnitZ()))
                                          .toRotationMatrix();
    out.wrist = configured_mount_.to_world(in_tx);
    return out;
}

// ---------------------------------------------------------------- sentences

namespace {

TransmitterMount nominal_mount()
{
    TransmitterMount m;
    m.position = Eigen::Vector3d(-0.5, -1.5, 0.9);
    return m;
}

SimulatedSentence finish(const UserProfile& user, const Performer& perf, std::uint64_t seed)
{
    SimulatedSentence s;
    s.side = perf.side();
    s.truth_frames = perf.frames();
    s.truth = perf.truth();
    s.labels = perf.labels();
    std::mt19937_64 rng(seed ^ 0x5151);
    std::normal_distribution<double> z(0.0, 0.01);  // the transmitter offset was measured to ~1 cm
    const TransmitterMount configured = nominal_mount();
    TransmitterMount real = configured;
    real.position += Eigen::Vector3d(z(rng), z(rng), z(rng));
    GloveSimulator glove(user, perf.side(), real, configured, seed ^ 0xC0FFEE);
    s.readings.reserve(s.truth_frames.size());
    for (const TrueFrame& f : s.truth_frames) s.readings.push_back(glove.measure(f));
    return s;
}

}  // namespace

SimulatedSentence simulate_sentence(const UserProfile& user, Side side, const SentenceOptions& o, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Performer perf(user, side, rng());
    const std::vector<std::string> symbols = gesture_symbols();
    std::uniform_int_distribution<int> count(o.min_gestures, o.max_gestures);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(symbols.size()) - 1);
    std::uniform_int_distribution<int> reps(1, 4);  // waiving and turning go on for a while
    perf.rest(0.3 + 0.5 * u(rng));
    const int n = count(rng);
    std::string last;
    for (int i = 0; i < n; ++i) {
        if (u(rng) < o.garbage_probability) perf.garbage(0.6 + 1.6 * u(rng));
        GestureRequest r;
        // A static gesture again right after itself would be one long hold: pick another.
        do {
            r.symbol = symbols[static_cast<size_t>(pick(rng))];
        } while (r.symbol == last && find_gesture(r.symbol)->cls != GestureClass::kWaive &&
                 find_gesture(r.symbol)->cls != GestureClass::kTurn);
        last = r.symbol;
        const double dist = o.min_distance + (o.max_distance - o.min_distance) * u(rng);
        const double bearing = user.facing + (u(rng) - 0.5) * 2.0;
        r.target = user.position + dist * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
        r.cycles = reps(rng);
        perf.perform(r);
        if (u(rng) < 0.3) perf.hold(0.1 + 0.3 * u(rng));
    }
    if (u(rng) < o.garbage_probability) perf.garbage(0.6 + 1.2 * u(rng));
    perf.rest(0.4 + 0.4 * u(rng));
    return finish(user, perf, seed);
}

SimulatedSentence simulate_isolated(const UserProfile& user, Side side, const std::string& symbol, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Performer perf(user, side, rng());
    perf.rest(0.4 + 0.4 * u(rng));
    if (symbol == kGarbage) {
        perf.garbage(1.0 + 2.0 * u(rng));
    } else {
        GestureRequest r;
        r.symbol = symbol;
        const double dist = 1.0 + 3.0 * u(rng);
        const double bearing = user.facing + (u(rng) - 0.5) * 2.0;
        r.target = user.position + dist * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
        r.cycles = 2;
        perf.perform(r);
    }
    perf.rest(0.4 + 0.4 * u(rng));
    return finish(user, perf, seed);
}

SimulatedSentence simulate_garbage(const UserProfile& user, Side side, double seconds, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Performer perf(user, side, rng());
    while (static_cast<double>(perf.frames().size()) < seconds * kRateHz) {
        if (u(rng) < 0.25) {
            perf.rest(0.5 + 1.5 * u(rng));
        } else {
            perf.garbage(1.0 + 4.0 * u(rng));
        }
    }
    return finish(user, perf, seed);
}

}  // namespace pbi::hand
