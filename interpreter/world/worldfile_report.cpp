// The diagnostics of one worldfile load: repeats dropped, floods cut short.
#include "world/worldfile_report.h"

namespace spbd::world {

void WfReport::error(const std::string& file, uint32_t offset, const std::string& message) {
  add(true, file, offset, message);
}

void WfReport::warning(const std::string& file, uint32_t offset, const std::string& message) {
  add(false, file, offset, message);
}

size_t WfReport::errors_in(const std::string& file) const { return errors_by_file_.count(file); }

// A define used many times would say the same thing at the same place each time.
void WfReport::add(bool error, const std::string& file, uint32_t offset, const std::string& message) {
  if (!said_.emplace(file, offset, message).second) return;
  if (error) errors_by_file_.insert(file);
  ++count_;
  if (count_ > kMaxDiagnostics) return;
  if (count_ == kMaxDiagnostics) {
    out_.error(file, WorldDiagnostic::kWholeFile,
               "too many problems (" + std::to_string(kMaxDiagnostics) + "); the rest are not shown");
    return;
  }
  if (error)
    out_.error(file, offset, message);
  else
    out_.warning(file, offset, message);
}

void WfFileReport::error(uint32_t offset, const std::string& message) {
  if (full_) return;
  report_.error(file_, offset, message);
  if (report_.errors_in(file_) >= WfReport::kMaxErrorsPerFile) {
    report_.error(file_, WorldDiagnostic::kWholeFile, "too many errors; the rest of this file is not read");
    full_ = true;
  }
}

void WfFileReport::warning(uint32_t offset, const std::string& message) {
  if (!full_) report_.warning(file_, offset, message);
}

}  // namespace spbd::world
