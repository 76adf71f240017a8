#include "robot/sim.hpp"

#include <algorithm>
#include <cmath>

namespace pbi::robot {

namespace {
double clamp_abs(double v, double limit) { return std::clamp(v, -limit, limit); }
double approach(double from, double to, double step) { return from + std::clamp(to - from, -step, step); }

// One step of a wheel speed toward its command: at the deceleration limit while it slows
// down (or reverses), else at the acceleration limit.
double ramp(double from, double to, double accel, double decel, double dt)
{
    const bool slowing = std::abs(to) < std::abs(from) || to * from < 0;
    return approach(from, to, (slowing ? decel : accel) * dt);
}

// Pose after driving an arc of length ds with heading change dth.
Pose integrate(const Pose& p, double ds, double dth)
{
    const double mid = p.theta + dth / 2;
    return {p.x + ds * std::cos(mid), p.y + ds * std::sin(mid), wrap_angle(p.theta + dth)};
}
}  // namespace

SimulatedRobot::SimulatedRobot(World world, SimParams params)
    : world_(std::move(world)), params_(params), rng_(params.odometry.seed), pose_(params.start), odom_(params.start),
      pellet_taken_(world_.pellets.size(), false)
{
    current_ = params_.motor.idle_current;
}

SimulatedRobot::~SimulatedRobot()
{
    brake();
}

void SimulatedRobot::command(double v, double omega)
{
    const auto& d = params_.drive;
    v_cmd_ = std::isfinite(v) ? clamp_abs(v, d.max_speed) : 0.0;
    w_cmd_ = std::isfinite(omega) ? clamp_abs(omega, d.max_angular_speed) : 0.0;
}

void SimulatedRobot::brake()
{
    v_cmd_ = w_cmd_ = 0;  // advance() ramps the wheels down
}

void SimulatedRobot::set_vacuum(bool on)
{
    vacuum_ = on;
}

Sensing SimulatedRobot::sense() const
{
    return {odom_, v_meas_, w_meas_, current_ > params_.motor.bump_threshold, vacuum_, battery_};
}

bool SimulatedRobot::dock()
{
    if (distance(pose_.position(), {0, 0}) > params_.dock_capture_radius) {
        return false;
    }
    // The station's guides hold the robot where it docks.
    v_cmd_ = w_cmd_ = v_ = w_ = v_meas_ = w_meas_ = 0;
    pose_ = odom_ = Pose{0, 0, 0};
    docked_ = true;
    return true;
}

std::size_t SimulatedRobot::pellets_left() const
{
    return pellet_taken_.size() - collected_;
}

void SimulatedRobot::advance(double dt)
{
    if (!(dt > 0)) {
        return;
    }
    const auto& d = params_.drive;
    v_ = ramp(v_, v_cmd_, d.max_acceleration, d.max_deceleration, dt);
    w_ = ramp(w_, w_cmd_, d.max_angular_acceleration, d.max_angular_deceleration, dt);
    if (v_ != 0 || w_ != 0) {
        docked_ = false;
    }
    // Wheel speeds the motors try to turn.
    const double half = d.wheel_base / 2;
    double vl = v_ - w_ * half, vr = v_ + w_ * half;
    const Pose next = integrate(pose_, v_ * dt, w_ * dt);
    // Probe at the commanded speed too: a robot held against a wall by its motors stays
    // stalled there instead of creeping on at the ramp's first small step.
    const double probe = std::copysign(std::max(std::abs(v_), std::abs(v_cmd_)), v_) * dt;
    blocked_ = std::abs(v_) > 1e-9 && (world_.collides(next.position(), d.radius) ||
                                       world_.collides(integrate(pose_, probe, w_ * dt).position(), d.radius));
    if (blocked_) {
        // The disc can still spin in place; the translation is blocked and the
        // wheels stall in the common mode.
        pose_.theta = wrap_angle(pose_.theta + w_ * dt);
        const double spin = w_ * half;
        vl = -spin;
        vr = spin;
    } else {
        pose_ = next;
    }
    // Motor current: idle, speed, and the stall spike of a bump.
    const auto& m = params_.motor;
    current_ = m.idle_current + m.current_per_speed * std::max(std::abs(vl), std::abs(vr)) +
               (blocked_ ? m.stall_current : 0.0);
    // Encoders: what the wheels actually turned, with scale error and noise.
    const auto& o = params_.odometry;
    std::normal_distribution<double> n01(0.0, 1.0);
    auto measure = [&](double dist, double scale) {
        const double noise = o.noise > 0 ? o.noise * std::sqrt(std::abs(dist)) * n01(rng_) : 0.0;
        return dist * (1 + scale) + noise;
    };
    const double dl = measure(vl * dt, o.scale_error_left), dr = measure(vr * dt, o.scale_error_right);
    const double ds = (dl + dr) / 2, dth = (dr - dl) / d.wheel_base;
    odom_ = integrate(odom_, ds, dth);
    v_meas_ = ds / dt;
    w_meas_ = dth / dt;
    if (blocked_) {
        v_ = 0;  // the body does not move on; the motors keep pushing until told otherwise
    }
    battery_ = docked_ ? std::min(1.0, battery_ + params_.battery_charge * dt)
                       : std::max(0.0, battery_ - params_.battery_drain * dt * (std::abs(v_) + std::abs(w_) > 0 ? 1 : 0.1));
    sweep(pose_);
}

void SimulatedRobot::sweep(const Pose& p)
{
    const auto& d = params_.drive;
    const double hx = d.nozzle_depth / 2, hy = d.nozzle_width / 2;
    auto under = [&](Vec2 q) {
        const Vec2 l = p.inverse_transform(q);
        return std::abs(l.x) <= hx && std::abs(l.y) <= hy;
    };
    if (vacuum_) {
        for (std::size_t i = 0; i < world_.pellets.size(); ++i) {
            if (!pellet_taken_[i] && under(world_.pellets[i])) {
                pellet_taken_[i] = true;
                ++collected_;
            }
        }
    }
    if (cov_res_ > 0) {
        const double reach = std::hypot(hx, hy);
        const int i0 = static_cast<int>(std::floor((p.x - reach - world_.room.min.x) / cov_res_));
        const int i1 = static_cast<int>(std::floor((p.x + reach - world_.room.min.x) / cov_res_));
        const int j0 = static_cast<int>(std::floor((p.y - reach - world_.room.min.y) / cov_res_));
        const int j1 = static_cast<int>(std::floor((p.y + reach - world_.room.min.y) / cov_res_));
        for (int j = std::max(0, j0); j <= std::min(cov_h_ - 1, j1); ++j) {
            for (int i = std::max(0, i0); i <= std::min(cov_w_ - 1, i1); ++i) {
                const Vec2 c{world_.room.min.x + (i + 0.5) * cov_res_, world_.room.min.y + (j + 0.5) * cov_res_};
                if (under(c)) {
                    cov_[static_cast<std::size_t>(j) * cov_w_ + i] = 1;
                }
            }
        }
    }
}

void SimulatedRobot::track_coverage(double resolution)
{
    cov_res_ = resolution;
    cov_w_ = static_cast<int>(std::ceil((world_.room.max.x - world_.room.min.x) / resolution));
    cov_h_ = static_cast<int>(std::ceil((world_.room.max.y - world_.room.min.y) / resolution));
    cov_.assign(static_cast<std::size_t>(cov_w_) * cov_h_, 0);
}

bool SimulatedRobot::swept(Vec2 p) const
{
    if (cov_res_ <= 0) {
        return false;
    }
    const int i = static_cast<int>(std::floor((p.x - world_.room.min.x) / cov_res_));
    const int j = static_cast<int>(std::floor((p.y - world_.room.min.y) / cov_res_));
    if (i < 0 || j < 0 || i >= cov_w_ || j >= cov_h_) {
        return false;
    }
    return cov_[static_cast<std::size_t>(j) * cov_w_ + i] != 0;
}

}  // namespace pbi::robot
