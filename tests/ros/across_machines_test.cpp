// Robots across machines, as docs/ros.md shows them: two network namespaces stand for two
// machines (each with its own loopback and one address on a virtual link between them).
// Machine A runs the master and `spbd ros serve` of a world of two robots, with ROS_IP
// its link address; one robot's task plays on A, the other's on B, which reaches the
// master only by ROS_MASTER_URI over the link. In lockstep both meet halfway, each having
// seen the other. Needs root (ip netns), as the project's tests have on its machines.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/child.h"
#include "../support/harness.h"

namespace {

using namespace spbd::tests;

const std::string kSource = SPBD_SOURCE_DIR;

class AcrossMachines : public testing::Test {
 protected:
  void SetUp() override {
    std::string id = std::to_string(::getpid());
    a_ = "spbd_a_" + id, b_ = "spbd_b_" + id;
    int net = static_cast<int>(::getpid() % 200) + 20;
    address_a_ = "10.231." + std::to_string(net) + ".1";
    address_b_ = "10.231." + std::to_string(net) + ".2";
    dir_ = fs::temp_directory_path() / ("spbd_machines_" + id);
    fs::create_directories(dir_ / "log");
    std::string veth_a = "spa" + id, veth_b = "spb" + id;  // at most 15 characters
    std::string made = sh("ip netns add " + a_ + " && ip netns add " + b_ + " && ip link add " + veth_a +
                          " type veth peer name " + veth_b + " && ip link set " + veth_a + " netns " + a_ +
                          " && ip link set " + veth_b + " netns " + b_ + " && " + in(a_, "ip addr add " + address_a_ +
                          "/24 dev " + veth_a) + " && " + in(b_, "ip addr add " + address_b_ + "/24 dev " + veth_b) +
                          " && " + in(a_, "ip link set lo up") + " && " + in(b_, "ip link set lo up") + " && " +
                          in(a_, "ip link set " + veth_a + " up") + " && " + in(b_, "ip link set " + veth_b + " up"));
    ASSERT_EQ(made, "") << "cannot make two network namespaces joined by a veth link (root and iproute2 needed): "
                        << made;
    port_ = free_port();
    master_uri_ = "http://" + address_a_ + ":" + std::to_string(port_);
    master_ = std::make_unique<Child>(on(a_, address_a_, {"rosmaster", "--core", "-p", std::to_string(port_)}),
                                      dir_ / "master.log");
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!reaches(b_, address_a_, port_) && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_TRUE(reaches(b_, address_a_, port_)) << "machine B cannot reach the master on A:\n" << slurp(dir_ / "master.log");
  }

  void TearDown() override {
    for (auto* c : {&client_b_, &client_a_, &server_, &master_}) c->reset();
    sh("ip netns del " + a_ + "; ip netns del " + b_);  // the veth pair goes with them
    if (!getenv("SPBD_KEEP")) fs::remove_all(dir_);
  }

  // `command` on machine `ns`, as a shell word list for sh().
  static std::string in(const std::string& ns, const std::string& command) { return "ip netns exec " + ns + " " + command; }

  // Runs `command` in a shell: "" when it succeeded, else what it said.
  std::string sh(const std::string& command) {
    fs::path said = dir_.empty() ? fs::path("/dev/null") : dir_ / "sh.txt";
    int status = run_shell("(" + command + ") >'" + said.string() + "' 2>&1");
    return status == 0 ? "" : "exit " + std::to_string(status) + ": " + slurp(said);
  }

  // argv of `command` on machine `ns`, whose own address is `address`, with A's master.
  std::vector<std::string> on(const std::string& ns, const std::string& address, std::vector<std::string> command) {
    std::vector<std::string> argv{"ip",          "netns",
                                  "exec",        ns,
                                  "env",         "ROS_IP=" + address,
                                  "ROS_MASTER_URI=" + master_uri_, "ROS_HOME=" + dir_.string(),
                                  "ROS_LOG_DIR=" + (dir_ / "log").string()};
    argv.insert(argv.end(), command.begin(), command.end());
    return argv;
  }

  // Whether a TCP connection from machine `ns` to address:port succeeds.
  bool reaches(const std::string& ns, const std::string& address, int port) {
    return sh(in(ns, "/usr/bin/python3 -c \"import socket; socket.create_connection(('" + address + "', " +
                         std::to_string(port) + "), 1)\"")) == "";
  }

  std::string a_, b_, address_a_, address_b_, master_uri_;
  fs::path dir_;
  int port_ = 0;
  std::unique_ptr<Child> master_, server_, client_a_, client_b_;
};

// The x at which a run's last trace line leaves its robot: "  12.30  (1.02, -0.50, 0)  ...".
double last_x(const std::string& trace) {
  std::vector<std::string> lines = lines_of(trace);
  if (lines.empty()) return 1e9;
  std::istringstream in(lines.back());
  double t = 0, x = 1e9;
  char open = 0;
  in >> t >> open >> x;
  return open == '(' ? x : 1e9;
}

TEST_F(AcrossMachines, TwoRobotsOfOneWorldAreDrivenFromTwoMachines) {
  EXPECT_FALSE(reaches(b_, "127.0.0.1", port_)) << "B is not A: the master is not on B's own loopback";
  std::string world = kSource + "/tests/ros/two_robots.world";
  server_ = std::make_unique<Child>(
      on(a_, address_a_, {SPBD_EXE, "ros", "serve", world, "--lockstep", "--rate", "0"}), dir_ / "serve.log");
  fs::path task = dir_ / "meet.task";
  spit(task, "task meet { forward until adjacent(front) }\n");
  auto run = [&](const std::string& robot) {
    return std::vector<std::string>{SPBD_EXE, "run", task.string(), "--world", world, "--robot", robot, "--max-time", "60"};
  };
  client_a_ = std::make_unique<Child>(on(a_, address_a_, run("ros:robot_0")), dir_ / "a.log");
  client_b_ = std::make_unique<Child>(on(b_, address_b_, run("ros:robot_1")), dir_ / "b.log");
  EXPECT_EQ(client_a_->wait(), 0) << slurp(dir_ / "a.log") << slurp(dir_ / "serve.log");
  EXPECT_EQ(client_b_->wait(), 0) << slurp(dir_ / "b.log") << slurp(dir_ / "serve.log");
  std::string on_a = slurp(dir_ / "a.log"), on_b = slurp(dir_ / "b.log");
  EXPECT_NE(on_a.find("adjacent(front) holds"), std::string::npos) << on_a;
  EXPECT_NE(on_b.find("adjacent(front) holds"), std::string::npos) << on_b;
  EXPECT_NEAR(last_x(on_a) + last_x(on_b), 4.0, 0.02) << on_a << on_b;  // they met halfway
  EXPECT_LT(last_x(on_a), 2.0) << on_a;
}

}  // namespace
