// PNG through libpng. libpng reports errors by longjmp: each function that sets the jump
// keeps no state of its own; everything it changes lives in the caller's objects, and no
// C++ object is created between setjmp and the last libpng call.
#include "world/png.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

namespace spbd::world::detail {
namespace {

// What a libpng call works on, owned by the caller of the function that sets the jump.
struct PngState {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::string_view in;   // reading: the bytes, and how far libpng has read
  size_t read = 0;
  std::string* out = nullptr;  // writing
  char message[200] = "";
  std::vector<png_bytep> rows;
};

void on_error(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof s->message, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // libpng would print them on stderr

void read_bytes(png_structp png, png_bytep to, png_size_t n) {
  auto* s = static_cast<PngState*>(png_get_io_ptr(png));
  if (s->in.size() - s->read < n) png_error(png, "the data ends early");
  std::memcpy(to, s->in.data() + s->read, n);
  s->read += n;
}

void write_bytes(png_structp png, png_bytep from, png_size_t n) {
  static_cast<PngState*>(png_get_io_ptr(png))->out->append(reinterpret_cast<const char*>(from), n);
}

void flush(png_structp) {}

// Reads the header and sets the transformations; 0 channels if the image is too large.
bool read_header(PngState& s, png_uint_32& width, png_uint_32& height, int& channels, int& color) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_set_read_fn(s.png, &s, read_bytes);
  png_read_info(s.png, s.info);
  width = png_get_image_width(s.png, s.info), height = png_get_image_height(s.png, s.info);
  color = png_get_color_type(s.png, s.info);
  png_set_strip_16(s.png);  // the high byte, as OpenCV's 16-bit samples >> 8
  png_set_packing(s.png);
  if (color == PNG_COLOR_TYPE_GRAY) png_set_expand_gray_1_2_4_to_8(s.png);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s.png);  // with tRNS: RGBA
  if (color == PNG_COLOR_TYPE_RGB && png_get_valid(s.png, s.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(s.png);
  if (color == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(s.png);
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  channels = png_get_channels(s.png, s.info);
  return true;
}

bool read_rows(PngState& s) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_read_image(s.png, s.rows.data());
  png_read_end(s.png, nullptr);
  return true;
}

bool write_rows(PngState& s, png_uint_32 width, png_uint_32 height) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_set_write_fn(s.png, &s, write_bytes, flush);
  png_set_IHDR(s.png, s.info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(s.png, 1);  // OpenCV's default: the overhead view is written often
  png_write_info(s.png, s.info);
  png_set_bgr(s.png);
  png_write_image(s.png, s.rows.data());
  png_write_end(s.png, nullptr);
  return true;
}

}  // namespace

std::optional<MapImage> decode_png(std::string_view bytes, std::string& why) {
  PngState s;
  s.in = bytes;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s, on_error, on_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.info) {
    png_destroy_read_struct(&s.png, nullptr, nullptr);
    why = "libpng could not start (out of memory)";
    return std::nullopt;
  }
  png_uint_32 width = 0, height = 0;
  int channels = 0, color = 0;
  MapImage image;
  bool ok = read_header(s, width, height, channels, color);
  if (ok && (static_cast<uint64_t>(width) * height > kMaxMapPixels || channels < 1 || channels > 4)) {
    std::snprintf(s.message, sizeof s.message, "it is %u x %u pixels, more than spbd loads", width, height);
    ok = false;
  }
  if (ok) {
    size_t row_bytes = static_cast<size_t>(width) * static_cast<size_t>(channels);
    image = {static_cast<int>(width), static_cast<int>(height), channels, std::vector<uint8_t>(row_bytes * height)};
    for (png_uint_32 y = 0; y < height; ++y) s.rows.push_back(image.samples.data() + y * row_bytes);
    ok = read_rows(s);
  }
  png_destroy_read_struct(&s.png, &s.info, nullptr);
  if (!ok) {
    why = std::string("it is not a PNG spbd can read: ") + s.message;
    if (std::strstr(s.message, "more than spbd loads")) why = s.message;
    return std::nullopt;
  }
  if (channels == 2 || (color == PNG_COLOR_TYPE_GRAY && channels != 1)) {
    // Grey with alpha widened to RGBA; grey whose tRNS became alpha keeps its grey alone.
    MapImage widened{image.width, image.height, color == PNG_COLOR_TYPE_GRAY ? 1 : 4, {}};
    for (size_t i = 0; i < image.samples.size(); i += static_cast<size_t>(channels)) {
      uint8_t g = image.samples[i];
      if (widened.channels == 1) widened.samples.push_back(g);
      else widened.samples.insert(widened.samples.end(), {g, g, g, image.samples[i + 1]});
    }
    return widened;
  }
  return image;
}

std::optional<std::string> encode_png_bgr(const uint8_t* bgr, int width, int height, std::string& why) {
  std::string out;
  PngState s;
  s.out = &out;
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &s, on_error, on_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.info) {
    png_destroy_write_struct(&s.png, nullptr);
    why = "libpng could not start (out of memory)";
    return std::nullopt;
  }
  size_t row_bytes = static_cast<size_t>(width) * 3;
  for (int y = 0; y < height; ++y) s.rows.push_back(const_cast<png_bytep>(bgr + static_cast<size_t>(y) * row_bytes));
  bool ok = write_rows(s, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height));
  png_destroy_write_struct(&s.png, &s.info);
  if (!ok) {
    why = std::string("libpng could not encode it: ") + s.message;
    return std::nullopt;
  }
  return out;
}

}  // namespace spbd::world::detail
