// The simulator: steps a World at a fixed interval, deterministically from one seed.
// Each simulated robot is a robot::Robot (the fake robot of playback's tests).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "spbd/robot/robot.h"
#include "spbd/world/world.h"

namespace spbd::world {

class WorkerPool;

struct CollisionEvent {
  double time = 0;
  std::string robot;
  std::string with;  // "wall", an object's or another robot's name
  Pose2D pose;       // where the robot stopped
};

// Sensing may run on several threads (world.threads, Stage's `threads`): at a step's
// first sense() every robot's ranges are found at once, each robot's by one thread, and
// once a step whose robots sensed is over, the next step's are found in the background
// while the caller goes on; the frames are the same bit for bit whatever the number of
// threads.
class Simulator {
 public:
  Simulator(World world, uint64_t seed);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Advances the world by one step (world().step seconds).
  void step();
  double time() const { return static_cast<double>(steps_) * world_.step; }
  uint64_t steps() const { return steps_; }
  const World& world() const { return world_; }
  // How many threads sense (1: the caller's alone, robot by robot as asked).
  unsigned threads() const;

  size_t robot_count() const;
  robot::Robot& robot(size_t index);
  robot::Robot* find_robot(const std::string& name);
  Pose2D true_pose(size_t robot_index) const;
  // Where each object is now (moving objects move).
  Pose2D object_pose(size_t object_index) const;

  // What robot `index` senses now (the same frame its Robot::sense() gives).
  robot::SensorFrame frame(size_t index) const { return sense(index); }

  // Puts every robot back where the world starts it, standing still and unstalled, as
  // stage_ros's reset_positions does (Stage's SetPose): its odometry goes on from where it
  // was, and the objects stay where they are. The next sense() reads the world anew.
  void put_robots_back();
  // Robot `index` at `pose`, the same way (the caller checks that it fits there).
  void place_robot(size_t index, Pose2D pose);
  // The whole world back as its file starts it: every robot put back as above, every
  // object at its pose with its walk begun anew (its start_after counted from now). The
  // clock goes on, so that no time (a trace's, a recording's) ever goes back.
  void reset_world();

  // Collisions since the start, in order.
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }

 private:
  class SimRobot;
  struct Body;
  struct Move;
  void plan_move(size_t i);
  void move_robot(size_t i);
  void move_object(size_t i);
  void find_blocker(Move& move) const;
  void find_robots_near(size_t robot_index, Move& move) const;
  bool blocked_by_robot(Move& move) const;
  std::string blocker_name(const Move& move) const;
  struct RangerBeams;
  struct Nearby;
  struct Scratch;
  robot::SensorFrame sense(size_t robot_index) const;
  void sense_into(size_t robot_index, robot::SensorFrame& frame) const;
  void see_this_step(size_t robot_index) const;
  bool seen_this_step(size_t robot_index) const;
  void list_unseen() const;
  void see_all() const;
  void see_ahead();
  void settle() const;
  static constexpr size_t kBatch = 16;  // at most, the robots a thread sees at once (see_batch())
  void see_batch(size_t first, size_t end, Scratch* scratch) const;
  void see_from(size_t robot_index) const;
  bool unseen(size_t robot_index) const;
  size_t batches() const;
  void see_item(size_t item, unsigned worker) const;
  bool lay_out_scan(size_t robot_index, Scratch& scratch) const;
  static void lay_out(RangerBeams& beams, const robot::RobotDescription& robot);
  void find_nearby(size_t robot_index, Scratch& scratch) const;
  void see(size_t robot_index, Scratch& scratch) const;
  void read(size_t robot_index) const;
  void scan_into(size_t robot_index, const robot::SensorDescription& sensor, size_t ranger, robot::RangeScan& out) const;
  void add_objects(RangerBeams& beams, const Scratch& scratch, Point2D from, size_t first_beam, size_t count) const;
  void cut_at_near_robots(RangerBeams& beams, Scratch& scratch) const;
  void add_robots(const RangerBeams& beams, Scratch& scratch, Pose2D sensor_at, double angle_min, double increment,
                  double* ranges, int32_t* hit_robots, size_t count, size_t first_beam, size_t begin, size_t end) const;
  void add_robots_to_lone_beams(const RangerBeams& beams, const Scratch& scratch, double* ranges, int32_t* hit_robots,
                                size_t begin, size_t end) const;
  void add_robots_to_lone_beams_by_eight(const RangerBeams& beams, const Scratch& scratch, double* ranges,
                                         int32_t* hit_robots, size_t begin, size_t end) const;
  double noisy(size_t robot_index, const robot::SensorDescription& sensor, size_t beam, double range) const;
  const robot::SensorDescription* last_finder(size_t robot_index) const;
  void aim_at_markers(size_t robot_index, const robot::SensorDescription& s, Scratch& scratch) const;
  void detect_markers(size_t robot_index, const robot::SensorDescription& s, Scratch& scratch,
                      RangerBeams& beams) const;
  void file_by_direction(Point2D at, double farthest, Point2D ahead, double fov, Scratch& scratch) const;
  bool occluded(Point2D from, double dx, double dy, double angle, double limit, double beyond, int skip_object,
                int skip_robot, bool filed, const Scratch& scratch) const;
  struct ScanView;
  ScanView scan_from(size_t robot_index, Pose2D at) const;
  bool hidden_in_scan(const ScanView& scan, double ux, double uy, double angle, double limit, int target) const;
  double uniform();
  double noise_uniform(size_t robot_index, size_t beam, uint64_t draw) const;

  World world_;
  std::unique_ptr<struct RayCasterHolder> rays_;
  std::vector<std::unique_ptr<SimRobot>> robots_;
  std::vector<Body> bodies_;              // robots' moving state
  std::vector<std::vector<Point2D>> robot_shapes_;  // footprints in the world, this step
  std::vector<Move> moves_;               // each robot's of this step, planned on any thread
  std::vector<Point2D> positions_;        // each robot's origin, as bodies_ has it (read more often)
  std::vector<int> marker_ids_;           // each robot's fiducial_return
  double farthest_move_ = 0;              // the farthest a robot's origin goes in a step
  std::vector<double> robot_radius_;      // of a circle about each robot's origin holding it
  std::vector<double> robot_orientation_; // its footprint's: +1 or -1 if convex (either way round), else 0
  double largest_robot_radius_ = 0;
  std::vector<double> object_radius_;     // of a circle about each object's origin holding it
  std::vector<Pose2D> object_poses_;
  std::vector<size_t> object_next_waypoint_;
  double walks_from_ = 0;  // the time the objects' walks began (reset_world())
  std::vector<std::vector<std::vector<Point2D>>> object_shapes_;  // in the world, this step
  std::vector<CollisionEvent> collisions_;
  std::mt19937_64 rng_;
  uint64_t seed_;
  uint64_t steps_ = 0;
  // What sensing keeps between calls (so a Simulator is not for use from two threads):
  // each robot's ranger beams, their ranges to the walls (reused while it has not moved)
  // and what it saw this step, written only by the thread that senses that robot;
  // kBatch scratches a thread (the robots and objects near each robot it senses at once);
  // the threads.
  mutable std::vector<RangerBeams> ranger_beams_;
  mutable std::vector<Scratch> scratch_;
  mutable std::vector<size_t> to_see_;  // the robots see_all() or see_ahead() hands out ...
  mutable size_t batch_ = kBatch;       // ... in batches of this many (batches())
  // The step of each robot's readings (UINT64_MAX: none yet), written by the thread that
  // found them once they are, a cache line each (the threads write them as they finish
  // robots while the caller reads them as it waits for one); and the last step in which
  // any robot sensed.
  struct alignas(64) SeenAt {
    std::atomic<uint64_t> step{UINT64_MAX};
  };
  mutable std::unique_ptr<SeenAt[]> seen_at_;
  mutable uint64_t sensed_at_ = UINT64_MAX;
  std::unique_ptr<WorkerPool> pool_;    // none for one thread
};

}  // namespace spbd::world
