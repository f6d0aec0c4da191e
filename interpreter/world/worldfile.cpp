// Reading a worldfile and its includes in Stage's order, then resolving it; the tree's accessors.
#include "spbd/world/worldfile.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>

#include "world/worldfile_defines.h"
#include "world/worldfile_dump.h"
#include "world/worldfile_parser.h"
#include "world/worldfile_report.h"

namespace spbd::world {

namespace fs = std::filesystem;

namespace {

constexpr uintmax_t kMaxFileBytes = uintmax_t{64} << 20;
constexpr size_t kMaxIncludeDepth = 32;

std::vector<uint32_t> line_starts_of(std::string_view text) {
  std::vector<uint32_t> starts{0};
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') starts.push_back(static_cast<uint32_t>(i + 1));
  return starts;
}

// The same file, however it is named (for include cycles and files included twice).
std::string identity_of(const fs::path& p) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(p, ec);
  if (!ec) return canonical.string();
  fs::path absolute = fs::absolute(p, ec);
  return (ec ? p : absolute).lexically_normal().string();
}

bool is_regular(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// Where Stage's FileOpen looks: the path itself, then each STAGEPATH folder (by base name).
std::optional<fs::path> locate(const fs::path& path, std::vector<std::string>& tried) {
  tried.push_back(path.string());
  if (is_regular(path)) return path;
  const char* stagepath = std::getenv("STAGEPATH");
  for (std::string_view rest = stagepath ? stagepath : ""; !rest.empty();) {
    size_t colon = rest.find(':');
    std::string_view dir = rest.substr(0, colon);
    rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
    if (dir.empty()) continue;
    fs::path candidate = fs::path(dir) / path.filename();
    tried.push_back(candidate.string());
    if (is_regular(candidate)) return candidate;
  }
  return std::nullopt;
}

// A file's text, or why it cannot be had (a folder, a device, too big: never read).
std::optional<std::string> load(const fs::path& path, std::string& why) {
  auto fail = [&why](std::string reason) -> std::optional<std::string> {
    why = std::move(reason);
    return std::nullopt;
  };
  std::error_code ec;
  fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) return fail("no such file");
  if (fs::is_directory(status)) return fail("it is a folder");
  if (!fs::is_regular_file(status)) return fail("it is not a regular file");
  uintmax_t size = fs::file_size(path, ec);
  if (ec) return fail(ec.message());
  if (size > kMaxFileBytes)
    return fail(std::to_string(size) + " bytes, more than the 64 MiB a worldfile may have");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(std::strerror(errno));
  std::string text(static_cast<size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  text.resize(static_cast<size_t>(in.gcount()));
  return text;
}

size_t top_level_models(const WfWrittenFile& file) {
  return static_cast<size_t>(std::count_if(file.statements.begin(), file.statements.end(), [](const auto& s) {
    return std::holds_alternative<WfWrittenEntity>(s);
  }));
}

class Reader {
 public:
  Reader(Worldfile& world, WorldDiagnostics& diagnostics)
      : world_(world), diagnostics_(diagnostics), report_(diagnostics) {}

  // The main file; its includes are read from `folder`.
  // False when the file is not a worldfile at all (said once): there is nothing to resolve.
  bool read_main(const std::string& name, std::string text, const std::string& folder) {
    fs::path key = fs::path(name).is_absolute() || folder.empty()
                       ? fs::path(name)
                       : fs::path(folder) / fs::path(name).filename();
    size_t before = diagnostics_.all().size();
    read(name, identity_of(key), folder, std::move(text));
    std::optional<std::string> why = not_a_worldfile(name, before);
    if (!why) return true;
    diagnostics_.drop_from(before);
    report_.error(name, WorldDiagnostic::kWholeFile, "not a Stage worldfile: " + *why);
    return false;
  }

  // A file given as the world that is something else (a README, a task) is said to be
  // so once, not in an error per line: it has as many errors as kNotAWorldfile in its
  // first kFirstLines lines. (Binary data is one error already, where the lexer meets it.)
  std::optional<std::string> not_a_worldfile(const std::string& name, size_t before) const {
    static constexpr int kNotAWorldfile = 5, kFirstLines = 20;
    const WorldDiagnostic* first = nullptr;
    int errors = 0, early = 0;
    for (size_t i = before; i < diagnostics_.all().size(); ++i) {
      const WorldDiagnostic& d = diagnostics_.all()[i];
      if (d.severity != WorldDiagnostic::Severity::Error || d.file != name || d.offset == WorldDiagnostic::kWholeFile) continue;
      ++errors;
      if (!first) first = &d;
      if (world_.line_of(name, d.offset) <= kFirstLines) ++early;
    }
    if (early < kNotAWorldfile) return std::nullopt;
    return std::to_string(errors) + " errors, the first at line " + std::to_string(world_.line_of(name, first->offset)) + ": " +
           first->message;
  }

  void main_unreadable(const std::string& name, const std::string& why) {
    report_.error(name, WorldDiagnostic::kWholeFile, "cannot open world file: " + why);
  }

  // The statements in the order Stage reads them, includes spliced in where they stand.
  void resolve() {
    std::map<std::string, const WfDefine*> all;
    for (const WfStatement* s : statements_)
      if (const auto* d = std::get_if<WfDefine>(s)) all.emplace(d->name, d);
    WfDefines defines(
        report_, [this](const std::string& f, uint32_t o) { return where(f, o); }, std::move(all));
    for (const WfStatement* s : statements_) {
      if (const auto* d = std::get_if<WfDefine>(s))
        defines.add(*d);
      else if (const auto* p = std::get_if<WfProperty>(s))
        add_global(*p);
      else if (const auto* e = std::get_if<WfWrittenEntity>(s))
        if (auto model = defines.instantiate(*e)) world_.models.push_back(std::move(*model));
    }
  }

 private:
  struct Reading {
    std::string key, name;
  };

  std::string where(const std::string& file, uint32_t offset) const {
    return relative_name(world_, file) + ":" + std::to_string(world_.line_of(file, offset));
  }

  void read(const std::string& name, const std::string& key, const std::string& folder, std::string text) {
    world_.files.push_back(name);
    world_.line_starts[name] = line_starts_of(text);
    WfFileReport file_report(report_, name);
    const WfWrittenFile& file = written_.emplace_back(parse_worldfile(text, file_report));
    diagnostics_.keep_text(name, std::move(text));
    read_.emplace(key, top_level_models(file));
    reading_.push_back({key, name});
    for (const WfStatement& s : file.statements) {
      if (const auto* inc = std::get_if<WfInclude>(&s))
        include(*inc, name, folder);
      else
        statements_.push_back(&s);
    }
    reading_.pop_back();
  }

  // include "path": relative to the including file's folder, as Stage reads it.
  void include(const WfInclude& inc, const std::string& from, const std::string& folder) {
    fs::path written(inc.path);
    fs::path path =
        (written.is_absolute() || folder.empty() ? written : fs::path(folder) / written).lexically_normal();
    std::vector<std::string> tried;
    std::optional<fs::path> found = locate(path, tried);
    std::string why;
    std::error_code ec;
    if (!found && fs::exists(path, ec)) {
      load(path, why);
      return report_.error(from, inc.offset, "cannot read include file '" + path.string() + "': " + why);
    }
    if (!found) {
      std::string list;
      for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
      return report_.error(from, inc.offset, "cannot open include file '" + inc.path + "': tried " + list);
    }
    std::string key = identity_of(*found);
    if (cycle(key, from, inc) || read_before(key, from, inc)) return;
    if (reading_.size() >= kMaxIncludeDepth)
      return report_.error(from, inc.offset,
                           "includes nested more than " + std::to_string(kMaxIncludeDepth) + " deep");
    std::optional<std::string> text = load(*found, why);
    if (!text)
      return report_.error(from, inc.offset, "cannot read include file '" + found->string() + "': " + why);
    read(found->string(), key, found->parent_path().string(), std::move(*text));
  }

  bool cycle(const std::string& key, const std::string& from, const WfInclude& inc) {
    auto it = std::find_if(reading_.begin(), reading_.end(), [&](const Reading& r) { return r.key == key; });
    if (it == reading_.end()) return false;
    std::string path;
    for (; it != reading_.end(); ++it) path += fs::path(it->name).filename().string() + " -> ";
    report_.error(from, inc.offset, "include cycle: " + path + fs::path(inc.path).filename().string());
    return true;
  }

  // Stage would read the file again; spbd reads a file once, which differs only if it
  // makes models (Stage would make them twice).
  bool read_before(const std::string& key, const std::string& from, const WfInclude& inc) {
    auto it = read_.find(key);
    if (it == read_.end()) return false;
    if (size_t models = it->second; models > 0)
      report_.warning(from, inc.offset,
                      "'" + inc.path +
                          "' is read already, and only once; Stage would read it again and make its " +
                          std::to_string(models) + " model" + (models == 1 ? "" : "s") + " twice");
    return true;
  }

  // Stage keeps one value per global name: the last one read.
  void add_global(const WfProperty& p) {
    auto& globals = world_.globals;
    auto it = std::find_if(globals.begin(), globals.end(),
                           [&](const WfProperty& g) { return g.name == p.name && g.index == p.index; });
    if (it != globals.end()) {
      report_.warning(p.file, p.offset,
                      "'" + p.name + "' is set again; the last value counts, as in Stage (first set at " +
                          where(it->file, it->offset) + ")");
      globals.erase(it);
    }
    globals.push_back(p);
  }

  Worldfile& world_;
  WorldDiagnostics& diagnostics_;
  WfReport report_;
  std::deque<WfWrittenFile> written_;  // stable: statements_ points into it
  std::vector<const WfStatement*> statements_;
  std::vector<Reading> reading_;        // the include chain being read
  std::map<std::string, size_t> read_;  // file read -> its top-level models
};

}  // namespace

Worldfile read_worldfile(const std::string& path, WorldDiagnostics& diagnostics) {
  Worldfile world;
  world.path = path;
  Reader reader(world, diagnostics);
  std::vector<std::string> tried;
  std::optional<fs::path> found = locate(fs::path(path), tried);
  std::string why;
  std::optional<std::string> text = load(found ? *found : fs::path(path), why);
  if (!text) {
    world.folder = fs::path(path).parent_path().string();
    reader.main_unreadable(path, why);
    return world;
  }
  world.folder = found->parent_path().string();
  if (reader.read_main(path, std::move(*text), world.folder)) reader.resolve();
  return world;
}

Worldfile read_worldfile_text(const std::string& name, std::string text, const std::string& folder,
                              WorldDiagnostics& diagnostics) {
  Worldfile world;
  world.path = name;
  world.folder = folder;
  Reader reader(world, diagnostics);
  if (reader.read_main(name, std::move(text), folder)) reader.resolve();
  return world;
}

bool WfEntity::is_a(std::string_view type_name) const {
  return type == type_name || std::find(lineage.begin(), lineage.end(), type_name) != lineage.end();
}

const WfProperty* WfEntity::find(std::string_view name, int index) const {
  for (const auto& p : properties)
    if (p.name == name && p.index == index) return &p;
  return nullptr;
}

const WfProperty* Worldfile::global(std::string_view name) const {
  for (const auto& p : globals)
    if (p.name == name && p.index == -1) return &p;
  return nullptr;
}

uint32_t Worldfile::line_of(const std::string& file, uint32_t offset) const {
  auto it = line_starts.find(file);
  if (it == line_starts.end()) return 0;
  return static_cast<uint32_t>(std::upper_bound(it->second.begin(), it->second.end(), offset) -
                               it->second.begin());
}

}  // namespace spbd::world
