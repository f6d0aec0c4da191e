// Map images read (PNM here, PNG with libpng) and rasterised the way Stage places them.
#include "spbd/world/bitmap.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <string_view>

#include "world/png.h"

namespace spbd::world {
namespace {

// Records why nothing is returned: `return nothing(why, "...")`, `return no(why, "...")`.
std::nullopt_t nothing(std::string& why, std::string message) {
  why = std::move(message);
  return std::nullopt;
}

bool no(std::string& why, std::string message) {
  why = std::move(message);
  return false;
}

}  // namespace

namespace detail {

std::optional<std::string> read_file(const std::string& path, size_t limit, std::string& why) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return nothing(why, std::strerror(ENOENT));
  if (!std::filesystem::is_regular_file(path, ec)) return nothing(why, "it is not a regular file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return nothing(why, std::strerror(errno));
  std::string bytes;
  char buffer[1 << 16];
  for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, f.get())) > 0;) {
    if (bytes.size() + n > limit) return nothing(why, "it is larger than " + std::to_string(limit >> 20) + " MiB");
    bytes.append(buffer, n);
  }
  if (std::ferror(f.get())) return nothing(why, "reading it failed");
  return bytes;
}

}  // namespace detail

namespace {

constexpr size_t kMaxImageFileBytes = size_t{512} << 20;
constexpr double kTolerance = 1e-6;  // in cells: room for rounding, not geometry

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

uint32_t byte_at(std::string_view b, size_t i) { return static_cast<unsigned char>(b[i]); }
uint32_t be16(std::string_view b, size_t i) { return byte_at(b, i) << 8 | byte_at(b, i + 1); }
uint32_t be32(std::string_view b, size_t i) { return be16(b, i) << 16 | be16(b, i + 2); }
uint32_t le16(std::string_view b, size_t i) { return byte_at(b, i + 1) << 8 | byte_at(b, i); }
uint32_t le32(std::string_view b, size_t i) { return le16(b, i + 2) << 16 | le16(b, i); }

struct Extent {
  uint64_t width = 0, height = 0;
};

// A JPEG's size from its first frame header (SOFn), walking the marker segments.
std::optional<Extent> jpeg_extent(std::string_view b) {
  for (size_t i = 2; i + 9 <= b.size();) {
    uint32_t marker = byte_at(b, i + 1);
    if (byte_at(b, i) != 0xFF) return std::nullopt;
    if (marker == 0xFF || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) {
      i += marker == 0xFF ? 1 : 2;  // fill bytes and markers without a length
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) return std::nullopt;  // no frame header before the data
    bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) return Extent{be16(b, i + 7), be16(b, i + 5)};
    i += 2 + be16(b, i + 2);
  }
  return std::nullopt;
}

// The size an image's header declares (PNG, BMP, JPEG), to refuse huge ones before decoding.
std::optional<Extent> declared_extent(std::string_view b) {
  if (b.size() >= 24 && b.substr(0, 8) == "\x89PNG\r\n\x1a\n" && b.substr(12, 4) == "IHDR")
    return Extent{be32(b, 16), be32(b, 20)};
  if (b.size() >= 26 && b.substr(0, 2) == "BM") {
    if (le32(b, 14) == 12) return Extent{le16(b, 18), le16(b, 20)};  // OS/2 header
    auto magnitude = [](uint32_t v) {
      return static_cast<uint64_t>(std::abs(static_cast<int64_t>(static_cast<int32_t>(v))));
    };
    return Extent{magnitude(le32(b, 18)), magnitude(le32(b, 22))};
  }
  if (b.size() >= 4 && byte_at(b, 0) == 0xFF && byte_at(b, 1) == 0xD8) return jpeg_extent(b);
  return std::nullopt;
}

bool too_large(Extent e) { return e.width > (1u << 30) || e.height > (1u << 30) || e.width * e.height > kMaxMapPixels; }

std::string extent_text(Extent e) { return std::to_string(e.width) + " x " + std::to_string(e.height); }

// PNM (netpbm): P1/P4 bitmaps, P2/P5 greymaps, P3/P6 pixmaps; ASCII or binary.
class PnmReader {
 public:
  explicit PnmReader(std::string_view bytes) : b_(bytes), kind_(bytes[1] - '0') {}
  // The header; false and `why` if it is broken.
  bool header(std::string& why);
  Extent extent() const { return {width_, height_}; }
  std::optional<MapImage> raster(std::string& why);

 private:
  bool skip_space();
  bool number(uint32_t& out, const char* what, std::string& why);
  bool ascii() const { return kind_ <= 3; }
  int channels() const { return kind_ == 3 || kind_ == 6 ? 3 : 1; }
  bool sample(uint32_t& out, std::string& why);
  uint8_t scaled(uint32_t v) const { return static_cast<uint8_t>(v * 255 / maxval_); }

  std::string_view b_;
  int kind_;
  size_t pos_ = 2;
  uint32_t width_ = 0, height_ = 0, maxval_ = 1;
};

// Whitespace and '#' comments (to the end of the line); false at the end of the data.
bool PnmReader::skip_space() {
  while (pos_ < b_.size()) {
    char c = b_[pos_];
    if (c == '#') {
      while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
      ++pos_;
    } else {
      return true;
    }
  }
  return false;
}

bool PnmReader::number(uint32_t& out, const char* what, std::string& why) {
  if (!skip_space()) return no(why, std::string("the data ends before the ") + what);
  uint64_t v = 0;
  size_t start = pos_;
  for (; pos_ < b_.size() && b_[pos_] >= '0' && b_[pos_] <= '9'; ++pos_) {
    v = v * 10 + static_cast<uint64_t>(b_[pos_] - '0');
    if (v > UINT32_MAX) return no(why, std::string("the ") + what + " is too large");
  }
  if (pos_ == start) return no(why, std::string("expected the ") + what + " (a number)");
  out = static_cast<uint32_t>(v);
  return true;
}

bool PnmReader::header(std::string& why) {
  if (!number(width_, "width", why) || !number(height_, "height", why)) return false;
  if (width_ == 0 || height_ == 0) return no(why, "the width and height must be positive");
  if (kind_ != 1 && kind_ != 4) {
    if (!number(maxval_, "maximum value", why)) return false;
    if (maxval_ == 0 || maxval_ > 65535) return no(why, "the maximum value must be 1 to 65535");
  }
  if (ascii()) return true;
  // A binary raster follows exactly one whitespace byte.
  if (pos_ >= b_.size()) return no(why, "the data ends before the pixels");
  if (std::string_view(" \t\n\r\v\f").find(b_[pos_]) == std::string_view::npos)
    return no(why, "expected a space or a line break before the pixels");
  ++pos_;
  return true;
}

bool PnmReader::sample(uint32_t& out, std::string& why) {
  if (kind_ == 1) {  // bitmap digits need no separators
    if (!skip_space() || (b_[pos_] != '0' && b_[pos_] != '1')) return no(why, "expected a 0 or 1 for each pixel");
    out = b_[pos_++] == '1' ? 0 : 255;  // 1 is black
    return true;
  }
  if (ascii()) {
    if (!number(out, "next sample", why)) return false;
  } else if (maxval_ < 256) {
    out = byte_at(b_, pos_++);
  } else {
    out = be16(b_, pos_), pos_ += 2;
  }
  if (out > maxval_) return no(why, "a sample (" + std::to_string(out) + ") exceeds the maximum value");
  out = scaled(out);
  return true;
}

std::optional<MapImage> PnmReader::raster(std::string& why) {
  MapImage image{static_cast<int>(width_), static_cast<int>(height_), channels(), {}};
  size_t count = static_cast<size_t>(width_) * height_ * static_cast<size_t>(channels());
  if (kind_ == 4) {
    size_t row = (width_ + 7) / 8;
    if (b_.size() - pos_ < row * height_) return nothing(why, "the pixel data ends early");
    image.samples.reserve(count);
    for (size_t y = 0; y < height_; ++y)
      for (size_t x = 0; x < width_; ++x)
        image.samples.push_back((byte_at(b_, pos_ + y * row + x / 8) >> (7 - x % 8) & 1) ? 0 : 255);
    return image;
  }
  // Each ASCII sample takes a character at least, and a separator unless it is a bit.
  size_t least = ascii() ? (kind_ == 1 ? count : 2 * count - 1) : count * (maxval_ < 256 ? 1 : 2);
  if (b_.size() - pos_ < least) return nothing(why, "the pixel data ends early");
  image.samples.resize(count);
  for (uint8_t& s : image.samples) {
    uint32_t v;
    if (!sample(v, why)) return std::nullopt;
    s = static_cast<uint8_t>(v);
  }
  return image;
}

std::optional<MapImage> decode(std::string_view bytes, std::string& why) {
  if (bytes.empty()) return nothing(why, "it is empty");
  bool pnm = bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6';
  if (!pnm) {
    auto declared = declared_extent(bytes);
    if (declared && too_large(*declared))
      return nothing(why, "it is " + extent_text(*declared) + " pixels, more than spbd loads");
    if (bytes.size() >= 8 && bytes.substr(0, 8) == "\x89PNG\r\n\x1a\n") return detail::decode_png(bytes, why);
    return nothing(why, "it is not an image spbd reads (PNG, or PNM: PGM, PPM, PBM)");
  }
  PnmReader pnm_reader(bytes);
  if (!pnm_reader.header(why)) return nothing(why, "it is not a valid PNM image: " + why);
  if (too_large(pnm_reader.extent()))
    return nothing(why, "it is " + extent_text(pnm_reader.extent()) + " pixels, more than spbd loads");
  auto image = pnm_reader.raster(why);
  if (!image) why = "it is not a valid PNM image: " + why;
  return image;
}

}  // namespace

std::optional<MapImage> read_map_image(const std::string& path, const std::string& where_file, uint32_t where_offset,
                                       WorldDiagnostics& diagnostics) {
  std::string why;
  auto bytes = detail::read_file(path, kMaxImageFileBytes, why);
  if (!bytes) {
    diagnostics.error(where_file, where_offset, "cannot read the image '" + path + "': " + why);
    return std::nullopt;
  }
  auto image = decode(*bytes, why);
  if (!image) diagnostics.error(where_file, where_offset, "cannot load the image '" + path + "': " + why);
  return image;
}

namespace {

// The cells [lo, hi] along one axis that [a, b] (in cell units) overlaps by more than the
// tolerance; an interval thinner than that takes the cell holding its middle.
std::pair<double, double> cell_span(double a, double b) {
  double lo = std::floor(a + kTolerance), hi = std::ceil(b - kTolerance) - 1;
  if (hi < lo) lo = hi = std::floor((a + b) / 2);
  return {lo, hi};
}

// The span clipped to cells 0..n-1; false if nothing is left.
bool clip_span(std::pair<double, double> span, int n, int& lo, int& hi) {
  if (!std::isfinite(span.first) || !std::isfinite(span.second)) return false;
  if (span.second < 0 || span.first > n - 1) return false;
  lo = static_cast<int>(std::max(span.first, 0.0));
  hi = static_cast<int>(std::min(span.second, n - 1.0));
  return lo <= hi;
}

// Marks the cells the rectangle [x0, x1] x [y0, y1] (world coordinates) overlaps.
void fill_rect(OccupancyGrid& grid, double x0, double y0, double x1, double y1) {
  double r = grid.resolution();
  int cx0, cx1, cy0, cy1;
  if (!clip_span(cell_span((x0 - grid.origin_x()) / r, (x1 - grid.origin_x()) / r), grid.width(), cx0, cx1)) return;
  if (!clip_span(cell_span((y0 - grid.origin_y()) / r, (y1 - grid.origin_y()) / r), grid.height(), cy0, cy1)) return;
  for (int cy = cy0; cy <= cy1; ++cy)
    for (int cx = cx0; cx <= cx1; ++cx) grid.set_occupied(cx, cy, true);
}

// A model's turn by its yaw about its pose. Its rectangles are laid out unturned about the
// pose, then turned. Quarter turns are exact, so that their rectangles stay on the lattice.
struct Turn {
  double cx = 0, cy = 0, c = 1, s = 0;
  bool none = true;     // no turn, or whole turns: the rectangles as laid out
  bool square = true;   // a multiple of 90 degrees: the rectangles stay axis-aligned
  std::pair<double, double> apply(double x, double y) const {
    double dx = x - cx, dy = y - cy;
    return {cx + c * dx - s * dy, cy + s * dx + c * dy};
  }
};

Turn turn_about(double cx, double cy, double yaw) {
  Turn t{cx, cy, std::cos(yaw), std::sin(yaw), false, false};
  double quarters = yaw / (std::numbers::pi / 2), whole = std::round(quarters);
  if (std::abs(quarters - whole) > 1e-9) return t;
  static constexpr double cosines[] = {1, 0, -1, 0}, sines[] = {0, 1, 0, -1};
  int q = static_cast<int>(std::fmod(whole, 4.0) + 4) % 4;
  return {cx, cy, cosines[q], sines[q], q == 0, true};
}

// The box around the rectangle [x0, x1] x [y0, y1] once turned: {x0, y0, x1, y1}.
std::array<double, 4> turned_box(const Turn& t, double x0, double y0, double x1, double y1) {
  if (t.none) return {x0, y0, x1, y1};
  std::array<double, 4> box = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (auto [px, py] : {t.apply(x0, y0), t.apply(x1, y0), t.apply(x1, y1), t.apply(x0, y1)})
    box = {std::min(box[0], px), std::min(box[1], py), std::max(box[2], px), std::max(box[3], py)};
  return box;
}

// Marks the cells a rectangle of the model (laid out unturned) overlaps once turned.
void fill_turned_rect(OccupancyGrid& grid, const Turn& t, double x0, double y0, double x1, double y1) {
  if (t.square) {
    auto [bx0, by0, bx1, by1] = turned_box(t, x0, y0, x1, y1);
    return fill_rect(grid, bx0, by0, bx1, by1);
  }
  rasterise_polygon(grid, {t.apply(x0, y0), t.apply(x1, y0), t.apply(x1, y1), t.apply(x0, y1)});
}

// Stage's rule (libstage/stage.cc, pixel_is_set): a pixel is free when its first channel
// (grey, or red) is above 127.
bool stage_dark(const uint8_t* pixel) { return pixel[0] <= 127; }

struct PixelBox {
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max(), x1 = -1, y1 = -1;
  bool empty() const { return x1 < 0; }
};

PixelBox dark_box(const MapImage& image) {
  PixelBox box;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (stage_dark(image.pixel(x, y)))
        box = {std::min(box.x0, x), std::min(box.y0, y), std::max(box.x1, x), std::max(box.y1, y)};
  return box;
}

// Where the dark pixels' box lands, unturned: its top-left corner in the world, metres a pixel.
struct PixelScale {
  double left = 0, top = 0, kx = 1, ky = 1;
};

void fill_dark_runs(OccupancyGrid& grid, const MapImage& image, const PixelBox& box, const PixelScale& p,
                    const Turn& turn) {
  for (int y = box.y0; y <= box.y1; ++y) {
    double top = p.top - (y - box.y0) * p.ky;
    for (int x = box.x0; x <= box.x1; ++x) {
      if (!stage_dark(image.pixel(x, y))) continue;
      int start = x;
      while (x + 1 <= box.x1 && stage_dark(image.pixel(x + 1, y))) ++x;
      double left = p.left + (start - box.x0) * p.kx, right = p.left + (x + 1 - box.x0) * p.kx;
      fill_turned_rect(grid, turn, left, top - p.ky, right, top);
    }
  }
}

// Stage's boundary: four thin blocks just inside the edges, one cell each once rasterised.
void draw_boundary(OccupancyGrid& grid, const Turn& turn, double x0, double y0, double x1, double y1) {
  double t = grid.resolution() * 1e-3;
  fill_turned_rect(grid, turn, x0, y0, x0 + t, y1);
  fill_turned_rect(grid, turn, x1 - t, y0, x1, y1);
  fill_turned_rect(grid, turn, x0, y0, x1, y0 + t);
  fill_turned_rect(grid, turn, x0, y1 - t, x1, y1);
}

bool check_placement(const std::string& path, const BitmapPlacement& at, double resolution,
                     WorldDiagnostics& diagnostics) {
  auto bad = [&](const std::string& message) {
    diagnostics.error(path, WorldDiagnostic::kWholeFile, message);
    return false;
  };
  if (!(std::isfinite(resolution) && resolution > 0))
    return bad("the grid's resolution must be a positive number of metres, got " + number_text(resolution));
  if (!(std::isfinite(at.size_x) && at.size_x > 0 && std::isfinite(at.size_y) && at.size_y > 0))
    return bad("the model's size must be positive, got " + number_text(at.size_x) + " x " + number_text(at.size_y));
  if (!(std::isfinite(at.x) && std::isfinite(at.y) && std::isfinite(at.yaw)))
    return bad("the model's pose must be finite");
  return true;
}

// A free grid on the world's lattice covering the footprint [x0, x1] x [y0, y1].
std::optional<OccupancyGrid> footprint_grid(const std::string& path, double x0, double y0, double x1, double y1,
                                            double resolution, WorldDiagnostics& diagnostics) {
  double gx0 = std::floor(x0 / resolution + kTolerance), gx1 = std::ceil(x1 / resolution - kTolerance);
  double gy0 = std::floor(y0 / resolution + kTolerance), gy1 = std::ceil(y1 / resolution - kTolerance);
  double w = std::max(gx1 - gx0, 1.0), h = std::max(gy1 - gy0, 1.0);
  if (!(w * h <= static_cast<double>(kMaxMapPixels))) {
    diagnostics.error(path, WorldDiagnostic::kWholeFile,
                      "a grid of " + number_text(w) + " x " + number_text(h) + " cells of " + number_text(resolution) +
                          " m is more than the " + std::to_string(kMaxMapPixels) + " cells spbd allows");
    return std::nullopt;
  }
  return OccupancyGrid(static_cast<int>(w), static_cast<int>(h), resolution, gx0 * resolution, gy0 * resolution);
}

}  // namespace

std::optional<OccupancyGrid> load_stage_bitmap(const std::string& path, const BitmapPlacement& at, double resolution,
                                               bool boundary, WorldDiagnostics& diagnostics) {
  if (!check_placement(path, at, resolution, diagnostics)) return std::nullopt;
  double x0 = at.x - at.size_x / 2, y0 = at.y - at.size_y / 2, x1 = at.x + at.size_x / 2, y1 = at.y + at.size_y / 2;
  Turn turn = turn_about(at.x, at.y, at.yaw);
  auto [fx0, fy0, fx1, fy1] = turned_box(turn, x0, y0, x1, y1);
  auto grid = footprint_grid(path, fx0, fy0, fx1, fy1, resolution, diagnostics);
  if (!grid) return std::nullopt;
  auto image = read_map_image(path, path, WorldDiagnostic::kWholeFile, diagnostics);
  if (!image) return std::nullopt;
  PixelBox box = dark_box(*image);
  if (box.empty()) {
    diagnostics.warning(path, WorldDiagnostic::kWholeFile,
                        "the image has no dark pixels (value 127 or less), so the floorplan has no obstacles");
  } else {
    PixelScale p{x0, y1, at.size_x / (box.x1 - box.x0 + 1), at.size_y / (box.y1 - box.y0 + 1)};
    fill_dark_runs(*grid, *image, box, p, turn);
  }
  if (boundary) draw_boundary(*grid, turn, x0, y0, x1, y1);
  return grid;
}

std::optional<OccupancyGrid> load_stage_bitmap(const std::string& path, double size_x, double size_y, double center_x,
                                               double center_y, double resolution, bool boundary,
                                               WorldDiagnostics& diagnostics) {
  return load_stage_bitmap(path, {size_x, size_y, center_x, center_y, 0}, resolution, boundary, diagnostics);
}

std::optional<OccupancyGrid> load_stage_bitmap(const std::string& path, double size_x, double size_y, double center_x,
                                               double center_y, double resolution, WorldDiagnostics& diagnostics) {
  return load_stage_bitmap(path, size_x, size_y, center_x, center_y, resolution, false, diagnostics);
}

std::optional<std::vector<Polygon>> load_stage_bitmap_blocks(const std::string& path, double size_x, double size_y,
                                                             WorldDiagnostics& diagnostics) {
  if (!check_placement(path, {size_x, size_y, 0, 0, 0}, 1, diagnostics)) return std::nullopt;
  auto image = read_map_image(path, path, WorldDiagnostic::kWholeFile, diagnostics);
  if (!image) return std::nullopt;
  PixelBox box = dark_box(*image);
  std::vector<Polygon> blocks;
  if (box.empty()) {
    diagnostics.warning(path, WorldDiagnostic::kWholeFile,
                        "the image has no dark pixels (value 127 or less), so the model has no body");
    return blocks;
  }
  double kx = size_x / (box.x1 - box.x0 + 1), ky = size_y / (box.y1 - box.y0 + 1);
  auto dark = [&](int x, int y) { return stage_dark(image->pixel(x, y)); };
  // A run [x0, x1] of row y, if it is one: dark, bounded by light pixels or the box.
  auto is_run = [&](int y, int x0, int x1) {
    if ((x0 > box.x0 && dark(x0 - 1, y)) || (x1 < box.x1 && dark(x1 + 1, y))) return false;
    for (int x = x0; x <= x1; ++x)
      if (!dark(x, y)) return false;
    return true;
  };
  std::vector<std::vector<bool>> taken(static_cast<size_t>(box.y1 - box.y0 + 1));
  for (auto& row : taken) row.assign(static_cast<size_t>(box.x1 - box.x0 + 1), false);
  for (int y = box.y0; y <= box.y1; ++y)
    for (int x = box.x0; x <= box.x1; ++x) {
      if (!dark(x, y) || taken[static_cast<size_t>(y - box.y0)][static_cast<size_t>(x - box.x0)]) continue;
      int x0 = x;
      while (x + 1 <= box.x1 && dark(x + 1, y)) ++x;
      int y1 = y;
      while (y1 + 1 <= box.y1 && is_run(y1 + 1, x0, x)) ++y1;
      if (blocks.size() == kMaxBodyBlocks) {
        // Every beam tries every rectangle of a body: a picture of noise would stall the
        // simulation (and fill the memory) rather than fail.
        diagnostics.error(path, WorldDiagnostic::kWholeFile,
                          "the image has more than " + std::to_string(kMaxBodyBlocks) +
                              " separate dark rectangles, more than spbd takes for a model's body "
                              "(a floorplan may have any number)");
        return std::nullopt;
      }
      for (int yy = y; yy <= y1; ++yy)
        for (int xx = x0; xx <= x; ++xx) taken[static_cast<size_t>(yy - box.y0)][static_cast<size_t>(xx - box.x0)] = true;
      // Image rows go down, the body's y up; counter-clockwise.
      double left = (x0 - box.x0) * kx - size_x / 2, right = (x + 1 - box.x0) * kx - size_x / 2;
      double top = size_y / 2 - (y - box.y0) * ky, bottom = size_y / 2 - (y1 + 1 - box.y0) * ky;
      blocks.push_back({{left, bottom}, {right, bottom}, {right, top}, {left, top}});
    }
  return blocks;
}

std::vector<Polygon> place_stage_blocks(const std::vector<Polygon>& blocks, double size_x, double size_y, double x,
                                        double y, double yaw) {
  double min_x = INFINITY, min_y = INFINITY, max_x = -INFINITY, max_y = -INFINITY;
  for (const Polygon& block : blocks)
    for (auto [px, py] : block)
      min_x = std::min(min_x, px), min_y = std::min(min_y, py), max_x = std::max(max_x, px),
      max_y = std::max(max_y, py);
  double kx = max_x > min_x ? size_x / (max_x - min_x) : 0, ky = max_y > min_y ? size_y / (max_y - min_y) : 0;
  double mid_x = (min_x + max_x) / 2, mid_y = (min_y + max_y) / 2, c = std::cos(yaw), s = std::sin(yaw);
  std::vector<Polygon> placed;
  for (const Polygon& block : blocks) {
    Polygon& out = placed.emplace_back();
    for (auto [px, py] : block) {
      double lx = (px - mid_x) * kx, ly = (py - mid_y) * ky;
      out.emplace_back(x + lx * c - ly * s, y + lx * s + ly * c);
    }
  }
  return placed;
}

namespace {

struct Point {
  double x, y;
};

// Cells whose centres lie inside (even-odd), row by row along the cell centres.
void fill_interior(OccupancyGrid& grid, const Polygon& pts) {
  double r = grid.resolution(), ox = grid.origin_x(), oy = grid.origin_y();
  auto [low, high] = std::minmax_element(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.second < b.second; });
  double first = std::max(0.0, std::ceil((low->second - oy) / r - 0.5));
  double last = std::min(grid.height() - 1.0, std::floor((high->second - oy) / r - 0.5));
  std::vector<double> xs;
  for (int row = static_cast<int>(std::min(first, double(grid.height()))); row <= last; ++row) {
    double yc = oy + (row + 0.5) * r;
    xs.clear();
    for (size_t i = 0, n = pts.size(); i < n; ++i) {
      auto [ax, ay] = pts[i];
      auto [bx, by] = pts[(i + 1) % n];
      if ((ay <= yc) != (by <= yc)) xs.push_back(ax + (yc - ay) * (bx - ax) / (by - ay));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t k = 0; k + 1 < xs.size(); k += 2) {
      int c0, c1;
      if (!clip_span({std::ceil((xs[k] - ox) / r - 0.5), std::ceil((xs[k + 1] - ox) / r - 0.5) - 1}, grid.width(), c0,
                     c1))
        continue;
      for (int c = c0; c <= c1; ++c) grid.set_occupied(c, row, true);
    }
  }
}

// Clips the segment a-b (cell units) to [lo, hi] on both axes (Liang-Barsky); false if
// nothing is left.
bool clip_segment(Point& a, Point& b, Point lo, Point hi) {
  double t0 = 0, t1 = 1, dx = b.x - a.x, dy = b.y - a.y;
  auto keep = [&](double p, double q) {
    if (p == 0) return q >= 0;
    double t = q / p;
    if (p < 0) return t <= t1 && ((t0 = std::max(t0, t)), true);
    return t >= t0 && ((t1 = std::min(t1, t)), true);
  };
  if (!keep(-dx, a.x - lo.x) || !keep(dx, hi.x - a.x) || !keep(-dy, a.y - lo.y) || !keep(dy, hi.y - a.y)) return false;
  b = {a.x + t1 * dx, a.y + t1 * dy};
  a = {a.x + t0 * dx, a.y + t0 * dy};
  return true;
}

// The cells the segment a-b (cell units, within a cell of the grid) runs through
// (Amanatides and Woo's traversal).
void walk_cells(OccupancyGrid& grid, Point a, Point b) {
  int cx = static_cast<int>(std::floor(a.x)), cy = static_cast<int>(std::floor(a.y));
  int ex = static_cast<int>(std::floor(b.x)), ey = static_cast<int>(std::floor(b.y));
  double dx = b.x - a.x, dy = b.y - a.y;
  int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  double delta_x = dx != 0 ? std::abs(1 / dx) : INFINITY, delta_y = dy != 0 ? std::abs(1 / dy) : INFINITY;
  double next_x = dx != 0 ? (dx > 0 ? cx + 1 - a.x : a.x - cx) * delta_x : INFINITY;
  double next_y = dy != 0 ? (dy > 0 ? cy + 1 - a.y : a.y - cy) * delta_y : INFINITY;
  grid.set_occupied(cx, cy, true);
  for (int steps = std::abs(ex - cx) + std::abs(ey - cy); steps > 0; --steps) {
    bool along_x = cy == ey || (cx != ex && next_x < next_y);
    if (along_x)
      cx += step_x, next_x += delta_x;
    else
      cy += step_y, next_y += delta_y;
    grid.set_occupied(cx, cy, true);
  }
}

// One edge, moved a hair towards the inside (`inward` > 0: the left of a-b) and shortened
// a hair at both ends, so that an edge along a cell boundary marks the inner cells only.
void trace_edge(OccupancyGrid& grid, Point a, Point b, double inward) {
  double r = grid.resolution(), dx = b.x - a.x, dy = b.y - a.y, length = std::hypot(dx, dy);
  if (length > 0) {
    double ux = dx / length, uy = dy / length, shrink = std::min(kTolerance * r, length / 2);
    a = {a.x - uy * inward + ux * shrink, a.y + ux * inward + uy * shrink};
    b = {b.x - uy * inward - ux * shrink, b.y + ux * inward - uy * shrink};
  }
  Point ca{(a.x - grid.origin_x()) / r, (a.y - grid.origin_y()) / r};
  Point cb{(b.x - grid.origin_x()) / r, (b.y - grid.origin_y()) / r};
  auto finite = [](Point p) { return std::isfinite(p.x) && std::isfinite(p.y); };
  if (!finite(ca) || !finite(cb) || !clip_segment(ca, cb, {-1, -1}, {grid.width() + 1.0, grid.height() + 1.0})) return;
  if (finite(ca) && finite(cb)) walk_cells(grid, ca, cb);
}

double signed_area(const Polygon& pts) {
  double twice = 0;
  for (size_t i = 0, n = pts.size(); i < n; ++i) {
    auto [ax, ay] = pts[i];
    auto [bx, by] = pts[(i + 1) % n];
    twice += ax * by - bx * ay;
  }
  return twice / 2;
}

}  // namespace

void rasterise_polygon(OccupancyGrid& grid, const Polygon& world_points) {
  if (world_points.empty() || grid.width() == 0 || grid.height() == 0 || !(grid.resolution() > 0)) return;
  for (auto [x, y] : world_points)
    if (!std::isfinite(x) || !std::isfinite(y)) return;
  fill_interior(grid, world_points);
  double r = grid.resolution(), area = signed_area(world_points);
  double inward = std::abs(area) > 1e-12 * r * r ? std::copysign(kTolerance * r, area) : 0;
  for (size_t i = 0, n = world_points.size(); i < n; ++i) {
    auto [ax, ay] = world_points[i];
    auto [bx, by] = world_points[(i + 1) % n];
    trace_edge(grid, {ax, ay}, {bx, by}, inward);
  }
}

}  // namespace spbd::world
