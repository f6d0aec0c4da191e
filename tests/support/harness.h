// What the golden tests under tests/ share: reading and writing whole files (and their
// lines), running a shell command for its exit status, the files of a folder with one
// extension, and
// comparing an output with its golden file (or rewriting it, with SPBD_UPDATE_GOLDENS=1).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace spbd::tests {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// The lines of `s`, without their line ends.
inline std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream in(s);
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

// The exit status of a shell command (-1 if it did not exit).
inline int run_shell(const std::string& command) {
  int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The stems of the files in `folder` ending with `extension` (".in"), sorted.
inline std::vector<std::string> stems(const fs::path& folder, const std::string& extension) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().extension() == extension) names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

inline bool updating_goldens() {
  const char* update = std::getenv("SPBD_UPDATE_GOLDENS");
  return update && *update && std::string(update) != "0";
}

// `actual` must be the golden file's text; with SPBD_UPDATE_GOLDENS=1 it becomes it.
inline void expect_golden(const fs::path& golden, const std::string& actual, const std::string& what) {
  if (updating_goldens()) return spit(golden, actual);
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run with SPBD_UPDATE_GOLDENS=1 to create it";
  EXPECT_EQ(actual, slurp(golden)) << what;
}

}  // namespace spbd::tests
