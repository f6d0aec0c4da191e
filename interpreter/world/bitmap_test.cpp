// Unit tests of map images and Stage floorplans: Stage's pixel rule and placement, boundary,
// block polygons, PNM decoding, and images that are broken or absurd.
#include "spbd/world/bitmap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "world/png.h"

namespace spbd::world {
namespace {

namespace fs = std::filesystem;

// The images tests/maps/make_fixtures.py writes.
const fs::path kFixtures = (fs::path(__FILE__).parent_path() / "../../tests/maps").lexically_normal();

// A fresh folder under the temp folder, removed with the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "spbd_bitmap_XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::string path = (path_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// A binary greymap from rows of characters: '#' black, '.' white, digits 0-9 greys k*255/9.
std::string picture(const std::vector<std::string>& rows) {
  std::string out = "P5\n" + std::to_string(rows[0].size()) + " " + std::to_string(rows.size()) + "\n255\n";
  for (const std::string& row : rows)
    for (char c : row) out += static_cast<char>(c == '#' ? 0 : c == '.' ? 255 : (c - '0') * 255 / 9);
  return out;
}

std::string greymap(int width, int height, const std::vector<int>& values) {
  std::string out = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  for (int v : values) out += static_cast<char>(v);
  return out;
}

// The grid as rows of '#' (occupied) and '.', its top row first.
std::vector<std::string> drawing(const OccupancyGrid& grid) {
  std::vector<std::string> rows;
  for (int cy = grid.height() - 1; cy >= 0; --cy) {
    std::string row;
    for (int cx = 0; cx < grid.width(); ++cx) row += grid.occupied(cx, cy) ? '#' : '.';
    rows.push_back(row);
  }
  return rows;
}

TEST(BitmapStage, ASquareLandsWhereScalingToSizeAndCentringOnThePosePutIt) {
  // 20 x 10 pixels over 10 x 5 m: half a metre a pixel, one cell of 0.5 m.
  WorldDiagnostics d;
  auto grid = load_stage_bitmap((kFixtures / "stage_square.png").string(), 10, 5, 3, -2, 0.5, d);
  ASSERT_TRUE(grid) << d.render();
  EXPECT_TRUE(d.all().empty()) << d.render();
  EXPECT_EQ(grid->width(), 20);
  EXPECT_EQ(grid->height(), 10);
  EXPECT_DOUBLE_EQ(grid->origin_x(), -2);
  EXPECT_DOUBLE_EQ(grid->origin_y(), -4.5);
  // Columns 5-8 from x = -2: [0.5, 2.5]; rows 2-3 down from y = 0.5: [-1.5, -0.5].
  EXPECT_TRUE(grid->occupied_at(0.6, -0.6));
  EXPECT_TRUE(grid->occupied_at(2.4, -1.4));
  EXPECT_FALSE(grid->occupied_at(0.4, -1.0));
  EXPECT_FALSE(grid->occupied_at(2.6, -1.0));
  EXPECT_FALSE(grid->occupied_at(1.5, -0.4));
  EXPECT_FALSE(grid->occupied_at(1.5, -1.6));
  EXPECT_EQ(grid->occupied_count(), 8u + 4u);  // the square and the four corner pixels
  EXPECT_TRUE(grid->occupied_at(-1.9, 0.4));   // the top-left corner pixel
  EXPECT_TRUE(grid->occupied_at(7.9, -4.4));   // the bottom-right one
}

TEST(BitmapStage, ALargerSizeStretchesEachPixelOverSeveralCells) {
  WorldDiagnostics d;
  auto grid = load_stage_bitmap((kFixtures / "stage_square.png").string(), 20, 10, 3, -2, 0.5, d);
  ASSERT_TRUE(grid) << d.render();
  EXPECT_EQ(grid->width(), 40);
  EXPECT_EQ(grid->occupied_count(), 12u * 4u);
  // The footprint is [-7, 13] x [-7, 3]; the square [-2, 2] x [-1, 1].
  EXPECT_TRUE(grid->occupied_at(-1.9, 0.9));
  EXPECT_TRUE(grid->occupied_at(1.9, -0.9));
  EXPECT_FALSE(grid->occupied_at(-2.1, 0));
  EXPECT_FALSE(grid->occupied_at(2.1, 0));
  EXPECT_FALSE(grid->occupied_at(0, 1.1));
}

TEST(BitmapStage, TheDarkPixelsBoxNotTheWholeImageIsScaledToTheSize) {
  // Stage's BlockGroup::CalcSize fits the blocks' bounding box to the model's size, so a
  // white margin is dropped.
  TempDir dir;
  std::string path = dir.write("margin.pgm", picture({"......",  //
                                                      ".##...", ".#....", "......"}));
  WorldDiagnostics d;
  auto grid = load_stage_bitmap(path, 2, 2, 0, 0, 0.5, d);
  ASSERT_TRUE(grid) << d.render();
  EXPECT_EQ(drawing(*grid), (std::vector<std::string>{"####", "####", "##..", "##.."}));
}

TEST(BitmapStage, APixelIsAnObstacleWhenItsFirstChannelIs127OrLess) {
  TempDir dir;
  std::string path = dir.write("greys.pgm", greymap(4, 2, {0, 127, 128, 0, 0, 255, 255, 0}));
  WorldDiagnostics d;
  auto grid = load_stage_bitmap(path, 4, 2, 2, 1, 1, d);
  ASSERT_TRUE(grid) << d.render();
  EXPECT_EQ(drawing(*grid), (std::vector<std::string>{"##.#", "#..#"}));
}

TEST(BitmapStage, ColourPixelsAreJudgedByTheirRedChannelAlone) {
  // Red 200 with no green or blue is free; (100, 255, 255) is an obstacle (stage.cc reads
  // pixel[0] only).
  WorldDiagnostics d;
  auto grid = load_stage_bitmap((kFixtures / "stage_colours.png").string(), 4, 2, 2, 1, 1, d);
  ASSERT_TRUE(grid) << d.render();
  EXPECT_EQ(drawing(*grid), (std::vector<std::string>{"#.##", "#..#"}));
}

TEST(BitmapStage, BoundaryAddsAOneCellWallAroundTheFootprint) {
  TempDir dir;
  std::string path = dir.write("corners.pgm", picture({"#....#", "......", "......", "#....#"}));
  WorldDiagnostics d;
  auto walled = load_stage_bitmap(path, 6, 4, 0, 0, 1, true, d);
  ASSERT_TRUE(walled) << d.render();
  EXPECT_EQ(drawing(*walled), (std::vector<std::string>{"######", "#....#", "#....#", "######"}));
  auto open = load_stage_bitmap(path, 6, 4, 0, 0, 1, false, d);
  ASSERT_TRUE(open);
  EXPECT_EQ(drawing(*open), (std::vector<std::string>{"#....#", "......", "......", "#....#"}));
}

TEST(BitmapStage, TheGridLiesOnTheWorldLatticeAndTheBoundaryOnItsOuterCells) {
  // A footprint of [-2.8, 2.6] x [-1.55, 1.75] at 0.5 m: cells from -3 to 3 and -2 to 2.
  TempDir dir;
  std::string path = dir.write("corners.pgm", picture({"#....#", "#....#"}));
  WorldDiagnostics d;
  auto grid = load_stage_bitmap(path, 5.4, 3.3, -0.1, 0.1, 0.5, true, d);
  ASSERT_TRUE(grid) << d.render();
  EXPECT_DOUBLE_EQ(grid->origin_x(), -3);
  EXPECT_DOUBLE_EQ(grid->origin_y(), -2);
  EXPECT_EQ(grid->width(), 12);
  EXPECT_EQ(grid->height(), 8);
  for (int cx = 0; cx < grid->width(); ++cx)
    EXPECT_TRUE(grid->occupied(cx, 0) && grid->occupied(cx, grid->height() - 1)) << cx;
  for (int cy = 0; cy < grid->height(); ++cy)
    EXPECT_TRUE(grid->occupied(0, cy) && grid->occupied(grid->width() - 1, cy)) << cy;
  EXPECT_FALSE(grid->occupied(5, 4));
}

TEST(BitmapStage, QuarterTurnsAboutThePoseKeepTheDarkPixelsOnTheLattice) {
  // A bar along the top of a 4 x 2 m picture and a stub below its left end, centred on the
  // origin, cells of 1 m. A turn to the left takes the top to the left and the left to the
  // bottom; half a turn takes the top to the bottom.
  TempDir dir;
  std::string path = dir.write("bar.pgm", picture({"####", "#..."}));
  struct Case {
    double degrees;
    std::vector<std::string> cells;
  };
  for (const Case& c : std::vector<Case>{{90, {"#.", "#.", "#.", "##"}},
                                         {-270, {"#.", "#.", "#.", "##"}},
                                         {180, {"...#", "####"}},
                                         {-90, {"##", ".#", ".#", ".#"}},
                                         {360, {"####", "#..."}}}) {
    WorldDiagnostics d;
    auto grid = load_stage_bitmap(path, {4, 2, 0, 0, c.degrees * std::numbers::pi / 180}, 1, false, d);
    ASSERT_TRUE(grid) << d.render();
    EXPECT_EQ(drawing(*grid), c.cells) << c.degrees;
    EXPECT_DOUBLE_EQ(grid->origin_x(), -grid->width() / 2.0) << c.degrees;
  }
}

TEST(BitmapStage, AQuarterTurnTurnsTheFootprintAndItsBoundaryWithTheModel) {
  // 6 x 4 m about (1, 2), dark pixels at two corners: turned, the footprint is
  // [-1, 3] x [-1, 5], the top-left pixel at the bottom left and the bottom-right one at the
  // top right.
  TempDir dir;
  std::string path = dir.write("corners.pgm", picture({"#.....", "......", "......", ".....#"}));
  WorldDiagnostics d;
  auto open = load_stage_bitmap(path, {6, 4, 1, 2, std::numbers::pi / 2}, 1, false, d);
  auto walled = load_stage_bitmap(path, {6, 4, 1, 2, std::numbers::pi / 2}, 1, true, d);
  ASSERT_TRUE(open && walled) << d.render();
  EXPECT_DOUBLE_EQ(open->origin_x(), -1);
  EXPECT_DOUBLE_EQ(open->origin_y(), -1);
  EXPECT_EQ(drawing(*open), (std::vector<std::string>{"...#", "....", "....", "....", "....", "#..."}));
  EXPECT_EQ(drawing(*walled), (std::vector<std::string>{"####", "#..#", "#..#", "#..#", "#..#", "####"}));
}

// Whether the cell [cx, cx + r] x [cy, cy + r] and the rectangle [x0, x1] x [y0, y1] turned
// by `yaw` about (ox, oy) overlap by more than a sliver: no axis of either separates them.
bool overlaps(double cx, double cy, double r, double x0, double y0, double x1, double y1, double yaw, double ox,
              double oy) {
  double c = std::cos(yaw), s = std::sin(yaw);
  auto turn = [&](double x, double y) {
    return std::pair{ox + c * (x - ox) - s * (y - oy), oy + s * (x - ox) + c * (y - oy)};
  };
  std::vector<std::pair<double, double>> rect = {turn(x0, y0), turn(x1, y0), turn(x1, y1), turn(x0, y1)};
  std::vector<std::pair<double, double>> cell = {{cx, cy}, {cx + r, cy}, {cx + r, cy + r}, {cx, cy + r}};
  for (auto [ax, ay] : std::vector<std::pair<double, double>>{{1, 0}, {0, 1}, {c, s}, {-s, c}}) {
    auto extent = [&](const auto& pts) {
      double lo = INFINITY, hi = -INFINITY;
      for (auto [x, y] : pts) lo = std::min(lo, x * ax + y * ay), hi = std::max(hi, x * ax + y * ay);
      return std::pair{lo, hi};
    };
    auto [rl, rh] = extent(rect);
    auto [cl, ch] = extent(cell);
    if (rh <= cl + 1e-9 || ch <= rl + 1e-9) return false;
  }
  return true;
}

TEST(BitmapStage, ATurnOf30DegreesMarksEveryCellATurnedDarkPixelOverlaps) {
  // A bar of 4 x 1 m about the origin, turned 30 degrees to the left, in cells of 0.5 m.
  TempDir dir;
  std::string bar = dir.write("bar.pgm", picture({"####"}));
  double yaw = 30 * std::numbers::pi / 180;
  WorldDiagnostics d;
  auto grid = load_stage_bitmap(bar, {4, 1, 0, 0, yaw}, 0.5, false, d);
  ASSERT_TRUE(grid) << d.render();
  // The turned corners reach (+-1.98, -+0.57) and (+-1.48, +-1.43).
  EXPECT_DOUBLE_EQ(grid->origin_x(), -2);
  EXPECT_DOUBLE_EQ(grid->origin_y(), -1.5);
  EXPECT_EQ(drawing(*grid), (std::vector<std::string>{".....###",  //
                                                      "...#####",  //
                                                      "..######",  //
                                                      "######..",  //
                                                      "#####...",  //
                                                      "###....."}));
  // An L of 0.5 m pixels about (1, -1), laid out over [0, 2] x [-1.75, -0.25] before the
  // turn, against an overlap test of each cell of 0.25 m with each turned pixel.
  const std::vector<std::string> ell = {"#...", "#...", "####"};
  auto turned = load_stage_bitmap(dir.write("ell.pgm", picture(ell)), {2, 1.5, 1, -1, yaw}, 0.25, false, d);
  ASSERT_TRUE(turned) << d.render();
  size_t expected = 0;
  for (int cy = 0; cy < turned->height(); ++cy) {
    for (int cx = 0; cx < turned->width(); ++cx) {
      double x = turned->origin_x() + cx * 0.25, y = turned->origin_y() + cy * 0.25;
      bool any = false;
      for (int py = 0; py < 3; ++py)
        for (int px = 0; px < 4; ++px)
          if (ell[static_cast<size_t>(py)][static_cast<size_t>(px)] == '#')
            any = any || overlaps(x, y, 0.25, px * 0.5, -0.25 - (py + 1) * 0.5, (px + 1) * 0.5, -0.25 - py * 0.5,
                                  yaw, 1, -1);
      expected += any;
      EXPECT_EQ(turned->occupied(cx, cy), any) << cx << ", " << cy;
    }
  }
  EXPECT_GT(expected, 20u);
  EXPECT_EQ(turned->occupied_count(), expected);
}

TEST(BitmapStage, ANonFiniteYawIsRefused) {
  WorldDiagnostics d;
  EXPECT_FALSE(load_stage_bitmap((kFixtures / "stage_square.png").string(), {1, 1, 0, 0, NAN}, 0.1, false, d));
  EXPECT_EQ(d.all().at(0).message, "the model's pose must be finite");
}

TEST(BitmapStage, AnImageWithoutDarkPixelsIsAnEmptyFloorplanAndAWarning) {
  TempDir dir;
  std::string path = dir.write("white.pgm", picture({"...", "..."}));
  WorldDiagnostics d;
  auto grid = load_stage_bitmap(path, 3, 2, 0, 0, 0.5, d);
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->occupied_count(), 0u);
  EXPECT_EQ(d.render(), path +
                            ": warning: the image has no dark pixels (value 127 or less), so the floorplan has "
                            "no obstacles\n");
}

TEST(BitmapStage, AMissingImageIsAnErrorNamingThePathItTried) {
  TempDir dir;
  std::string path = dir.path("nowhere.png");
  WorldDiagnostics d;
  EXPECT_FALSE(load_stage_bitmap(path, 16, 16, 0, 0, 0.05, d));
  EXPECT_EQ(d.render(), path + ": error: cannot read the image '" + path + "': No such file or directory\n");
  ASSERT_EQ(d.all().size(), 1u);
  EXPECT_EQ(d.all()[0].offset, WorldDiagnostic::kWholeFile);
}

TEST(BitmapStage, AFolderOrAnUndecodableFileIsAnErrorNamingIt) {
  TempDir dir;
  std::string junk = dir.write("junk.png", "this is not a picture");
  WorldDiagnostics d;
  EXPECT_FALSE(load_stage_bitmap(junk, 1, 1, 0, 0, 0.1, d));
  EXPECT_FALSE(load_stage_bitmap(dir.path(""), 1, 1, 0, 0, 0.1, d));
  ASSERT_EQ(d.all().size(), 2u);
  EXPECT_EQ(d.all()[0].message, "cannot load the image '" + junk +
                                    "': it is not an image spbd reads (PNG, or PNM: PGM, PPM, PBM)");
  EXPECT_EQ(d.all()[1].message, "cannot read the image '" + dir.path("") + "': it is not a regular file");
}

TEST(BitmapStage, BadSizesResolutionsAndPosesAreRefused) {
  std::string path = (kFixtures / "stage_square.png").string();
  struct Case {
    double sx, sy, cx, cy, res;
  };
  for (Case c : std::vector<Case>{{1, 1, 0, 0, 0},
                                  {1, 1, 0, 0, -0.1},
                                  {1, 1, 0, 0, NAN},
                                  {1, 1, 0, 0, INFINITY},
                                  {0, 1, 0, 0, 0.1},
                                  {1, -1, 0, 0, 0.1},
                                  {NAN, 1, 0, 0, 0.1},
                                  {1, 1, NAN, 0, 0.1},
                                  {1, 1, 0, INFINITY, 0.1},
                                  {1e5, 1e5, 0, 0, 0.001}}) {
    WorldDiagnostics d;
    EXPECT_FALSE(load_stage_bitmap(path, c.sx, c.sy, c.cx, c.cy, c.res, d)) << c.sx << " " << c.res;
    EXPECT_TRUE(d.has_errors());
  }
  WorldDiagnostics d;
  load_stage_bitmap(path, 1e5, 1e5, 0, 0, 0.001, d);
  EXPECT_EQ(d.all().at(0).message,
            "a grid of 1e+08 x 1e+08 cells of 0.001 m is more than the 100000000 cells spbd allows");
  load_stage_bitmap(path, 1, 1, 0, 0, 0, d);
  EXPECT_EQ(d.all().at(1).message, "the grid's resolution must be a positive number of metres, got 0");
}

TEST(BitmapImage, AsciiAndBinaryGreymapsReadTheSameAndMaxvalIsScaledTo255) {
  TempDir dir;
  WorldDiagnostics d;
  auto ascii = read_map_image(dir.write("a.pgm", "P2\n# a comment\n3 1\n15\n0 7 15\n"), "a", 0, d);
  auto binary = read_map_image(dir.write("b.pgm", std::string("P5 3 1 15\n") + '\0' + '\7' + '\17'), "b", 0, d);
  ASSERT_TRUE(ascii && binary) << d.render();
  EXPECT_EQ(ascii->samples, (std::vector<uint8_t>{0, 119, 255}));  // SDL_image: v * 255 / maxval
  EXPECT_EQ(binary->samples, ascii->samples);
  auto wide = read_map_image(dir.write("c.pgm", "P5 2 1 65535\n\xff\xff\x12\x34"), "c", 0, d);
  ASSERT_TRUE(wide) << d.render();
  EXPECT_EQ(wide->samples, (std::vector<uint8_t>{255, 18}));
}

TEST(BitmapImage, BitmapsArePixmapsAreRgb) {
  TempDir dir;
  WorldDiagnostics d;
  auto p1 = read_map_image(dir.write("a.pbm", "P1\n3 1\n1 0\n1\n"), "a", 0, d);
  auto p4 = read_map_image(dir.write("b.pbm", "P4\n3 1\n\xa0"), "b", 0, d);
  auto p6 = read_map_image(dir.write("c.ppm", "P6 1 1 255\n\x01\x02\x03"), "c", 0, d);
  auto p3 = read_map_image(dir.write("d.ppm", "P3 1 1 255 1 2 3"), "d", 0, d);
  ASSERT_TRUE(p1 && p4 && p6 && p3) << d.render();
  EXPECT_EQ(p1->samples, (std::vector<uint8_t>{0, 255, 0}));  // 1 is black
  EXPECT_EQ(p4->samples, p1->samples);
  EXPECT_EQ(p6->channels, 3);
  EXPECT_EQ(p6->samples, (std::vector<uint8_t>{1, 2, 3}));
  EXPECT_EQ(p3->samples, p6->samples);
}

TEST(BitmapImage, PngChannelsAreSeenAsMapServerSeesThem) {
  WorldDiagnostics d;
  auto grey_alpha = read_map_image((kFixtures / "ros_grey_alpha.png").string(), "x", 0, d);
  auto grey16 = read_map_image((kFixtures / "ros_grey16.png").string(), "x", 0, d);
  auto rgb = read_map_image((kFixtures / "ros_rgb.png").string(), "x", 0, d);
  ASSERT_TRUE(grey_alpha && grey16 && rgb) << d.render();
  EXPECT_EQ(grey_alpha->channels, 4);  // widened to RGBA
  EXPECT_EQ(grey_alpha->samples, (std::vector<uint8_t>{255, 255, 255, 0, 0, 0, 0, 255}));
  EXPECT_EQ(grey16->samples, (std::vector<uint8_t>{255, 0}));                   // the high byte
  EXPECT_EQ(rgb->samples, (std::vector<uint8_t>{255, 255, 0, 255, 255, 200}));  // red first
}

TEST(BitmapImage, PngsWrittenForTheOverheadViewReadBackPixelForPixel) {
  // 3 x 2 BGR pixels, rows from the top; read back as RGB.
  std::vector<uint8_t> bgr = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};
  std::string why;
  auto png = detail::encode_png_bgr(bgr.data(), 3, 2, why);
  ASSERT_TRUE(png) << why;
  TempDir dir;
  WorldDiagnostics d;
  auto image = read_map_image(dir.write("view.png", *png), "x", 0, d);
  ASSERT_TRUE(image) << d.render();
  EXPECT_EQ(image->width, 3);
  EXPECT_EQ(image->height, 2);
  EXPECT_EQ(image->channels, 3);
  EXPECT_EQ(image->samples, (std::vector<uint8_t>{3, 2, 1, 6, 5, 4, 9, 8, 7, 12, 11, 10, 15, 14, 13, 18, 17, 16}));
}

TEST(BitmapImage, ACutShortOrCorruptPngIsAnErrorSayingSo) {
  std::vector<uint8_t> bgr(16 * 16 * 3, 200);
  std::string why;
  auto png = detail::encode_png_bgr(bgr.data(), 16, 16, why);
  ASSERT_TRUE(png) << why;
  TempDir dir;
  std::string corrupt = *png;
  corrupt[45] = static_cast<char>(corrupt[45] ^ 0x55);  // inside the image data: its CRC fails
  for (const std::string& bytes : {png->substr(0, png->size() / 2), corrupt}) {
    WorldDiagnostics d;
    std::string path = dir.write("cut.png", bytes);
    EXPECT_FALSE(read_map_image(path, "map.yaml", 3, d));
    ASSERT_EQ(d.all().size(), 1u);
    EXPECT_EQ(d.all()[0].message.rfind("cannot load the image '" + path + "': it is not a PNG spbd can read: ", 0), 0u)
        << d.all()[0].message;
  }
}

TEST(BitmapImage, OtherFormatsAreRefusedNamingTheOnesSpbdReads) {
  TempDir dir;
  WorldDiagnostics d;
  std::string path = dir.write("map.bmp", "BM" + std::string(12, '\0') + std::string("\x28\0\0\0\x02\0\0\0\x02\0\0\0", 12) +
                                              std::string(40, '\0'));
  EXPECT_FALSE(read_map_image(path, "x", 0, d));
  ASSERT_EQ(d.all().size(), 1u);
  EXPECT_EQ(d.all()[0].message, "cannot load the image '" + path + "': it is not an image spbd reads (PNG, or PNM: PGM, PPM, PBM)");
}

TEST(BitmapImage, BrokenPnmFilesSayWhatIsWrong) {
  TempDir dir;
  struct Case {
    std::string bytes, why;
  };
  for (const Case& c : std::vector<Case>{
           {"P5\n", "it is not a valid PNM image: the data ends before the width"},
           {"P5 x 2", "it is not a valid PNM image: expected the width (a number)"},
           {"P5 0 2 255\n", "it is not a valid PNM image: the width and height must be positive"},
           {"P5 2 2 0\n", "it is not a valid PNM image: the maximum value must be 1 to 65535"},
           {"P5 2 2 255\nab", "it is not a valid PNM image: the pixel data ends early"},
           {"P5 1 1 255x", "it is not a valid PNM image: expected a space or a line break before the pixels"},
           {"P2 10000 10000 255 1 2 3", "it is not a valid PNM image: the pixel data ends early"},
           {"P2 2 1 255 3 300", "it is not a valid PNM image: a sample (300) exceeds the maximum value"},
           {"P1 2 1 0 2", "it is not a valid PNM image: expected a 0 or 1 for each pixel"},
           {"P5 99999999999 1 255\n", "it is not a valid PNM image: the width is too large"},
           {"P5 20000 20000 255\n", "it is 20000 x 20000 pixels, more than spbd loads"},
       }) {
    WorldDiagnostics d;
    std::string path = dir.write("broken.pgm", c.bytes);
    EXPECT_FALSE(read_map_image(path, "map.yaml", 3, d)) << c.bytes;
    ASSERT_EQ(d.all().size(), 1u) << c.bytes;
    EXPECT_EQ(d.all()[0].message, "cannot load the image '" + path + "': " + c.why);
    EXPECT_EQ(d.all()[0].file, "map.yaml");
    EXPECT_EQ(d.all()[0].offset, 3u);
  }
}

std::string be32(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

TEST(BitmapImage, HeadersDeclaringAbsurdSizesAreRefusedBeforeDecoding) {
  TempDir dir;
  std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + "IHDR" + be32(20000) + be32(20000) + "\x08";
  std::string jpeg = std::string("\xff\xd8\xff\xe0\x00\x04xx\xff\xc0\x00\x11\x08\x75\x30\x75\x30", 17) + "xxxx";
  std::string bmp = "BM" + std::string(12, '\0') + std::string("\x28\0\0\0\x20\x4e\0\0\x20\x4e\0\0", 12);
  for (const std::string& bytes : {png, jpeg, bmp}) {
    WorldDiagnostics d;
    std::string path = dir.write("huge", bytes);
    EXPECT_FALSE(read_map_image(path, "x", 0, d));
    ASSERT_EQ(d.all().size(), 1u);
    EXPECT_NE(d.all()[0].message.find("pixels, more than spbd loads"), std::string::npos) << d.all()[0].message;
  }
}

TEST(BitmapImage, AnyBytesGiveAnImageOrAnErrorNeverACrash) {
  // Mostly PNM; a few PNG for libpng (whose complaints spbd keeps off stderr), and the
  // starts of BMP and JPEG, which spbd refuses.
  TempDir dir;
  std::mt19937 random(7);
  const std::vector<std::string> pnm = {"", "P5 ", "P2\n", "P6 4 4 255\n", "P1 ", "P4 9 9\n", "P3 2 2 9 "};
  const std::vector<std::string> others = {"BM", std::string("\x89PNG\r\n\x1a\n", 8), "\xff\xd8\xff"};
  for (int i = 0; i < 312; ++i) {
    std::string bytes =
        i < 300 ? pnm[static_cast<size_t>(i) % pnm.size()] : others[static_cast<size_t>(i) % others.size()];
    for (size_t n = random() % 64; n > 0; --n)
      bytes += static_cast<char>(random() % 3 ? '0' + random() % 10 : random() % 256);
    WorldDiagnostics d;
    auto image = read_map_image(dir.write("any", bytes), "x", 0, d);
    EXPECT_TRUE(image ? !d.has_errors() : d.has_errors());
    if (image) {
      EXPECT_EQ(image->samples.size(), static_cast<size_t>(image->width * image->height * image->channels));
    }
  }
}

TEST(BitmapPolygon, ARectangleOnTheLatticeFillsExactlyItsCellsEitherWinding) {
  for (bool clockwise : {false, true}) {
    OccupancyGrid grid(5, 4, 0.5, 0, 0);
    Polygon square = {{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}};
    if (clockwise) std::reverse(square.begin(), square.end());
    rasterise_polygon(grid, square);
    EXPECT_EQ(drawing(grid), (std::vector<std::string>{".....", ".##..", ".##..", "....."})) << clockwise;
  }
}

TEST(BitmapPolygon, ATriangleMarksTheCellsItCovers) {
  OccupancyGrid grid(6, 4, 1, 0, 0);
  rasterise_polygon(grid, {{0.5, 0.5}, {5.5, 0.5}, {0.5, 3.5}});
  EXPECT_EQ(drawing(grid), (std::vector<std::string>{"##....", "###...", "#####.", "######"}));
}

TEST(BitmapPolygon, PolygonsThinnerThanACellStillMarkTheCellsTheyRunThrough) {
  OccupancyGrid sliver(6, 3, 0.5, 0, 0);
  rasterise_polygon(sliver, {{0.1, 0.7}, {2.9, 0.7}, {2.9, 0.71}, {0.1, 0.71}});
  EXPECT_EQ(drawing(sliver), (std::vector<std::string>{"......", "######", "......"}));
  OccupancyGrid line(6, 3, 0.5, 0, 0);
  rasterise_polygon(line, {{0.25, 0.25}, {2.75, 1.25}});  // no area at all
  EXPECT_EQ(drawing(line), (std::vector<std::string>{"....##", ".####.", "##...."}));
  OccupancyGrid point(3, 3, 1, 0, 0);
  rasterise_polygon(point, {{1.5, 2.5}});
  EXPECT_EQ(drawing(point), (std::vector<std::string>{".#.", "...", "..."}));
}

TEST(BitmapPolygon, FarAwayHugeAndNonFinitePointsAreClippedOrIgnored) {
  OccupancyGrid grid(4, 4, 1, 0, 0);
  rasterise_polygon(grid, {{-1e12, -1e12}, {1e12, -1e12}, {1e12, 1e12}, {-1e12, 1e12}});
  EXPECT_EQ(grid.occupied_count(), 16u);
  OccupancyGrid other(4, 4, 1, 0, 0);
  rasterise_polygon(other, {{-1e300, 0.5}, {1e300, 0.5}, {1e300, 0.6}});
  rasterise_polygon(other, {{1e6, 1e6}, {1e6 + 1, 1e6}, {1e6, 1e6 + 1}});
  rasterise_polygon(other, {{0, 0}, {NAN, 1}, {1, 1}});
  rasterise_polygon(other, {});
  EXPECT_LE(other.occupied_count(), 4u);  // at most the row the sliver crosses
}

TEST(BitmapBlocks, StageScalesAModelsBlocksToItsSizeThenPlacesThem) {
  std::vector<Polygon> blocks = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{1, 0}, {2, 0}, {2, 0.5}}};
  auto placed = place_stage_blocks(blocks, 4, 2, 10, 20, 0);
  ASSERT_EQ(placed.size(), 2u);
  EXPECT_EQ(placed[0], (Polygon{{8, 19}, {10, 19}, {10, 21}, {8, 21}}));
  EXPECT_EQ(placed[1], (Polygon{{10, 19}, {12, 19}, {12, 20}}));
  auto turned = place_stage_blocks(blocks, 4, 2, 10, 20, std::numbers::pi / 2);
  EXPECT_NEAR(turned[0][0].first, 11, 1e-12);  // (-2, -1) turned a quarter: (1, -2)
  EXPECT_NEAR(turned[0][0].second, 18, 1e-12);
}

}  // namespace
}  // namespace spbd::world

namespace spbd::world {
namespace {

TEST(BitmapBody, DarkRunsBecomeRectanglesCentredOnTheBodyAndMergedDownwards) {
  // A 4 x 3 image, 4 x 3 m: a bar over the full top row, a 2-pixel block below at the
  // left (two rows of the same run, merged), and a lone pixel at the bottom right.
  TempDir dir;
  std::string path = dir.write("body.pgm", std::string("P5 4 3 255\n") + std::string(4, '\0') +
                                               std::string("\0\0\xff\xff", 4) + std::string("\0\0\xff\0", 4));
  WorldDiagnostics d;
  auto blocks = load_stage_bitmap_blocks(path, 4, 3, d);
  ASSERT_TRUE(blocks) << d.render();
  using P = std::pair<double, double>;
  ASSERT_EQ(blocks->size(), 3u);
  EXPECT_EQ((*blocks)[0], (Polygon{P{-2, 0.5}, P{2, 0.5}, P{2, 1.5}, P{-2, 1.5}}));
  EXPECT_EQ((*blocks)[1], (Polygon{P{-2, -1.5}, P{0, -1.5}, P{0, 0.5}, P{-2, 0.5}}));
  EXPECT_EQ((*blocks)[2], (Polygon{P{1, -1.5}, P{2, -1.5}, P{2, -0.5}, P{1, -0.5}}));
}

TEST(BitmapBody, APictureOfNoiseIsRefusedRatherThanStallingTheSimulation) {
  // A checkerboard of 300 x 300 pixels: 45,000 separate dark pixels.
  std::string pixels;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 300; ++x) pixels += static_cast<char>((x + y) % 2 ? 255 : 0);
  TempDir dir;
  std::string path = dir.write("noise.pgm", "P5 300 300 255\n" + pixels);
  WorldDiagnostics d;
  EXPECT_FALSE(load_stage_bitmap_blocks(path, 1, 1, d));
  ASSERT_EQ(d.all().size(), 1u);
  EXPECT_EQ(d.all()[0].message,
            "the image has more than 10000 separate dark rectangles, more than spbd takes for a model's body (a "
            "floorplan may have any number)");
  EXPECT_TRUE(load_stage_bitmap(path, 1, 1, 0, 0, 0.01, d));  // as a floorplan it is fine
}

}  // namespace
}  // namespace spbd::world
