// dump(): the resolved tree, one line per model and property, with where each was written.
#include "world/worldfile_dump.h"

#include <filesystem>

#include "spbd/world/worldfile.h"

namespace spbd::world {
namespace {

std::string value_text(const WfValue& v) {
  return v.kind == WfValue::Kind::String ? "\"" + v.text + "\"" : v.text;
}

std::string values_text(const WfProperty& p) {
  std::string out;
  for (const auto& v : p.values) out += (out.empty() ? "" : " ") + value_text(v);
  return p.tuple ? "[" + out + "]" : out;
}

std::string name_text(const WfProperty& p) {
  return p.index < 0 ? p.name : p.name + "[" + std::to_string(p.index) + "]";
}

class Dumper {
 public:
  explicit Dumper(const Worldfile& world) : world_(world) {}

  std::string run() {
    out_ += "world " + relative_name(world_, world_.path) + "\n";
    for (const auto& f : world_.files) out_ += "file " + relative_name(world_, f) + "\n";
    for (const auto& g : world_.globals) property(g, 0, false);
    for (const auto& m : world_.models) {
      out_ += "\n";
      entity(m, 0);
    }
    return std::move(out_);
  }

 private:
  std::string at(const std::string& file, uint32_t offset) const {
    return "  @" + relative_name(world_, file) + ":" + std::to_string(world_.line_of(file, offset));
  }

  // "  name value  @file:line", marked when an earlier property of the model hides it.
  void property(const WfProperty& p, size_t indent, bool overridden) {
    out_ += std::string(indent, ' ') + name_text(p) + " " + values_text(p) + at(p.file, p.offset) +
            (overridden ? "  (overridden)" : "") + "\n";
  }

  // "type : define : ... : built-in  @file:line", then its properties and models.
  void entity(const WfEntity& e, size_t indent) {
    std::string lineage;
    for (const auto& t : e.lineage) lineage += (lineage.empty() ? "" : " : ") + t;
    out_ += std::string(indent, ' ') + lineage + at(e.file, e.offset) + "\n";
    for (size_t i = 0; i < e.properties.size(); ++i) property(e.properties[i], indent + 2, hidden(e, i));
    for (const auto& c : e.children) entity(c, indent + 2);
  }

  static bool hidden(const WfEntity& e, size_t i) {
    const WfProperty& p = e.properties[i];
    for (size_t j = 0; j < i; ++j)
      if (e.properties[j].name == p.name && e.properties[j].index == p.index) return true;
    return false;
  }

  const Worldfile& world_;
  std::string out_;
};

}  // namespace

std::string relative_name(const Worldfile& world, const std::string& file) {
  namespace fs = std::filesystem;
  if (world.folder.empty()) return fs::path(file).generic_string();
  fs::path rel =
      fs::path(file).lexically_normal().lexically_relative(fs::path(world.folder).lexically_normal());
  return rel.empty() ? fs::path(file).generic_string() : rel.generic_string();
}

std::string dump(const Worldfile& world) { return Dumper(world).run(); }

}  // namespace spbd::world
