// The Robot interface: what playback, the REPL and the studio know of a robot.
// SI units and REP-103 axes: x forward, y left, yaw counter-clockwise, in radians.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace spbd::robot {

struct Pose2D {
  double x = 0;
  double y = 0;
  double yaw = 0;  // radians, counter-clockwise from the x axis
};

struct Point2D {
  double x = 0;
  double y = 0;
};

struct Velocity {
  double linear = 0;   // m/s, forward positive
  double angular = 0;  // rad/s, counter-clockwise positive
};

// One sweep of a range sensor (a laser, or one sonar transducer's cone).
struct RangeScan {
  std::string sensor;         // the sensor's name ("laser", "sonar:3")
  Pose2D mount;               // the sensor's pose on the robot
  double angle_min = 0;       // bearing of the first sample, radians, in the sensor frame
  double angle_increment = 0; // between samples (0 for a single sample)
  double range_min = 0;       // metres
  double range_max = 0;
  std::vector<float> ranges;  // metres; range_max where nothing was hit
};

// A fiducial seen by a fiducial finder (Stage's "fiducial" model).
struct FiducialDetection {
  int id = 0;            // the fiducial_return of what was seen; 0 when too far to read it
  double range = 0;      // metres from the robot's centre
  double bearing = 0;    // radians, counter-clockwise from the robot's heading
};

struct Bumpers {
  bool front = false, back = false, left = false, right = false;
  bool any() const { return front || back || left || right; }
};

// What the robot senses at one instant.
struct SensorFrame {
  double time = 0;                  // robot time, seconds
  Pose2D odometry;                  // dead reckoning, with the backend's error model
  std::optional<Pose2D> true_pose;  // when the backend knows it (simulator, overhead camera)
  Velocity velocity;                // as measured
  std::vector<RangeScan> scans;
  std::vector<FiducialDetection> fiducials;
  Bumpers bumpers;
  bool stalled = false;             // the last step ended in a collision
  // Why this frame is not to be trusted ("sensor data stale: no odom for 0.5 s", the ROS
  // master gone); "": it is. Playback ends with it as an error, and stops the robot.
  std::string fault;
};

struct MotionLimits {
  double max_linear = 0.5;        // m/s
  double max_angular = 1.75;      // rad/s
  double max_linear_accel = 1.0;  // m/s^2
  double max_angular_accel = 3.5; // rad/s^2
};

struct SensorDescription {
  enum class Kind { Laser, Sonar, Fiducial, Bumper };
  Kind kind = Kind::Laser;
  std::string name;
  Pose2D mount;
  double range_min = 0, range_max = 0;  // metres
  double fov = 0;                       // radians
  int samples = 0;
  double id_range_max = 0;  // fiducial finders: beyond this an id reads 0 (Stage's range_max_id); 0: range_max
  // Rangers: the error of each reading, as Stage 4's `noise [range_const range_prop
  // angular]` (world/README.md says how the simulator draws it); all 0: exact readings.
  struct RangeNoise {
    double constant = 0;      // m^2: the variance of a Gaussian added to the range
    double proportional = 0;  // the range times this, times a uniform draw in [-1, 1), added
    double angular = 0;       // radians: a beam's bearing moves by half of this times the beam spacing, times [-1, 1)
    bool any() const { return constant != 0 || proportional != 0 || angular != 0; }
  } noise = {};
};

// A ranger's scan laid out as its description says (its name, mount and range bounds;
// its beams spread evenly over its field of view, a single one straight ahead), its
// ranges left to the caller (the simulator, a ROS robot); the number of beams.
inline int lay_out_scan(const SensorDescription& s, RangeScan& out) {
  out.sensor = s.name;
  out.mount = s.mount;
  out.range_min = s.range_min;
  out.range_max = s.range_max;
  int n = s.samples > 1 ? s.samples : 1;
  out.angle_min = n > 1 ? -s.fov / 2 : 0;
  out.angle_increment = n > 1 ? s.fov / (n - 1) : 0;
  return n;
}

// The velocities of the paper's motor states (forward, backward, turning either way;
// neutral is still): what playback commands and what a drive script drives at.
struct MotorSpeeds {
  double forward = 0.3;   // m/s
  double backward = 0.2;  // m/s, going back
  double turn = 0.5;      // rad/s, either way
};

struct RobotDescription {
  std::string name;
  std::vector<Point2D> footprint;  // polygon in the robot frame, counter-clockwise
  double radius = 0;               // of the smallest circle about the origin holding the footprint
  MotionLimits limits;
  // The robot's own motor-state speeds (a worldfile's `motor_speeds`); none: the
  // defaults of whoever plays a task back.
  std::optional<MotorSpeeds> motor_speeds;
  std::vector<SensorDescription> sensors;
};

class Robot {
 public:
  virtual ~Robot() = default;
  virtual const RobotDescription& description() const = 0;
  // The latest sensor frame.
  virtual SensorFrame sense() = 0;
  // The same, into `frame`, whose storage a backend may reuse: a loop that senses every
  // step keeps one frame instead of allocating its scans afresh (the simulator does).
  virtual void sense_into(SensorFrame& frame) { frame = sense(); }
  // Commands a velocity; the backend holds it within the robot's limits until the next call.
  virtual void act(Velocity command) = 0;
  // Lets `seconds` of robot time pass: the simulator steps its world, a real robot sleeps.
  virtual void wait(double seconds) = 0;
  // Commands zero velocity. Every way playback ends calls this.
  virtual void stop() { act({0, 0}); }
};

}  // namespace spbd::robot
