// The simulator: differential drive within limits, collisions, rangers, fiducials,
// Stage's odometry error, objects moving along waypoints.
#include "spbd/world/simulator.h"

#include <algorithm>
#include <cmath>

#include "world/geometry.h"
#include "world/ray_caster.h"

namespace spbd::world {

struct RayCasterHolder {
  RayCaster caster;
};

// A robot's moving state.
struct Simulator::Body {
  Pose2D pose;
  Pose2D odometry;
  robot::Velocity command;
  robot::Velocity velocity;
  robot::Bumpers bumpers;
  bool stalled = false;
  OdometryError integration_error;  // Stage draws it once per robot: uniform in [-e, e]
};

class Simulator::SimRobot : public robot::Robot {
 public:
  SimRobot(Simulator& sim, size_t index) : sim_(sim), index_(index) {}
  const robot::RobotDescription& description() const override {
    return sim_.world_.robots[index_].description;
  }
  robot::SensorFrame sense() override { return sim_.sense(index_); }
  void act(robot::Velocity command) override { sim_.bodies_[index_].command = command; }
  // Steps the whole world: with several robots, one of them drives the clock.
  void wait(double seconds) override {
    double until = sim_.time() + seconds - sim_.world_.step * 1e-6;
    while (sim_.time() < until) sim_.step();
  }

 private:
  Simulator& sim_;
  size_t index_;
};

Simulator::Simulator(World world, uint64_t seed) : world_(std::move(world)), rng_(seed) {
  rays_ = std::make_unique<RayCasterHolder>(RayCasterHolder{RayCaster(world_.grid)});
  for (size_t i = 0; i < world_.robots.size(); ++i) {
    const RobotSpec& spec = world_.robots[i];
    Body b;
    b.pose = spec.start;
    b.odometry = {0, 0, 0};  // odometry starts at zero where the robot starts, as on a real base
    b.integration_error = {(2 * uniform() - 1) * spec.odometry_error.x, (2 * uniform() - 1) * spec.odometry_error.y,
                           (2 * uniform() - 1) * spec.odometry_error.yaw};
    bodies_.push_back(b);
    robot_shapes_.push_back(transform(b.pose, spec.description.footprint));
    double radius = 0;  // from the footprint itself: a description's radius may be unset
    for (Point2D p : spec.description.footprint) radius = std::max(radius, std::hypot(p.x, p.y));
    robot_radius_.push_back(radius);
    robots_.push_back(std::make_unique<SimRobot>(*this, i));
  }
  for (const WorldObject& o : world_.objects) {
    double radius = 0;
    for (const auto& shape : o.shapes)
      for (Point2D p : shape) radius = std::max(radius, std::hypot(p.x, p.y));
    object_radius_.push_back(radius);
    object_poses_.push_back(o.pose);
    object_next_waypoint_.push_back(0);
    object_shapes_.push_back({});
  }
  for (size_t i = 0; i < world_.objects.size(); ++i)
    for (const auto& s : world_.objects[i].shapes) object_shapes_[i].push_back(transform(object_poses_[i], s));
}

Simulator::~Simulator() = default;

size_t Simulator::robot_count() const { return robots_.size(); }
robot::Robot& Simulator::robot(size_t index) { return *robots_.at(index); }
Pose2D Simulator::true_pose(size_t i) const { return bodies_.at(i).pose; }
Pose2D Simulator::object_pose(size_t i) const { return object_poses_.at(i); }

robot::Robot* Simulator::find_robot(const std::string& name) {
  for (size_t i = 0; i < robots_.size(); ++i)
    if (world_.robots[i].description.name == name) return robots_[i].get();
  return nullptr;
}

// Uniform in [0, 1), from the raw bits: the same on every standard library.
double Simulator::uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

void Simulator::step() {
  for (size_t i = 0; i < world_.objects.size(); ++i) move_object(i);
  for (size_t i = 0; i < bodies_.size(); ++i) move_robot(i);
  ++steps_;
}

namespace {

// Moves `current` toward `target` by at most `max_change`.
double approach(double current, double target, double max_change) {
  return current + std::clamp(target - current, -max_change, max_change);
}

// Exact integration of a constant (v, w) over dt.
Pose2D integrate(const Pose2D& p, double v, double w, double dt) {
  if (std::abs(w) < 1e-9) return {p.x + v * dt * std::cos(p.yaw), p.y + v * dt * std::sin(p.yaw), p.yaw};
  double yaw = p.yaw + w * dt, r = v / w;
  return {p.x + r * (std::sin(yaw) - std::sin(p.yaw)), p.y - r * (std::cos(yaw) - std::cos(p.yaw)),
          normalize_angle(yaw)};
}

// Can a ray from o along unit (dx, dy), at most `range` long, come within `radius` of c?
bool ray_near_circle(Point2D o, double dx, double dy, double range, Point2D c, double radius) {
  double vx = c.x - o.x, vy = c.y - o.y;
  double along = vx * dx + vy * dy;
  if (along < -radius || along > range + radius) return false;
  double across = vx * dy - vy * dx;
  return std::abs(across) <= radius;
}

robot::Bumpers bumper_at(const Pose2D& pose, Point2D contact) {
  double bearing = normalize_angle(std::atan2(contact.y - pose.y, contact.x - pose.x) - pose.yaw);
  robot::Bumpers b;
  double q = std::numbers::pi / 4;
  if (std::abs(bearing) <= q) b.front = true;
  else if (std::abs(bearing) >= 3 * q) b.back = true;
  else if (bearing > 0) b.left = true;
  else b.right = true;
  return b;
}

}  // namespace

void Simulator::move_robot(size_t i) {
  Body& b = bodies_[i];
  const robot::MotionLimits& lim = world_.robots[i].description.limits;
  double dt = world_.step;
  double v_target = std::clamp(b.command.linear, -lim.max_linear, lim.max_linear);
  double w_target = std::clamp(b.command.angular, -lim.max_angular, lim.max_angular);
  double v = approach(b.velocity.linear, v_target, lim.max_linear_accel * dt);
  double w = approach(b.velocity.angular, w_target, lim.max_angular_accel * dt);
  Pose2D next = integrate(b.pose, v, w, dt);
  std::string with;
  Point2D contact;
  const auto& footprint = world_.robots[i].description.footprint;
  if ((v != 0 || w != 0) && blocked(i, transform(next, footprint), with, contact)) {
    // A collision stops the robot where it was; the bumper on that side is pressed.
    b.bumpers = bumper_at(b.pose, contact);
    if (!b.stalled) collisions_.push_back({time() + dt, world_.robots[i].description.name, with, b.pose});
    b.stalled = true;
    b.velocity = {0, 0};
    return;
  }
  if (v != 0 || w != 0) b.bumpers = {}, b.stalled = false;
  b.pose = next;
  robot_shapes_[i] = transform(next, footprint);
  b.velocity = {v, w};
  // Stage's odometry: each motion integrated with a fixed error fraction per axis.
  const OdometryError& e = b.integration_error;
  b.odometry = integrate(b.odometry, v * (1 + e.x), w * (1 + e.yaw), dt);
}

void Simulator::move_object(size_t i) {
  const WorldObject& o = world_.objects[i];
  if (!o.motion || o.motion->waypoints.empty()) return;
  const Motion& m = *o.motion;
  Pose2D& p = object_poses_[i];
  size_t& next = object_next_waypoint_[i];
  double left = m.speed * world_.step;
  while (left > 0 && next < m.waypoints.size()) {
    Point2D goal = m.waypoints[next];
    double dx = goal.x - p.x, dy = goal.y - p.y, d = std::hypot(dx, dy);
    if (d > 1e-12) p.yaw = std::atan2(dy, dx);
    if (d > left) {
      p.x += dx / d * left, p.y += dy / d * left;
      left = 0;
    } else {
      p.x = goal.x, p.y = goal.y;
      left -= d;
      ++next;
      if (next == m.waypoints.size() && m.repeat) next = 0;
      if (d < 1e-12 && m.waypoints.size() == 1) break;
    }
  }
  object_shapes_[i].clear();
  for (const auto& s : o.shapes) object_shapes_[i].push_back(transform(p, s));
}

bool Simulator::blocked(size_t self, const std::vector<Point2D>& fp, std::string& with, Point2D& contact) const {
  const OccupancyGrid& g = world_.grid;
  double min_x = fp[0].x, max_x = fp[0].x, min_y = fp[0].y, max_y = fp[0].y;
  for (Point2D p : fp) min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x), min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  double cx = (min_x + max_x) / 2, cy = (min_y + max_y) / 2;
  double half_diag = std::hypot(max_x - min_x, max_y - min_y) / 2;
  if (rays_->caster.clearance(cx, cy) <= half_diag + g.resolution() * 2) {
    for (int y = g.cell_y(min_y); y <= g.cell_y(max_y); ++y)
      for (int x = g.cell_x(min_x); x <= g.cell_x(max_x); ++x) {
        if (!g.occupied(x, y)) continue;
        double r = g.resolution();
        std::vector<Point2D> cell{{g.origin_x() + x * r, g.origin_y() + y * r}, {g.origin_x() + (x + 1) * r, g.origin_y() + y * r},
                                  {g.origin_x() + (x + 1) * r, g.origin_y() + (y + 1) * r}, {g.origin_x() + x * r, g.origin_y() + (y + 1) * r}};
        if (polygons_overlap(fp, cell)) {
          with = "wall";
          contact = {g.origin_x() + (x + 0.5) * r, g.origin_y() + (y + 0.5) * r};
          return true;
        }
      }
  }
  for (size_t i = 0; i < world_.objects.size(); ++i) {
    if (!world_.objects[i].obstacle_return) continue;
    for (const auto& shape : object_shapes_[i])
      if (polygons_overlap(fp, shape)) {
        with = world_.objects[i].name;
        contact = {object_poses_[i].x, object_poses_[i].y};
        return true;
      }
  }
  Point2D centre{cx, cy};
  for (size_t j = 0; j < bodies_.size(); ++j) {
    if (j == self) continue;
    const Pose2D& o = bodies_[j].pose;
    if (std::hypot(o.x - centre.x, o.y - centre.y) > half_diag + robot_radius_[j]) continue;
    if (polygons_overlap(fp, robot_shapes_[j])) {
      with = world_.robots[j].description.name;
      contact = {bodies_[j].pose.x, bodies_[j].pose.y};
      return true;
    }
  }
  return false;
}

double Simulator::cast(size_t self, Point2D o, double dx, double dy, double max_range, int skip_object,
                       const std::vector<uint32_t>* robots) const {
  double best = rays_->caster.cast(o.x, o.y, dx, dy, max_range);
  for (size_t i = 0; i < world_.objects.size(); ++i) {
    if (static_cast<int>(i) == skip_object || !world_.objects[i].ranger_return) continue;
    const Pose2D& c = object_poses_[i];
    if (!ray_near_circle(o, dx, dy, best, {c.x, c.y}, object_radius_[i])) continue;
    for (const auto& shape : object_shapes_[i])
      if (auto t = ray_hits_polygon(o, dx, dy, shape); t && *t < best) best = *t;
  }
  auto consider = [&](size_t j) {
    const Pose2D& c = bodies_[j].pose;
    if (j == self || !ray_near_circle(o, dx, dy, best, {c.x, c.y}, robot_radius_[j])) return;
    if (auto t = ray_hits_polygon(o, dx, dy, robot_shapes_[j]); t && *t < best) best = *t;
  };
  if (robots) for (uint32_t j : *robots) consider(j);
  else for (size_t j = 0; j < bodies_.size(); ++j) consider(j);
  return best;
}

// For each beam of a scan, the other robots it may hit: those within range whose
// angular extent, seen from the sensor, covers the beam. Keeps a scan among many
// robots about as cheap as a scan alone.
std::vector<std::vector<uint32_t>> Simulator::robots_in_beams(size_t self, Pose2D at, const robot::SensorDescription& s,
                                                               const robot::RangeScan& scan) const {
  size_t n = static_cast<size_t>(std::max(1, s.samples));
  std::vector<std::vector<uint32_t>> by_beam(n);
  for (size_t j = 0; j < bodies_.size(); ++j) {
    if (j == self) continue;
    double vx = bodies_[j].pose.x - at.x, vy = bodies_[j].pose.y - at.y, d = std::hypot(vx, vy), r = robot_radius_[j];
    if (d > s.range_max + r) continue;
    size_t lo = 0, hi = n - 1;
    if (d > r && scan.angle_increment > 0) {
      double centre = normalize_angle(std::atan2(vy, vx) - at.yaw) - scan.angle_min, half = std::asin(r / d);
      double first = std::ceil((centre - half) / scan.angle_increment), last = std::floor((centre + half) / scan.angle_increment);
      if (last < 0 || first > static_cast<double>(n - 1)) continue;
      lo = static_cast<size_t>(std::max(0.0, first)), hi = static_cast<size_t>(std::min(static_cast<double>(n - 1), last));
    }
    for (size_t k = lo; k <= hi; ++k) by_beam[k].push_back(static_cast<uint32_t>(j));
  }
  return by_beam;
}

robot::RangeScan Simulator::scan(size_t i, const robot::SensorDescription& s) const {
  robot::RangeScan out;
  out.sensor = s.name;
  out.mount = s.mount;
  out.range_min = s.range_min;
  out.range_max = s.range_max;
  int n = std::max(1, s.samples);
  out.angle_min = n > 1 ? -s.fov / 2 : 0;
  out.angle_increment = n > 1 ? s.fov / (n - 1) : 0;
  Pose2D at = compose(bodies_[i].pose, s.mount);
  std::vector<std::vector<uint32_t>> robots_by_beam = robots_in_beams(i, at, s, out);
  out.ranges.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    double a = at.yaw + out.angle_min + k * out.angle_increment;
    double r = cast(i, {at.x, at.y}, std::cos(a), std::sin(a), s.range_max, -1, &robots_by_beam[static_cast<size_t>(k)]);
    out.ranges.push_back(static_cast<float>(std::max(r, s.range_min)));
  }
  return out;
}

std::vector<robot::FiducialDetection> Simulator::fiducials(size_t i, const robot::SensorDescription& s) const {
  std::vector<robot::FiducialDetection> out;
  Pose2D at = compose(bodies_[i].pose, s.mount);
  auto consider = [&](Pose2D target, int id, int skip_object) {
    double dx = target.x - at.x, dy = target.y - at.y, range = std::hypot(dx, dy);
    if (id <= 0 || range > s.range_max || range < 1e-9) return;
    double bearing = normalize_angle(std::atan2(dy, dx) - at.yaw);
    if (std::abs(bearing) > s.fov / 2) return;
    // Occluded by walls and by other things; the target's own shape does not count.
    double free = cast(i, {at.x, at.y}, dx / range, dy / range, range, skip_object);
    if (free < range - 0.3) return;
    Pose2D robot_pose = bodies_[i].pose;
    double rx = target.x - robot_pose.x, ry = target.y - robot_pose.y;
    double id_range = s.id_range_max > 0 ? s.id_range_max : s.range_max;
    out.push_back({range <= id_range ? id : 0, std::hypot(rx, ry), normalize_angle(std::atan2(ry, rx) - robot_pose.yaw)});
  };
  for (size_t k = 0; k < world_.objects.size(); ++k)
    consider(object_poses_[k], world_.objects[k].fiducial_return, static_cast<int>(k));
  for (size_t j = 0; j < bodies_.size(); ++j)
    if (j != i) consider(bodies_[j].pose, world_.robots[j].fiducial_return, -1);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.range < b.range; });
  return out;
}

robot::SensorFrame Simulator::sense(size_t i) const {
  const Body& b = bodies_[i];
  robot::SensorFrame f;
  f.time = time();
  f.odometry = b.odometry;
  if (world_.robots[i].ground_truth) f.true_pose = b.pose;
  f.velocity = b.velocity;
  f.bumpers = b.bumpers;
  f.stalled = b.stalled;
  for (const auto& s : world_.robots[i].description.sensors) {
    using K = robot::SensorDescription::Kind;
    if (s.kind == K::Laser || s.kind == K::Sonar) f.scans.push_back(scan(i, s));
    else if (s.kind == K::Fiducial) f.fiducials = fiducials(i, s);
  }
  return f;
}

}  // namespace spbd::world
