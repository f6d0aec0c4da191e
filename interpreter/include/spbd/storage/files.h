// Reading source files with clear errors, and saving them atomically (never a lost file).
#pragma once

#include <optional>
#include <string>

namespace spbd::storage {

struct ReadResult {
  std::optional<std::string> text;
  std::string error;  // "cannot read 'x.task': No such file or directory"
};

// Reads a whole file ("-" is standard input). Refuses directories and files larger
// than `max_bytes`, with a message that names the path.
ReadResult read_file(const std::string& path, size_t max_bytes);

// Writes `text` to `path` atomically: a temporary file in the same folder, flushed to
// disk, then renamed over the original (whose permissions it keeps). On failure the
// original is untouched and the message says why; on success the message is empty.
std::string save_atomically(const std::string& path, const std::string& text);

}  // namespace spbd::storage
