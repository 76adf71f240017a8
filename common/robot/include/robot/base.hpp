// The hardware side of a mobile executor: what a differential-drive base accepts and
// what it senses. The simulated Cye (robot/sim.hpp) implements it; a real robot's
// driver or a ROS 2 bridge would too. Not thread-safe: one executor owns one base.
#pragma once

#include "robot/geometry.hpp"

namespace pbi::robot {

// What the robot itself senses: odometry and motor current, nothing of the world.
struct Sensing {
    Pose odometry;          // dead-reckoned pose in the world frame
    double v = 0;           // m/s forward, from the wheel encoders
    double omega = 0;       // rad/s, from the wheel encoders
    bool bumper = false;    // a motor-current spike: the robot is pushing against something
    bool vacuum_on = false;
    double battery = 1.0;   // 0..1
};

class Base {
public:
    virtual ~Base() = default;
    // The velocity wanted in the robot frame; the base applies its own speed and
    // acceleration limits.
    virtual void command(double v, double omega) = 0;
    // Zero velocity at once (motors braked), overriding the acceleration limits.
    virtual void brake() = 0;
    virtual void set_vacuum(bool on) = 0;
    virtual Sensing sense() const = 0;
    // Docks at the charging station when the robot is at it, resetting odometry to
    // the home pose; false when the station is not under the robot.
    virtual bool dock() = 0;
    // Lets `dt` seconds pass (the simulation steps; a real base has nothing to do).
    virtual void advance(double dt) = 0;
};

}  // namespace pbi::robot
