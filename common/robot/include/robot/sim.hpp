// The simulated Cye (thesis 3.3): a two-wheeled 10" x 16" vacuum robot that senses
// only odometry and motor current. Differential drive with speed, acceleration and
// deceleration limits (brake() commands zero; the wheels come to rest at the deceleration
// limit, not at once); odometry from wheel encoders with per-wheel scale error and noise (dead
// reckoning drifts); an obstacle stops the wheels, and the stall shows as a motor
// current spike, which is the bump sensor; the vacuum collects pellets under its
// nozzle. Deterministic for a given seed. Not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "robot/base.hpp"
#include "robot/world.hpp"

namespace pbi::robot {

struct DriveParams {
    double radius = 0.2;                   // m, the body as a disc (16" wide)
    double wheel_base = 0.33;              // m between the two wheels
    double max_speed = 0.5;                // m/s
    double max_angular_speed = 2.0;        // rad/s
    double max_acceleration = 1.0;         // m/s^2
    double max_angular_acceleration = 6.0; // rad/s^2
    // Slowing down, a Stop included: the wheels ramp to rest, the robot coasting
    // v^2 / (2 max_deceleration). The Cye has DC motors and no brake of its own; its
    // controller's ramp is taken to be the same both ways (no specification to hand).
    double max_deceleration = 1.0;          // m/s^2
    double max_angular_deceleration = 6.0;  // rad/s^2
    double nozzle_width = 0.40;            // m across the robot, centred under it
    double nozzle_depth = 0.06;            // m along the robot
};

struct OdometryParams {
    double scale_error_left = 0.001;   // encoder distance = true * (1 + this)
    double scale_error_right = -0.001;
    double noise = 0.001;              // m per sqrt(m) of wheel travel, Gaussian
    uint64_t seed = 1;
};

struct MotorParams {
    double idle_current = 0.2;         // A
    double current_per_speed = 1.5;    // A per m/s of wheel speed
    double stall_current = 3.0;        // A added while the wheels are blocked
    double bump_threshold = 2.0;       // A; above it the bumper reads true
};

struct SimParams {
    DriveParams drive;
    OdometryParams odometry;
    MotorParams motor;
    Pose start;                        // true and believed pose at start (home: 0 0 0)
    double dock_capture_radius = 0.5;  // m: the station's guides catch the robot within it
    double battery_drain = 1.0 / 7200; // per second while driving
    double battery_charge = 1.0 / 600; // per second while docked
};

class SimulatedRobot : public Base {
public:
    SimulatedRobot(World world, SimParams params);
    ~SimulatedRobot() override;

    void command(double v, double omega) override;
    void brake() override;
    void set_vacuum(bool on) override;
    Sensing sense() const override;
    bool dock() override;
    void advance(double dt) override;

    // Ground truth, for tests and the display of a simulation; never for the executor.
    const Pose& true_pose() const { return pose_; }
    const World& world() const { return world_; }
    World& world() { return world_; }  // a person may place obstacles while it runs
    double collected_mass() const { return collected_ * kPelletMassKg; }  // kg
    std::size_t pellets_left() const;
    double motor_current() const { return current_; }  // A, the larger wheel's
    // Records the cells swept by the nozzle on a grid of `resolution` over the room,
    // from now on (tests measure coverage with it).
    void track_coverage(double resolution);
    bool swept(Vec2 p) const;
    const SimParams& params() const { return params_; }

private:
    World world_;
    const SimParams params_;
    std::mt19937_64 rng_;
    Pose pose_;            // true
    Pose odom_;            // believed
    double v_cmd_ = 0, w_cmd_ = 0;
    double v_ = 0, w_ = 0;          // true velocity
    double v_meas_ = 0, w_meas_ = 0;
    bool vacuum_ = false;
    bool blocked_ = false;
    bool docked_ = false;
    double current_ = 0;
    double battery_ = 1.0;
    std::vector<bool> pellet_taken_;
    std::size_t collected_ = 0;
    double cov_res_ = 0;
    int cov_w_ = 0, cov_h_ = 0;
    std::vector<uint8_t> cov_;
    void sweep(const Pose& p);
};

}  // namespace pbi::robot
