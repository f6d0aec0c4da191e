// An outside program embedding spbd: it checks a task's text, opens a session on a
// world, defines the task, plays it back, and asks what the robot perceives at the end.
// Usage: patrol_once WORLD
#include <cstdio>
#include <string>

#include "spbd/program/program.h"
#include "spbd/session/session.h"
#include "spbd/syntax/format.h"
#include "spbd/syntax/parser.h"

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: patrol_once WORLD\n"), 2;
  const std::string task = "task out_and_back {   forward until movedBy( 1 )\n  turn_left until turnedBy(180) }";

  spbd::syntax::ParseResult parsed = spbd::syntax::parse(task);
  std::optional<std::string> formatted = parsed.tree ? spbd::syntax::format(*parsed.tree) : std::nullopt;
  if (!formatted) return std::fprintf(stderr, "the task does not parse\n"), 1;
  std::printf("%s", formatted->c_str());

  spbd::session::Options options;
  options.world = argv[1];
  spbd::session::Reply opened;
  auto session = spbd::session::Session::open(options, opened);
  if (!session) return std::fprintf(stderr, "%s", opened.text.c_str()), 1;
  spbd::session::Reply r = session->define(*formatted, {});
  if (!r.ok) return std::fprintf(stderr, "%s", r.text.c_str()), 1;
  r = session->begin("out_and_back", {});
  if (r.ok) r = session->advance({});
  std::printf("%s", r.text.c_str());
  std::printf("%s", session->query("orientation(_)", {}).text.c_str());
  return r.ok ? 0 : 1;
}
