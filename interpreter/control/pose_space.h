// Where the robot fits, heading and all: its footprint at a pose against the map's
// occupied cells. The clearance field decides most poses in one comparison (nearer to
// an obstacle than the inscribed circle: surely a collision; farther than the
// circumscribed one: surely free); the polygon is tested cell by cell only in between.
// The planner's search in SE(2), its checks of turns and straight legs, and the place
// it names when a goal does not fit all ask this one rule.
#pragma once

#include <optional>
#include <vector>

#include "control/free_space.h"
#include "spbd/control/footprint.h"

namespace spbd::control {

using robot::Pose2D;

class PoseSpace {
 public:
  // The footprint must keep `margin` metres from every occupied cell, and stay on the map.
  PoseSpace(const ClearanceMap& map, Footprint footprint, double margin);

  // Within the circumscribed radius of `p` (a start or a goal), the footprint need only
  // not touch an obstacle: a robot that stopped close to a wall can leave it, and a goal
  // close to one can be reached.
  void allow_near(Point2D p);
  // Within twice the circumscribed radius of a robot's pose (its start), the margin is
  // only what the robot has there (the largest of the margin, a half, a quarter ... of
  // it, down to 0, at which it fits): a robot that stopped a centimetre from a wall can
  // drive away along it and turn off it.
  void allow_near(const Pose2D& pose);

  bool fits(Pose2D pose) const;
  // Turning on the spot at `at` from heading `from` to `to`, the shorter way.
  bool turn_fits(Point2D at, double from, double to) const;
  // The same turn anywhere within `slack` metres of `at` along heading `along`: where a
  // robot that drove a leg at that heading may in fact turn at its corner (a little short
  // of it, or past it).
  bool turn_fits_about(Point2D at, double along, double slack, double from, double to) const;
  // The same turn anywhere within `slack` metres of `at`, every way (a robot that came to
  // `at` by any leg): the footprint grown by `slack`.
  bool turn_fits_within(Point2D at, double slack, double from, double to) const;
  // The fraction (0..1) of the straight leg a -> b, driven at `heading`, along which the
  // footprint fits from a on: 1 for the whole leg, 0 when it does not fit at a.
  double drive_fraction(Point2D a, Point2D b, double heading) const;
  bool drive_fits(Point2D a, Point2D b, double heading) const { return drive_fraction(a, b, heading) >= 1; }
  // The headings, of `count` around the circle (from 0), at which the robot fits at p.
  std::vector<double> headings_at(Point2D p, int count = 72) const;
  // The place nearest to p, no farther than `within`, where the robot fits at some
  // heading (a cell's centre).
  std::optional<Point2D> nearest_fit(Point2D p, double within) const;

  const ClearanceMap& map() const { return map_; }
  const Footprint& footprint() const { return footprint_; }
  double margin() const { return margin_; }
  // How far the footprint's rim moves between two poses checked along a turn or a leg.
  double step() const { return map_.grid().resolution() / 2; }

 private:
  static constexpr double kLeastRoom = 0.002;  // metres: less than this margin is none
  struct Eased {
    Point2D centre;
    double margin;  // within `within` of the centre
    double within;
  };
  double margin_at(Point2D p) const;
  bool fits_with(Pose2D pose, double margin) const;
  bool touches(Pose2D pose, double margin, double free_radius) const;

  const ClearanceMap& map_;
  Footprint footprint_;
  double margin_;
  double half_diagonal_;     // of a cell
  std::vector<Eased> eased_;
};

}  // namespace spbd::control
