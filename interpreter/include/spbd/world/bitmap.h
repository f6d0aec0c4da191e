// Images as floorplans: Stage's `bitmap` models and `block` polygons rasterised into grids.
//
// Stage (libstage/stage.cc, rotrects_from_image_file) reads the first channel of each pixel
// (grey, or red) and takes a pixel whose value is 127 or less as an obstacle; it merges the
// dark pixels into rectangles, and BlockGroup::CalcSize then scales the bounding box of
// those rectangles (not of the whole image) to the model's `size`, centred on its pose; the
// model's yaw turns them about it. `boundary 1` adds thin walls along that box
// (libstage/model_load.cc).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "spbd/world/occupancy_grid.h"
#include "spbd/world/world_diagnostic.h"

namespace spbd::world {

// Images and grids larger than this are refused (an image before it is decoded, where its
// header says how large it is: PNG, PNM, BMP, JPEG).
inline constexpr size_t kMaxMapPixels = 100'000'000;

// An image's pixels as both map loaders see them: 8 bits a sample, rows from the top.
// Grey with alpha is widened to RGBA (as SDL_image does for map_server); 16-bit samples keep
// their high byte (libpng's strip_16, as SDL_image and FLTK do).
struct MapImage {
  int width = 0, height = 0;
  int channels = 1;              // 1: grey, 3: RGB, 4: RGBA
  std::vector<uint8_t> samples;  // row-major from the top row, `channels` samples a pixel
  const uint8_t* pixel(int x, int y) const {
    return samples.data() + (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) *
                                static_cast<size_t>(channels);
  }
};

namespace detail {
// The bytes of a regular file of at most `limit` bytes; else nullopt and `why` (shared by
// the map loaders).
std::optional<std::string> read_file(const std::string& path, size_t limit, std::string& why);
}  // namespace detail

// Reads PNM (P1-P6, with map_server's scaling of maxval to 255) or PNG (with libpng, its
// channels as OpenCV's IMREAD_UNCHANGED gave them). Other formats (JPEG, BMP, ...) are
// refused: their decoders (OpenCV's imgcodecs) would cost spbd more memory than the whole
// simulation. Problems are reported at (where_file, where_offset) and name `path`;
// nullopt then.
std::optional<MapImage> read_map_image(const std::string& path, const std::string& where_file, uint32_t where_offset,
                                       WorldDiagnostics& diagnostics);

// Where a bitmap model lies: its size (metres) and its pose, the point its dark pixels' box
// is centred on and the yaw (radians, counter-clockwise) the box is turned by about it.
struct BitmapPlacement {
  double size_x = 0, size_y = 0;
  double x = 0, y = 0, yaw = 0;
};

// A Stage floorplan: the image at `path` (resolved by the caller, as Stage does, against
// the worldfile's folder), its dark pixels' bounding box scaled to the placement's size,
// centred on its pose and turned by its yaw about it (as Stage turns a model's blocks with
// the model), rasterised into a grid of `resolution` metres. The grid's cells lie on the
// world's lattice (cell edges at multiples of `resolution`) and cover the model's turned
// footprint; a cell is occupied when a dark pixel overlaps it. Quarter turns are exact.
// `boundary`: Stage's `boundary 1`, a one-cell wall along the footprint's edges. Errors (a
// missing or undecodable image, which they name; a bad size, pose or resolution) are
// reported against `path` as a whole file; nullopt then. An image without dark pixels is a
// warning.
std::optional<OccupancyGrid> load_stage_bitmap(const std::string& path, const BitmapPlacement& placement,
                                               double resolution, bool boundary, WorldDiagnostics& diagnostics);
// The same, unturned, centred on (center_x, center_y).
std::optional<OccupancyGrid> load_stage_bitmap(const std::string& path, double size_x, double size_y, double center_x,
                                               double center_y, double resolution, bool boundary,
                                               WorldDiagnostics& diagnostics);
std::optional<OccupancyGrid> load_stage_bitmap(const std::string& path, double size_x, double size_y, double center_x,
                                               double center_y, double resolution, WorldDiagnostics& diagnostics);

using Polygon = std::vector<std::pair<double, double>>;

// A bitmap model's body rather than a floorplan (a moving thing, a robot, a fiducial
// carrier): its dark pixels as rectangles in the model's body frame (runs of a row, each
// merged with the same run in the rows below it, as Stage's rotrects are), the dark
// pixels' box scaled to size_x by size_y and centred on (0, 0). Errors as
// load_stage_bitmap's, and more than kMaxBodyBlocks rectangles is one; an image without
// dark pixels gives no rectangles and a warning.
inline constexpr size_t kMaxBodyBlocks = 10'000;  // rectangles of a bitmap model's body, at most
std::optional<std::vector<Polygon>> load_stage_bitmap_blocks(const std::string& path, double size_x, double size_y,
                                                             WorldDiagnostics& diagnostics);

// Stage's BlockGroup::CalcSize for one model's `block`s: the points (model frame, any
// units) scaled so that the bounding box of all the blocks is size_x by size_y and centred
// on the model's origin, then turned by `yaw` (radians) and moved to (x, y).
std::vector<Polygon> place_stage_blocks(const std::vector<Polygon>& blocks, double size_x, double size_y, double x,
                                        double y, double yaw);

// Marks occupied every cell the polygon (world coordinates, either winding) overlaps:
// the cells whose centres lie inside, and those its edges cross. Cells it only touches
// along a cell edge are left alone, so a rectangle on the lattice fills exactly its cells;
// a polygon thinner than a cell still marks the cells it runs through. Parts outside the
// grid are clipped; a polygon with a non-finite point is ignored.
void rasterise_polygon(OccupancyGrid& grid, const Polygon& world_points);

}  // namespace spbd::world
