// A child process for tests that start a server or a long run (rosmaster, spbd ros serve,
// spbd run): started with its output in a file, stopped by its own pid; and the free
// loopback port such a server is started on.
#pragma once

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace spbd::tests {

// A free TCP port on loopback, as the kernel hands one out.
inline int free_port() {
  int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(s);
  return ntohs(a.sin_port);
}

inline bool answers(int port) {
  int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bool ok = ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}


// A child process in a process group of its own, its output into `log`; stopped by its pid.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::filesystem::path& log) {
    std::fflush(nullptr);  // else the child's freopen() writes out what the parent had buffered, twice
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      std::FILE* out = std::freopen(log.c_str(), "w", stdout);
      if (out) ::dup2(::fileno(stdout), STDERR_FILENO);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      std::_Exit(127);
    }
  }
  ~Child() { stop(SIGTERM); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Sends `signal` (0: none) and waits for the child to end; its exit status, 128 + the
  // signal's number when a signal ended it.
  int stop(int signal) {
    if (pid_ <= 0) return status_;
    if (signal) ::kill(pid_, signal);
    int st = 0;
    ::waitpid(pid_, &st, 0);
    ended(st);
    return status_;
  }
  // Waits for the child to end by itself, for `seconds` at most, then kills it (SIGKILL):
  // a test never hangs on a child.
  int wait(double seconds = 90) {
    auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (running())
      if (std::chrono::steady_clock::now() > until) return stop(SIGKILL);
      else std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return status_;
  }
  bool running() {
    int st = 0;
    if (pid_ <= 0) return false;
    if (::waitpid(pid_, &st, WNOHANG) == 0) return true;
    ended(st);
    return false;
  }

 private:
  void ended(int st) {
    pid_ = -1;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }
  pid_t pid_ = -1;
  int status_ = -1;
};

}  // namespace spbd::tests
