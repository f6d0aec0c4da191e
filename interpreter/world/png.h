// PNG images read and written with libpng itself: OpenCV's image codecs bring some 140
// shared libraries (GDAL, GDCM, ...) whose pages alone would be most of `spbd sim`'s memory.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "spbd/world/bitmap.h"

namespace spbd::world::detail {

// Decodes a PNG as OpenCV's IMREAD_UNCHANGED did (the channels map_server sees): grey stays
// one channel (a tRNS chunk ignored), grey with alpha is widened to RGBA, RGB and palettes
// are RGB or, with a tRNS chunk, RGBA; samples of fewer than 8 bits are scaled up to 8,
// 16-bit samples keep their high byte. Nullopt and `why` if it is not a PNG libpng can read,
// or larger than kMaxMapPixels.
std::optional<MapImage> decode_png(std::string_view bytes, std::string& why);

// An 8-bit RGB PNG of `width` x `height` pixels given in BGR order, rows from the top;
// nullopt and `why` if libpng fails.
std::optional<std::string> encode_png_bgr(const uint8_t* bgr, int width, int height, std::string& why);

}  // namespace spbd::world::detail
