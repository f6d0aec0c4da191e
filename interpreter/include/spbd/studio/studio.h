// The studio: an HTTP server that puts a Session behind the touch editor's page
// (editor/). It serves the page, a JSON API under /api/ and a stream of the robot's
// state (Server-Sent Events, /api/events); a simulation thread plays the session back in
// real time while something runs. Every change of state is a Session call: the server
// holds the session behind one mutex and decides only when to call it.
//
// Safety: it binds 127.0.0.1 unless told otherwise, refuses requests whose Host or
// Origin is not this machine (unless told otherwise), limits request sizes, reads and
// writes .task files only inside its folder, and saves every acknowledged change of
// the text atomically before it answers.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "spbd/session/session.h"

namespace spbd::studio {

struct Options {
  std::string file;        // the .task file edited; created (empty) if missing
  std::string folder;      // files are read and written only inside it; "": the file's folder
  std::string editor_dir;  // "": the page built into spbd; else serve editor/ from this folder
  std::string host = "127.0.0.1";
  int port = 8080;         // 0: any free port
  bool allow_remote = false;           // any Host and Origin (and a host other than loopback)
  size_t max_request_bytes = size_t{4} << 20;
  double events_per_second = 20;       // of /api/events
};

class Studio {
 public:
  // Loads (or creates) options.file into the session; a failure is in `reply`, and no studio.
  static std::unique_ptr<Studio> open(std::unique_ptr<session::Session> session, Options options,
                                      session::Reply& reply);
  ~Studio();  // stops serving and the simulation thread

  // Binds the address; false, with `error`, when it cannot.
  bool bind(std::string& error);
  int port() const;
  std::string address() const;  // "http://127.0.0.1:8080/"
  // Serves until stop(); the simulation thread runs meanwhile.
  void serve();
  // From any thread (or after serve() returned): ends serve().
  void stop();

  class Impl;

 private:
  explicit Studio(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Whether a request's Host header names this machine ("127.0.0.1:8080", "localhost",
// "[::1]:8080"), and whether an Origin header is this server itself ("http://localhost:8080").
bool local_host(const std::string& host);
bool local_origin(const std::string& origin, int port);

// `relative` (as a page sends it) inside `folder` (absolute, resolved): the resolved
// path; empty, with `error`, when it is absolute, climbs out (.. or a symbolic link) or
// does not end in `extension`.
std::string path_inside(const std::string& folder, const std::string& relative, std::string& error,
                        const std::string& extension = ".task");

}  // namespace spbd::studio
