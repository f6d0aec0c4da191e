// Who may talk to the studio, and which files it may touch.
#include <algorithm>
#include <filesystem>

#include "spbd/studio/studio.h"

namespace spbd::studio {

namespace {

namespace fs = std::filesystem;

bool loopback_name(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  return name == "127.0.0.1" || name == "localhost" || name == "[::1]";
}

// "localhost:8080" -> {"localhost", "8080"}; "[::1]:80" -> {"[::1]", "80"}; no port: "".
std::pair<std::string, std::string> split_port(const std::string& host) {
  size_t colon = host.rfind(':');
  if (colon == std::string::npos || (host.front() == '[' && host.find(']') > colon)) return {host, ""};
  return {host.substr(0, colon), host.substr(colon + 1)};
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

bool local_host(const std::string& host) {
  if (host.empty()) return false;
  auto [name, port] = split_port(host);
  return loopback_name(name) && (port.empty() || all_digits(port));
}

bool local_origin(const std::string& origin, int port) {
  const std::string scheme = "http://";
  if (origin.compare(0, scheme.size(), scheme) != 0) return false;
  auto [name, given] = split_port(origin.substr(scheme.size()));
  std::string expected = port == 80 ? "" : std::to_string(port);
  return loopback_name(name) && (given == expected || (port == 80 && given == "80"));
}

std::string path_inside(const std::string& folder, const std::string& relative, std::string& error,
                        const std::string& extension) {
  fs::path p(relative);
  if (relative.empty() || p.is_absolute()) return error = "a file of the studio's folder, as a relative path: '" + relative + "'", "";
  for (const fs::path& part : p)
    if (part == "..") return error = "'" + relative + "' climbs out of the studio's folder", "";
  if (p.extension() != extension) return error = "'" + relative + "' is not a " + extension + " file", "";
  std::error_code ec;
  fs::path root = fs::weakly_canonical(folder, ec);
  fs::path resolved = fs::weakly_canonical(root / p, ec);
  if (ec) return error = "cannot resolve '" + relative + "': " + ec.message(), "";
  auto [end, _] = std::mismatch(root.begin(), root.end(), resolved.begin(), resolved.end());
  if (end != root.end()) return error = "'" + relative + "' leads out of the studio's folder", "";
  return resolved.string();
}

}  // namespace spbd::studio
