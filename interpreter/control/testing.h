// For control's tests only: a robot alone in a room, and a loop that drives a simulated
// robot with a controller.
#pragma once

#include <cmath>
#include <functional>
#include <string>

#include "control/test_worlds.h"
#include "spbd/control/controller.h"
#include "spbd/world/simulator.h"

namespace spbd::control::testing {

// A robot alone in a world with `grid` for walls.
inline world::World world_with(world::OccupancyGrid grid, Pose2D start) {
  world::World w;
  w.grid = std::move(grid);
  world::RobotSpec r;
  r.description = world::pioneer3dx("robot");
  r.start = start;
  r.odometry_error = {0, 0, 0};
  w.robots.push_back(std::move(r));
  return w;
}

struct Run {
  Status status = Status::Running;
  std::string reason;
  double seconds = 0;     // of robot time
  Pose2D pose;            // where the robot is when the command ends, at rest
  bool within_limits = true;
  bool stopped_at_end = false;  // the last command was zero
  bool collided = false;        // some step ended in a collision (frame.stalled)
};

// Drives robot 0 with `controller` every world step until the command ends or
// `max_seconds` of robot time pass, then lets the robot come to rest.
inline Run drive(world::Simulator& sim, Controller& controller, double max_seconds,
                 const std::function<void(const TickResult&)>& each_tick = {}) {
  robot::Robot& robot = sim.robot(0);
  const robot::MotionLimits& limits = robot.description().limits;
  Run run;
  double begin = sim.time();
  controller.start(robot.sense());
  while (sim.time() - begin < max_seconds) {
    robot::SensorFrame frame = robot.sense();
    run.collided = run.collided || frame.stalled;
    TickResult t = controller.tick(frame);
    if (each_tick) each_tick(t);
    run.within_limits = run.within_limits && std::abs(t.velocity.linear) <= limits.max_linear &&
                        std::abs(t.velocity.angular) <= limits.max_angular;
    robot.act(t.velocity);
    if (t.status != Status::Running) {
      run.status = t.status, run.reason = t.reason;
      run.stopped_at_end = t.velocity.linear == 0 && t.velocity.angular == 0;
      break;
    }
    robot.wait(sim.world().step);
  }
  run.seconds = sim.time() - begin;
  robot.stop();     // when the time ran out first
  robot.wait(2.0);  // the backend decelerates within its limits
  run.pose = sim.true_pose(0);
  return run;
}

}  // namespace spbd::control::testing
