// A robot's description from ROS parameters (ros_description.h): XmlRpc values read into
// a RobotDescription, each with the parameter's full name in its error.
#include "spbd/robot/ros_description.h"

#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcException.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace spbd::robot {

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// A parameter's value and its full name, for errors.
struct Param {
  const XmlRpc::XmlRpcValue& value;
  std::string name;

  bool has(const char* key) const { return value.hasMember(key); }
  Param at(const char* key) const { return {const_cast<XmlRpc::XmlRpcValue&>(value)[key], name + "/" + key}; }
  Param at(int i) const { return {const_cast<XmlRpc::XmlRpcValue&>(value)[i], name + "[" + std::to_string(i) + "]"}; }
  int size() const { return value.getType() == XmlRpc::XmlRpcValue::TypeArray ? value.size() : -1; }
};

// Thrown with the parameter's name and what it takes; caught at the top.
struct Wrong {
  std::string what;
};

double number(const Param& p, const char* takes) {
  auto t = p.value.getType();
  if (t == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(const_cast<XmlRpc::XmlRpcValue&>(p.value));
  if (t == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(p.value));
  throw Wrong{p.name + ": " + takes + ", not " + p.value.toXml()};
}

double finite(const Param& p, const char* takes) {
  double v = number(p, takes);
  if (!std::isfinite(v)) throw Wrong{p.name + ": " + takes + ", not " + std::to_string(v)};
  return v;
}

// A list of exactly `n` numbers.
std::vector<double> numbers(const Param& p, int n, const char* takes) {
  if (p.size() != n) throw Wrong{p.name + ": " + takes};
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(finite(p.at(i), takes));
  return out;
}

void expect_struct(const Param& p, const char* takes) {
  if (p.value.getType() != XmlRpc::XmlRpcValue::TypeStruct) throw Wrong{p.name + ": a dictionary " + takes};
}

std::vector<Point2D> footprint_of(const Param& p) {
  const char* takes = "the footprint's corners, a list of at least three [x, y] in metres";
  if (p.size() < 3) throw Wrong{p.name + ": " + takes};
  std::vector<Point2D> out;
  for (int i = 0; i < p.size(); ++i) {
    std::vector<double> xy = numbers(p.at(i), 2, takes);
    out.push_back({xy[0], xy[1]});
  }
  return out;
}

Pose2D mount_of(const Param& sensor) {
  if (!sensor.has("mount")) return {};
  std::vector<double> m = numbers(sensor.at("mount"), 3, "[x, y, degrees] on the robot");
  return {m[0], m[1], m[2] * kDeg};
}

// range: [min, max] metres, max > min >= 0.
void range_of(const Param& sensor, SensorDescription& s) {
  if (!sensor.has("range")) throw Wrong{sensor.name + "/range: missing ([min, max] in metres)"};
  std::vector<double> r = numbers(sensor.at("range"), 2, "[min, max] in metres");
  if (r[0] < 0 || r[1] <= r[0]) throw Wrong{sensor.name + "/range: [min, max] in metres, 0 <= min < max"};
  s.range_min = r[0], s.range_max = r[1];
}

double fov_of(const Param& sensor, double otherwise) {
  if (!sensor.has("fov")) return otherwise;
  double deg = finite(sensor.at("fov"), "degrees");
  if (deg <= 0 || deg > 360) throw Wrong{sensor.name + "/fov: degrees, more than 0 and at most 360"};
  return deg * kDeg;
}

SensorDescription laser_of(const Param& p) {
  expect_struct(p, "{mount, range, fov, samples}");
  SensorDescription s;
  s.kind = SensorDescription::Kind::Laser, s.name = "laser", s.mount = mount_of(p);
  range_of(p, s);
  s.fov = fov_of(p, 180 * kDeg);
  double samples = p.has("samples") ? finite(p.at("samples"), "a whole number of beams, at least 2") : 181;
  if (samples < 2 || samples > 100000 || samples != std::floor(samples))
    throw Wrong{p.name + "/samples: a whole number of beams, at least 2"};
  s.samples = static_cast<int>(samples);
  return s;
}

std::vector<SensorDescription> sonars_of(const Param& p) {
  expect_struct(p, "{range, fov, mounts}");
  if (!p.has("mounts") || p.at("mounts").size() < 1)
    throw Wrong{p.name + "/mounts: a list of [x, y, degrees], one per transducer"};
  SensorDescription common;
  common.kind = SensorDescription::Kind::Sonar;
  range_of(p, common);
  common.fov = fov_of(p, 15 * kDeg);
  common.samples = 1;
  std::vector<SensorDescription> out;
  Param mounts = p.at("mounts");
  for (int i = 0; i < mounts.size(); ++i) {
    std::vector<double> m = numbers(mounts.at(i), 3, "[x, y, degrees] on the robot");
    SensorDescription s = common;
    s.name = "sonar:" + std::to_string(i);
    s.mount = {m[0], m[1], m[2] * kDeg};
    out.push_back(s);
  }
  return out;
}

SensorDescription fiducial_of(const Param& p) {
  expect_struct(p, "{mount, range, fov, id_range}");
  SensorDescription s;
  s.kind = SensorDescription::Kind::Fiducial, s.name = "fiducial", s.mount = mount_of(p);
  range_of(p, s);
  s.fov = fov_of(p, 180 * kDeg);
  s.id_range_max = p.has("id_range") ? finite(p.at("id_range"), "metres") : s.range_max;
  return s;
}

void limits_of(const Param& p, MotionLimits& l) {
  expect_struct(p, "{max_linear, max_angular, max_linear_accel, max_angular_accel} (m/s, degrees/s, m/s^2, degrees/s^2)");
  auto positive = [&](const char* key, double scale, double& into) {
    if (!p.has(key)) return;
    double v = finite(p.at(key), "a number more than 0");
    if (v <= 0) throw Wrong{p.name + "/" + key + ": a number more than 0"};
    into = v * scale;
  };
  positive("max_linear", 1, l.max_linear);
  positive("max_angular", kDeg, l.max_angular);
  positive("max_linear_accel", 1, l.max_linear_accel);
  positive("max_angular_accel", kDeg, l.max_angular_accel);
}

RobotDescription read(const Param& p) {
  expect_struct(p, "{footprint, limits, laser, sonars, fiducial}");
  RobotDescription d;
  d.name = "robot";
  if (p.has("name")) {
    if (p.at("name").value.getType() != XmlRpc::XmlRpcValue::TypeString) throw Wrong{p.name + "/name: a name"};
    d.name = static_cast<std::string>(const_cast<XmlRpc::XmlRpcValue&>(p.at("name").value));
  }
  if (!p.has("footprint")) throw Wrong{p.name + "/footprint: missing (a list of [x, y] corners in metres)"};
  d.footprint = footprint_of(p.at("footprint"));
  for (Point2D c : d.footprint) d.radius = std::max(d.radius, std::hypot(c.x, c.y));
  if (p.has("limits")) limits_of(p.at("limits"), d.limits);
  if (p.has("laser")) d.sensors.push_back(laser_of(p.at("laser")));
  if (p.has("sonars"))
    for (SensorDescription& s : sonars_of(p.at("sonars"))) d.sensors.push_back(s);
  if (p.has("fiducial")) d.sensors.push_back(fiducial_of(p.at("fiducial")));
  return d;
}

}  // namespace

std::optional<RobotDescription> description_from_params(const std::string& ns, std::string& error) {
  error.clear();
  std::string name = ros::names::resolve(ns.empty() ? "spbd_robot" : ns + "/spbd_robot");
  if (!ros::param::has(name)) return std::nullopt;
  XmlRpc::XmlRpcValue value;
  if (!ros::param::get(name, value)) return error = name + ": cannot be read from the master", std::nullopt;
  try {
    return read({value, name});
  } catch (const Wrong& w) {
    error = "the ROS parameter " + w.what;
  } catch (const XmlRpc::XmlRpcException& e) {
    error = "the ROS parameter " + name + ": " + e.getMessage();
  }
  return std::nullopt;
}

}  // namespace spbd::robot
