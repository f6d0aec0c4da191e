// The REPL on a terminal: runs `spbd repl` in a pseudo-terminal and types at it, as a
// person would: tab completion, history across sessions, Ctrl-C pausing a running task.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

class Terminal {
 public:
  explicit Terminal(const fs::path& home) {
    pid_ = forkpty(&fd_, nullptr, nullptr, nullptr);
    if (pid_ == 0) {
      setenv("HOME", home.c_str(), 1);
      setenv("TERM", "xterm", 1);
      execl(SPBD_EXE, SPBD_EXE, "repl", "--quiet", "--realtime", "--world",
            SPBD_SOURCE_DIR "/examples/worlds/patrol.world", static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~Terminal() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) close(fd_);
  }
  bool started() const { return pid_ > 0; }

  void type(const std::string& keys) { ASSERT_EQ(write(fd_, keys.data(), keys.size()), static_cast<ssize_t>(keys.size())); }

  // Reads until `text` has appeared in what the terminal showed since the last wait.
  bool wait_for(const std::string& text, std::chrono::milliseconds limit = 10s) {
    auto until = std::chrono::steady_clock::now() + limit;
    while (seen_.find(text) == std::string::npos) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
      char buffer[4096];
      ssize_t n = read(fd_, buffer, sizeof buffer);
      if (n <= 0) return false;
      seen_.append(buffer, static_cast<size_t>(n));
    }
    seen_.erase(0, seen_.find(text) + text.size());
    return true;
  }
  // The REPL's exit status once it has left; -1 if it has not within 10 s (it is killed).
  int exit_status() {
    int status = 0;
    for (int i = 0; i < 1000; ++i) {
      pid_t done = waitpid(pid_, &status, WNOHANG);
      if (done == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      drain();
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }
  void drain() {
    pollfd p{fd_, POLLIN, 0};
    char buffer[4096];
    while (poll(&p, 1, 0) > 0 && read(fd_, buffer, sizeof buffer) > 0) {}
  }

 private:
  int fd_ = -1;
  pid_t pid_ = -1;
  std::string seen_;
};

fs::path fresh_home(const std::string& name) {
  fs::path home = fs::temp_directory_path() / (name + "_" + std::to_string(getpid()));
  fs::remove_all(home);
  fs::create_directories(home);
  return home;
}

TEST(Terminal, TabCompletesCommandsTasksAndPredicates) {
  fs::path home = fresh_home("spbd_repl_tab");
  Terminal t(home);
  ASSERT_TRUE(t.started());
  ASSERT_TRUE(t.wait_for("> "));
  t.type("task hop_forward { forward until movedBy(0.2) }\r");
  ASSERT_TRUE(t.wait_for("defined hop_forward"));
  t.type("ru\t");
  EXPECT_TRUE(t.wait_for("run "));
  t.type("hop_\t");
  EXPECT_TRUE(t.wait_for("hop_forward"));
  t.type("\r");
  EXPECT_TRUE(t.wait_for("completed"));
  t.type("? objectSp\t");
  EXPECT_TRUE(t.wait_for("objectSpotted"));
  t.type("\x15quit\r");  // Ctrl-U drops the line
  EXPECT_EQ(t.exit_status(), 0);
  fs::remove_all(home);
}

TEST(Terminal, HistoryIsKeptAcrossSessions) {
  fs::path home = fresh_home("spbd_repl_history");
  {
    Terminal t(home);
    ASSERT_TRUE(t.started());
    ASSERT_TRUE(t.wait_for("> "));
    t.type("? clear(front)\r");
    ASSERT_TRUE(t.wait_for("yes"));
    t.type("\x04");  // Ctrl-D on an empty line leaves
    EXPECT_EQ(t.exit_status(), 0);
  }
  Terminal t(home);
  ASSERT_TRUE(t.wait_for("> "));
  t.type("\x1b[A\r");  // up: the last line of the last session
  EXPECT_TRUE(t.wait_for("? clear(front)"));
  EXPECT_TRUE(t.wait_for("yes"));
  t.type("quit\r");
  EXPECT_EQ(t.exit_status(), 0);
  fs::remove_all(home);
}

TEST(Terminal, CtrlCPausesARunningTaskAndTheSessionGoesOn) {
  fs::path home = fresh_home("spbd_repl_interrupt");
  Terminal t(home);
  ASSERT_TRUE(t.started());
  ASSERT_TRUE(t.wait_for("> "));
  t.type("task far { forward until movedBy(100) }\r");
  ASSERT_TRUE(t.wait_for("defined far"));
  t.type("run far\r");
  ASSERT_TRUE(t.wait_for("forward until movedBy(100)"));
  std::this_thread::sleep_for(500ms);  // in real time: the robot is moving now
  t.type("\x03");
  EXPECT_TRUE(t.wait_for("paused"));
  t.type("stop\r");
  EXPECT_TRUE(t.wait_for("stopped by the user"));
  t.type("quit\r");
  EXPECT_EQ(t.exit_status(), 0);
  fs::remove_all(home);
}

}  // namespace
