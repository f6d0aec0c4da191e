// The diagnostics of one worldfile load: each said once, and only so many of them.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <tuple>

#include "spbd/world/world_diagnostic.h"

namespace spbd::world {

class WfReport {
 public:
  static constexpr size_t kMaxDiagnostics = 200;   // in one load
  static constexpr size_t kMaxErrorsPerFile = 25;  // then the rest of that file is not read

  explicit WfReport(WorldDiagnostics& out) : out_(out) {}
  void error(const std::string& file, uint32_t offset, const std::string& message);
  void warning(const std::string& file, uint32_t offset, const std::string& message);
  // Errors reported about `file` so far.
  size_t errors_in(const std::string& file) const;

 private:
  void add(bool error, const std::string& file, uint32_t offset, const std::string& message);

  WorldDiagnostics& out_;
  std::set<std::tuple<std::string, uint32_t, std::string>> said_;
  std::multiset<std::string> errors_by_file_;
  size_t count_ = 0;
};

// Reports about one file, which stop (full()) after kMaxErrorsPerFile errors.
class WfFileReport {
 public:
  WfFileReport(WfReport& report, std::string file) : report_(report), file_(std::move(file)) {}
  const std::string& file() const { return file_; }
  void error(uint32_t offset, const std::string& message);
  void warning(uint32_t offset, const std::string& message);
  bool full() const { return full_; }

 private:
  WfReport& report_;
  std::string file_;
  bool full_ = false;
};

}  // namespace spbd::world
