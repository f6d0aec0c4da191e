// `spbd studio` as a process: killed with SIGKILL in the middle of a session, started
// again, it has the last acknowledged edit.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace spbd::studio {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// spbd studio FILE --port 0, its standard output read until it prints its address.
class StudioProcess {
 public:
  explicit StudioProcess(const fs::path& file) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      int null = open("/dev/null", O_WRONLY);
      dup2(null, STDERR_FILENO);
      close(out[0]);
      execl(SPBD_BINARY, SPBD_BINARY, "studio", file.c_str(), "--port", "0", "--world",
            SPBD_SOURCE_DIR "/examples/worlds/patrol.world", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    std::string line;
    char c;
    while (line.find('\n') == std::string::npos && read(out[0], &c, 1) == 1) line += c;
    close(out[0]);
    // "spbd studio: http://127.0.0.1:PORT/ (Ctrl-C stops it)"
    size_t colon = line.find("127.0.0.1:");
    if (colon != std::string::npos) port_ = std::stoi(line.substr(colon + 10));
    address_line_ = line;
  }
  ~StudioProcess() { kill_now(); }

  void kill_now() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  int port() const { return port_; }
  const std::string& address_line() const { return address_line_; }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string address_line_;
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(StudioProcess, KilledMidSessionItKeepsTheLastAcknowledgedEdit) {
  fs::path folder = fs::path(::testing::TempDir()) / "studio_killed";
  fs::remove_all(folder);
  fs::create_directories(folder);
  fs::path file = folder / "mine.task";
  std::string last;
  {
    StudioProcess studio(file);
    ASSERT_GT(studio.port(), 0) << studio.address_line();
    EXPECT_EQ(studio.address_line().rfind("spbd studio: http://127.0.0.1:", 0), 0u) << studio.address_line();
    httplib::Client c("127.0.0.1", studio.port());
    // Edits one after another, the robot running meanwhile; killed right after one is acknowledged.
    for (int i = 1; i <= 20; ++i) {
      std::string text = "task t { forward until movedBy(" + std::to_string(i) + ") }\n";
      auto res = c.Post("/api/text", json{{"text", text}}.dump(), "application/json");
      ASSERT_TRUE(res);
      ASSERT_EQ(res->status, 200) << res->body;
      last = text;
      if (i == 10) {
        ASSERT_EQ(c.Post("/api/run", R"j({"task": "t"})j", "application/json")->status, 200);
      }
    }
    auto res = c.Post("/api/edit", R"j({"op": "set_args", "task": "t", "step": "1", "atom": "movedBy", "args": "2.5"})j",
                      "application/json");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    last = json::parse(res->body)["state"]["text"];
    studio.kill_now();
  }
  EXPECT_EQ(last, "task t { forward until movedBy(2.5) }\n");
  EXPECT_EQ(read_file(file), last);
  StudioProcess again(file);
  ASSERT_GT(again.port(), 0) << again.address_line();
  httplib::Client c("127.0.0.1", again.port());
  auto res = c.Get("/api/state");
  ASSERT_TRUE(res);
  EXPECT_EQ(json::parse(res->body)["text"], last);
}

}  // namespace
}  // namespace spbd::studio
