// ROS map_server maps: a small reader of the flat YAML they use, then map_server's pixel rules.
#include "spbd/world/ros_map.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string_view>
#include <vector>

#include "spbd/syntax/diagnostic.h"
#include "spbd/world/bitmap.h"

namespace spbd::world {
namespace {

constexpr size_t kMaxYamlBytes = size_t{1} << 20;

// A scalar as written: its text (quotes removed, escapes resolved) and where it starts.
struct Scalar {
  std::string text;
  uint32_t offset = 0;
};

// One `key: value` line. The value is one scalar, a list of them, or nothing.
struct Entry {
  std::string key;
  uint32_t key_offset = 0;
  bool list = false;
  std::vector<Scalar> items;
  uint32_t value_offset() const { return items.empty() ? key_offset : items.front().offset; }
};

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// For a parse that has reported its error: `return nothing(fail(at, "..."))`.
std::nullopt_t nothing(bool) { return std::nullopt; }

// The flat YAML of map files: `key: value` lines, `#` comments, plain, 'single' or
// "double" quoted scalars, [a, b] lists or "- item" lines under a key with no value.
// Each bad line is one error; the lines around it are still read.
class YamlReader {
 public:
  YamlReader(const std::string& file, std::string_view text, WorldDiagnostics& diagnostics)
      : file_(file), text_(text), diagnostics_(diagnostics) {}
  std::vector<Entry> read();

 private:
  void line(size_t begin, size_t end);
  bool printable(size_t begin, size_t end);
  bool document_marker(size_t begin, size_t end);
  bool key_value(size_t at, size_t end);
  bool value(Entry& entry, size_t at, size_t end);
  bool flow_list(Entry& entry, size_t at, size_t end);
  bool block_item(size_t at, size_t end);
  std::optional<size_t> scalar(size_t at, size_t end, bool in_list, Scalar& out);
  std::optional<size_t> quoted(size_t at, size_t end, Scalar& out);
  std::optional<size_t> escape(size_t at, size_t end, std::string& out);
  size_t key_colon(size_t at, size_t end) const;
  size_t skip_blanks(size_t at, size_t end) const;
  bool rest_is_blank(size_t at, size_t end) const;
  bool fail(size_t at, const std::string& message);
  size_t line_number(size_t offset) const;

  const std::string& file_;
  std::string_view text_;
  WorldDiagnostics& diagnostics_;
  std::vector<Entry> entries_;
  bool open_block_ = false;  // the last key had no value: "- item" lines may follow
  bool done_ = false;        // the document has ended
};

std::vector<Entry> YamlReader::read() {
  size_t begin = text_.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a UTF-8 byte order mark
  while (!done_) {
    size_t newline = text_.find('\n', begin);
    size_t end = newline == std::string_view::npos ? text_.size() : newline;
    line(begin, end > begin && text_[end - 1] == '\r' ? end - 1 : end);
    if (newline == std::string_view::npos) break;
    begin = newline + 1;
  }
  return std::move(entries_);
}

bool YamlReader::fail(size_t at, const std::string& message) {
  diagnostics_.error(file_, static_cast<uint32_t>(at), message);
  return false;
}

size_t YamlReader::line_number(size_t offset) const {
  return 1 + static_cast<size_t>(std::count(text_.begin(), text_.begin() + static_cast<ptrdiff_t>(offset), '\n'));
}

size_t YamlReader::skip_blanks(size_t at, size_t end) const {
  while (at < end && is_blank(text_[at])) ++at;
  return at;
}

bool YamlReader::rest_is_blank(size_t at, size_t end) const {
  at = skip_blanks(at, end);
  return at == end || text_[at] == '#';
}

// False, after an error, if the line holds a control character.
bool YamlReader::printable(size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i) {
    unsigned char c = static_cast<unsigned char>(text_[i]);
    if ((c < 0x20 && c != '\t') || c == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      return fail(i, std::string("a control character (") + hex + ") cannot appear in a map file");
    }
  }
  return true;
}

// "---" starts a document, "..." ends one; map_server reads the first document only.
bool YamlReader::document_marker(size_t begin, size_t end) {
  std::string_view start = text_.substr(begin, std::min<size_t>(3, end - begin));
  bool alone = end - begin == 3 || (end - begin > 3 && is_blank(text_[begin + 3]));
  if (!alone || (start != "---" && start != "...")) return false;
  if (start == "---" && !entries_.empty())
    diagnostics_.warning(file_, static_cast<uint32_t>(begin),
                         "a second YAML document: map_server reads the first only");
  done_ = start == "..." || !entries_.empty();
  return true;
}

void YamlReader::line(size_t begin, size_t end) {
  if (!printable(begin, end)) return;
  size_t at = skip_blanks(begin, end);
  if (at == end || text_[at] == '#' || document_marker(begin, end)) return;
  if (text_[at] == '-' && (at + 1 == end || is_blank(text_[at + 1]))) {
    block_item(at, end);
    return;
  }
  open_block_ = false;
  if (at != begin) {
    fail(at, "unexpected indentation: a map file has one 'key: value' a line");
    return;
  }
  key_value(at, end);
}

// The ':' that ends a plain key: one followed by a blank or the end of the line.
size_t YamlReader::key_colon(size_t at, size_t end) const {
  for (size_t i = at; i < end; ++i) {
    if (text_[i] == '#' && i > at && is_blank(text_[i - 1])) break;
    if (text_[i] == ':' && (i + 1 == end || is_blank(text_[i + 1]))) return i;
  }
  return std::string_view::npos;
}

bool YamlReader::key_value(size_t at, size_t end) {
  Entry entry;
  entry.key_offset = static_cast<uint32_t>(at);
  size_t colon;
  if (text_[at] == '"' || text_[at] == '\'') {
    Scalar key;
    auto after = quoted(at, end, key);
    if (!after) return false;
    entry.key = key.text;
    colon = skip_blanks(*after, end);
    if (colon == end || text_[colon] != ':') return fail(colon, "expected ':' after the key");
    if (colon + 1 < end && !is_blank(text_[colon + 1])) return fail(colon + 1, "expected a space after ':'");
  } else {
    colon = key_colon(at, end);
    if (colon == std::string_view::npos) return fail(at, "expected 'key: value'");
    if (colon == at) return fail(at, "expected a key before ':'");
    size_t stop = colon;
    while (is_blank(text_[stop - 1])) --stop;
    entry.key = std::string(text_.substr(at, stop - at));
  }
  for (const Entry& e : entries_)
    if (e.key == entry.key)
      return fail(
          at, "duplicate key '" + entry.key + "' (first on line " + std::to_string(line_number(e.key_offset)) + ")");
  if (!value(entry, skip_blanks(colon + 1, end), end)) return false;
  entries_.push_back(std::move(entry));
  return true;
}

bool YamlReader::value(Entry& entry, size_t at, size_t end) {
  if (at == end || text_[at] == '#') {
    open_block_ = true;  // "- item" lines may follow
    return true;
  }
  char c = text_[at];
  if (c == '[') return flow_list(entry, at, end);
  if (c == '{') return fail(at, "inline maps ('{ ... }') are not supported in a map file");
  if (c == '|' || c == '>') return fail(at, "block scalars ('|', '>') are not supported in a map file");
  if (c == '&' || c == '*' || c == '!') return fail(at, "anchors, aliases and tags are not supported in a map file");
  Scalar s;
  auto after = scalar(at, end, false, s);
  if (!after) return false;
  if (!rest_is_blank(*after, end)) return fail(skip_blanks(*after, end), "unexpected text after the value");
  entry.items.push_back(std::move(s));
  return true;
}

// [a, b, c] on one line (a comma may follow the last item).
bool YamlReader::flow_list(Entry& entry, size_t at, size_t end) {
  entry.list = true;
  size_t i = skip_blanks(at + 1, end);
  while (i == end || text_[i] != ']') {  // an item, then ',' or ']'
    if (i == end || text_[i] == '#') return fail(at, "this list is not closed on its line");
    if (text_[i] == '[' || text_[i] == '{') return fail(i, "nested lists and maps are not supported in a map file");
    Scalar s;
    auto after = scalar(i, end, true, s);
    if (!after) return false;
    if (*after == i) return fail(i, "an empty item in the list");
    entry.items.push_back(std::move(s));
    i = skip_blanks(*after, end);
    if (i < end && text_[i] == ',')
      i = skip_blanks(i + 1, end);
    else if (i == end || text_[i] == '#')
      return fail(at, "this list is not closed on its line");
    else if (text_[i] != ']')
      return fail(i, "expected ',' or ']' in the list");
  }
  if (rest_is_blank(i + 1, end)) return true;
  return fail(skip_blanks(i + 1, end), "unexpected text after the list");
}

// "- item" under a key that had no value.
bool YamlReader::block_item(size_t at, size_t end) {
  if (!open_block_ || entries_.empty()) return fail(at, "a list item ('- ...') outside a list");
  size_t i = skip_blanks(at + 1, end);
  if (i == end || text_[i] == '#') return fail(at, "an empty list item");
  bool nested_item = text_[i] == '-' && (i + 1 == end || is_blank(text_[i + 1]));
  if (text_[i] == '[' || text_[i] == '{' || nested_item)
    return fail(i, "nested lists and maps are not supported in a map file");
  Scalar s;
  auto after = scalar(i, end, false, s);
  if (!after) return false;
  if (!rest_is_blank(*after, end)) return fail(skip_blanks(*after, end), "unexpected text after the list item");
  entries_.back().list = true;
  entries_.back().items.push_back(std::move(s));
  return true;
}

// A plain or quoted scalar at `at`; the offset after it.
std::optional<size_t> YamlReader::scalar(size_t at, size_t end, bool in_list, Scalar& out) {
  out.offset = static_cast<uint32_t>(at);
  if (text_[at] == '"' || text_[at] == '\'') return quoted(at, end, out);
  if (text_[at] == '@' || text_[at] == '`')
    return nothing(fail(at, "a plain value cannot start with '@' or '`'; quote it"));
  size_t i = at;
  for (; i < end; ++i) {
    char c = text_[i];
    if (c == '#' && i > at && is_blank(text_[i - 1])) break;
    if (in_list && (c == ',' || c == ']' || c == '[' || c == '{' || c == '}')) break;
    bool value_colon = c == ':' && (i + 1 == end || is_blank(text_[i + 1]) ||
                                    (in_list && (text_[i + 1] == ',' || text_[i + 1] == ']')));
    if (value_colon) return nothing(fail(i, "': ' cannot appear in a plain value; quote the value"));
  }
  size_t stop = i;
  while (stop > at && is_blank(text_[stop - 1])) --stop;
  out.text = std::string(text_.substr(at, stop - at));
  return i;
}

std::optional<size_t> YamlReader::quoted(size_t at, size_t end, Scalar& out) {
  char quote = text_[at];
  std::string text;
  for (size_t i = at + 1; i < end;) {
    char c = text_[i];
    if (c == quote && quote == '\'' && i + 1 < end && text_[i + 1] == '\'') {
      text += '\'', i += 2;  // '' is a quote inside '...'
    } else if (c == quote) {
      out.text = std::move(text);
      return i + 1;
    } else if (c == '\\' && quote == '"') {
      auto next = escape(i, end, text);
      if (!next) return std::nullopt;
      i = *next;
    } else {
      text += c, ++i;
    }
  }
  return nothing(fail(at, "this quoted string is not closed on its line"));
}

void append_utf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | cp >> 6), out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | cp >> 12), out += static_cast<char>(0x80 | (cp >> 6 & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | cp >> 18), out += static_cast<char>(0x80 | (cp >> 12 & 0x3F));
    out += static_cast<char>(0x80 | (cp >> 6 & 0x3F)), out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// A backslash escape in a "..." string: the offset after it.
std::optional<size_t> YamlReader::escape(size_t at, size_t end, std::string& out) {
  if (at + 1 == end) return nothing(fail(at, "this quoted string is not closed on its line"));
  char c = text_[at + 1];
  constexpr std::string_view from = "\\\"/ \tntr", to = "\\\"/ \t\n\t\r";
  if (size_t k = from.find(c); k != std::string_view::npos) {
    out += to[k];
    return at + 2;
  }
  size_t digits = c == 'x' ? 2 : c == 'u' ? 4 : c == 'U' ? 8 : 0;
  if (digits == 0) return nothing(fail(at, std::string("unknown escape '\\") + c + "'"));
  uint32_t cp = 0;
  auto [p, ec] = std::from_chars(text_.data() + at + 2, text_.data() + std::min(end, at + 2 + digits), cp, 16);
  bool whole = ec == std::errc() && p == text_.data() + at + 2 + digits;
  if (!whole || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
    return fail(at, std::string("'\\") + c + "' needs " + std::to_string(digits) + " hex digits of a character"),
           std::nullopt;
  append_utf8(out, cp);
  return at + 2 + digits;
}

// The checked contents of a map file.
enum class Mode { Trinary, Scale, Raw };

struct MapSpec {
  std::string image;
  uint32_t image_offset = 0;
  double resolution = 0;
  double origin[3] = {0, 0, 0};
  bool negate = false;
  double occupied_thresh = 0, free_thresh = 0;
  Mode mode = Mode::Trinary;
};

const std::vector<std::string_view> kKeys = {"image",           "resolution",  "origin", "negate",
                                             "occupied_thresh", "free_thresh", "mode"};

// The YAML entries checked against map_server's reading of them (map_server/src/main.cpp).
class SpecReader {
 public:
  SpecReader(const std::string& file, const std::vector<Entry>& entries, WorldDiagnostics& diagnostics)
      : file_(file), entries_(entries), diagnostics_(diagnostics) {}
  std::optional<MapSpec> read();

 private:
  const Entry* find(std::string_view key) const;
  const Entry* required(std::string_view key);
  const Scalar* single(const Entry& entry);
  std::optional<double> number(const Scalar& s, const std::string& what);
  void read_image(MapSpec& spec);
  void read_resolution(MapSpec& spec);
  void read_origin(MapSpec& spec);
  void read_negate(MapSpec& spec);
  void read_thresholds(MapSpec& spec);
  void read_mode(MapSpec& spec);
  void warn_unknown_keys();
  void error(uint32_t at, const std::string& message) {
    diagnostics_.error(file_, at, message);
    ok_ = false;
  }

  const std::string& file_;
  const std::vector<Entry>& entries_;
  WorldDiagnostics& diagnostics_;
  bool ok_ = true;
};

std::optional<MapSpec> SpecReader::read() {
  MapSpec spec;
  read_image(spec);
  read_resolution(spec);
  read_origin(spec);
  read_negate(spec);
  read_thresholds(spec);
  read_mode(spec);
  warn_unknown_keys();
  if (!ok_) return std::nullopt;
  return spec;
}

const Entry* SpecReader::find(std::string_view key) const {
  for (const Entry& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

const Entry* SpecReader::required(std::string_view key) {
  const Entry* e = find(key);
  if (!e)
    error(0, "missing key '" + std::string(key) +
                 "' (map_server needs image, resolution, origin, negate, occupied_thresh and free_thresh)");
  return e;
}

const Scalar* SpecReader::single(const Entry& entry) {
  if (entry.list) {
    error(entry.value_offset(), entry.key + " must be a single value, not a list");
    return nullptr;
  }
  if (entry.items.empty()) {
    error(entry.key_offset, entry.key + " has no value");
    return nullptr;
  }
  return &entry.items.front();
}

// YAML's numbers: decimal, with an exponent or not; .inf and .nan (refused later as not finite).
std::optional<double> parse_number(std::string_view t) {
  for (std::string_view word : {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"})
    if (t == word) return INFINITY;
  for (std::string_view word : {"-.inf", "-.Inf", "-.INF"})
    if (t == word) return -INFINITY;
  for (std::string_view word : {".nan", ".NaN", ".NAN"})
    if (t == word) return NAN;
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty() || t[0] == '+' || t.find_first_not_of("0123456789+-.eE") != std::string_view::npos) return std::nullopt;
  double v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  return v;
}

std::optional<double> SpecReader::number(const Scalar& s, const std::string& what) {
  auto v = parse_number(s.text);
  if (!v) {
    error(s.offset, what + " must be a number, got '" + s.text + "'");
  } else if (!std::isfinite(*v)) {
    error(s.offset, what + " must be finite, got '" + s.text + "'");
    v.reset();
  }
  return v;
}

void SpecReader::read_image(MapSpec& spec) {
  const Entry* e = required("image");
  const Scalar* s = e ? single(*e) : nullptr;
  if (!s) return;
  if (s->text.empty()) return error(s->offset, "image must name the image file (map_server refuses an empty one)");
  if (s->text.find('\0') != std::string::npos) return error(s->offset, "image cannot contain a NUL character");
  spec.image = s->text;
  spec.image_offset = s->offset;
}

void SpecReader::read_resolution(MapSpec& spec) {
  const Entry* e = required("resolution");
  const Scalar* s = e ? single(*e) : nullptr;
  auto v = s ? number(*s, "resolution") : std::nullopt;
  if (v && !(*v > 0)) error(s->offset, "resolution must be positive (metres a pixel), got '" + s->text + "'");
  if (v) spec.resolution = *v;
}

void SpecReader::read_origin(MapSpec& spec) {
  const Entry* e = required("origin");
  if (!e) return;
  if (!e->list || e->items.size() != 3)
    return error(e->value_offset(), "origin must be a list of three numbers, [x, y, yaw]");
  const char* names[] = {"origin's x", "origin's y", "origin's yaw"};
  for (int i = 0; i < 3; ++i) {
    auto v = number(e->items[static_cast<size_t>(i)], names[i]);
    if (v) spec.origin[i] = *v;
  }
  if (spec.origin[2] != 0)
    diagnostics_.warning(file_, e->items[2].offset,
                         "a rotated map (yaw " + e->items[2].text +
                             ") is not supported: the map is used unrotated, "
                             "as most of ROS uses it");
}

void SpecReader::read_negate(MapSpec& spec) {
  const Entry* e = required("negate");
  const Scalar* s = e ? single(*e) : nullptr;
  if (!s) return;
  const std::string& t = s->text;
  long long v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc() && p == t.data() + t.size())
    spec.negate = v != 0;
  else if (t == "true" || t == "True" || t == "TRUE")
    spec.negate = true;
  else if (t == "false" || t == "False" || t == "FALSE")
    spec.negate = false;
  else
    error(s->offset, "negate must be 0 or 1 (or true or false), got '" + t + "'");
}

void SpecReader::read_thresholds(MapSpec& spec) {
  for (const char* key : {"occupied_thresh", "free_thresh"}) {
    const Entry* e = required(key);
    const Scalar* s = e ? single(*e) : nullptr;
    auto v = s ? number(*s, key) : std::nullopt;
    if (!v) continue;
    (std::string_view(key) == "free_thresh" ? spec.free_thresh : spec.occupied_thresh) = *v;
    if (*v < 0 || *v > 1)
      diagnostics_.warning(file_, s->offset, std::string(key) + " is a probability, between 0 and 1; got " + s->text);
  }
}

void SpecReader::read_mode(MapSpec& spec) {
  const Entry* e = find("mode");
  const Scalar* s = e ? single(*e) : nullptr;
  if (!s) return;
  if (s->text == "trinary")
    spec.mode = Mode::Trinary;
  else if (s->text == "scale")
    spec.mode = Mode::Scale;
  else if (s->text == "raw")
    spec.mode = Mode::Raw;
  else
    error(s->offset, "mode must be trinary, scale or raw, got '" + s->text + "'");
}

void SpecReader::warn_unknown_keys() {
  for (const Entry& e : entries_) {
    if (std::find(kKeys.begin(), kKeys.end(), e.key) != kKeys.end()) continue;
    std::string message = "unknown key '" + e.key + "' (map_server ignores it)";
    std::string_view near = syntax::closest_word(e.key, kKeys);
    if (!near.empty()) message += "; did you mean '" + std::string(near) + "'?";
    diagnostics_.warning(file_, e.key_offset, message);
  }
}

// map_server's image_loader.cpp, reduced to the one question spbd's binary grid asks: would
// map_server publish 0 (free) for this pixel?
bool map_server_free(const uint8_t* pixel, int channels, const MapSpec& spec) {
  // Alpha is averaged in in trinary mode (map_server keeps that for old maps), not otherwise.
  int averaged = spec.mode == Mode::Trinary || channels != 4 ? channels : channels - 1;
  int sum = 0;
  for (int k = 0; k < averaged; ++k) sum += pixel[k];
  double average = sum / static_cast<double>(averaged);
  if (spec.negate) average = 255 - average;
  if (spec.mode == Mode::Raw) return average < 1;  // the value itself is published: 0 is free
  double p = (255 - average) / 255.0;
  return !(p > spec.occupied_thresh) && p < spec.free_thresh;
}

// Relative to the YAML file's folder unless absolute (map_server: dirname(yaml) + '/' + image).
std::string resolve_image(const std::string& yaml_path, const std::string& image) {
  if (image[0] == '/') return image;
  std::filesystem::path folder = std::filesystem::path(yaml_path).parent_path();
  return folder.empty() ? image : (folder / image).string();
}

OccupancyGrid grid_of(const MapImage& image, const MapSpec& spec) {
  OccupancyGrid grid(image.width, image.height, spec.resolution, spec.origin[0], spec.origin[1]);
  for (int y = 0; y < image.height; ++y)  // the image's top row is the grid's highest
    for (int x = 0; x < image.width; ++x)
      if (!map_server_free(image.pixel(x, y), image.channels, spec)) grid.set_occupied(x, image.height - 1 - y, true);
  return grid;
}

}  // namespace

std::optional<RosMap> load_ros_map(const std::string& yaml_path, WorldDiagnostics& diagnostics) {
  std::string why;
  auto text = detail::read_file(yaml_path, kMaxYamlBytes, why);
  if (!text) {
    diagnostics.error(yaml_path, WorldDiagnostic::kWholeFile, "cannot read the map file: " + why);
    return std::nullopt;
  }
  diagnostics.keep_text(yaml_path, *text);
  size_t first = diagnostics.all().size();
  std::vector<Entry> entries = YamlReader(yaml_path, *text, diagnostics).read();
  auto spec = SpecReader(yaml_path, entries, diagnostics).read();
  bool bad_lines = std::any_of(diagnostics.all().begin() + static_cast<ptrdiff_t>(first), diagnostics.all().end(),
                               [](const WorldDiagnostic& d) { return d.severity == WorldDiagnostic::Severity::Error; });
  if (!spec || bad_lines) return std::nullopt;
  std::string image_path = resolve_image(yaml_path, spec->image);
  auto image = read_map_image(image_path, yaml_path, spec->image_offset, diagnostics);
  if (!image) return std::nullopt;
  return RosMap{grid_of(*image, *spec), image_path};
}

}  // namespace spbd::world
