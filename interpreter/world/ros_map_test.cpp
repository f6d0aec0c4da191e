// Unit tests of ROS map_server maps: placement, thresholds and modes as map_server reads
// them, image paths, and bad YAML pinned with file:line:col and caret.
#include "spbd/world/ros_map.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

namespace spbd::world {
namespace {

namespace fs = std::filesystem;

// The images tests/maps/make_fixtures.py writes, and a map as map_saver writes one.
const fs::path kFixtures = (fs::path(__FILE__).parent_path() / "../../tests/maps").lexically_normal();

// A fresh folder under the temp folder, removed with the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "spbd_ros_map_XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    fs::path path = path_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << bytes;
    return path.string();
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string greymap(int width, int height, const std::vector<int>& values) {
  std::string out = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  for (int v : values) out += static_cast<char>(v);
  return out;
}

// A map file with map_server's usual values, some of them replaced.
std::string yaml(const std::string& image, const std::string& more = "",
                 const std::string& thresholds = "occupied_thresh: 0.65\nfree_thresh: 0.196\n") {
  return "image: " + image + "\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n" + thresholds + more;
}

// The grid's cells from the top row, as '#' (occupied) and '.'.
std::vector<std::string> drawing(const OccupancyGrid& grid) {
  std::vector<std::string> rows;
  for (int cy = grid.height() - 1; cy >= 0; --cy) {
    std::string row;
    for (int cx = 0; cx < grid.width(); ++cx) row += grid.occupied(cx, cy) ? '#' : '.';
    rows.push_back(row);
  }
  return rows;
}

// Loads the map; its diagnostics rendered with the temp folder left out.
struct Loaded {
  std::optional<RosMap> map;
  std::string diagnostics;
};

Loaded load(const TempDir& dir, const std::string& yaml_path) {
  WorldDiagnostics d;
  Loaded out{load_ros_map(yaml_path, d), d.render()};
  for (size_t at; (at = out.diagnostics.find(dir.path() + "/")) != std::string::npos;)
    out.diagnostics.erase(at, dir.path().size() + 1);
  return out;
}

Loaded load(const TempDir& dir, const std::string& yaml_text, const std::string& image) {
  dir.write("m.pgm", image);
  return load(dir, dir.write("map.yaml", yaml_text));
}

TEST(RosMap, CellCentresLandWhereMapServerPutsThemTheTopRowHighest) {
  TempDir dir;
  auto [map, diagnostics] = load(dir,
                                 "image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
                                 "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
                                 greymap(3, 2,
                                         {0, 255, 255,  //
                                          255, 255, 0}));
  ASSERT_TRUE(map) << diagnostics;
  EXPECT_EQ(diagnostics, "");
  const OccupancyGrid& g = map->grid;
  EXPECT_EQ(g.width(), 3);
  EXPECT_EQ(g.height(), 2);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.5);
  EXPECT_DOUBLE_EQ(g.origin_x(), -1);  // the lower-left corner of the lower-left pixel
  EXPECT_DOUBLE_EQ(g.origin_y(), 2);
  EXPECT_TRUE(g.occupied(0, 1));  // the image's top-left pixel
  EXPECT_TRUE(g.occupied(2, 0));  // its bottom-right one
  EXPECT_EQ(g.occupied_count(), 2u);
  EXPECT_TRUE(g.occupied_at(-1 + 0.25, 2 + 0.75));  // cell centres: origin + (i + 0.5) * resolution
  EXPECT_TRUE(g.occupied_at(-1 + 1.25, 2 + 0.25));
  EXPECT_FALSE(g.occupied_at(-1 + 0.25, 2 + 0.25));
  EXPECT_EQ(map->image_path, dir.path() + "/m.pgm");
}

TEST(RosMap, NegateMakesBlackFreeAndWhiteOccupied) {
  TempDir dir;
  auto plain = load(dir, yaml("m.pgm"), greymap(2, 1, {0, 255}));
  auto negated = load(dir, "negate: 1\n" + yaml("m.pgm").replace(yaml("m.pgm").find("negate: 0\n"), 10, ""),
                      greymap(2, 1, {0, 255}));
  ASSERT_TRUE(plain.map && negated.map) << plain.diagnostics << negated.diagnostics;
  EXPECT_EQ(drawing(plain.map->grid), (std::vector<std::string>{"#."}));
  EXPECT_EQ(drawing(negated.map->grid), (std::vector<std::string>{".#"}));
}

TEST(RosMap, OnlyPixelsStrictlyBelowTheFreeThresholdAreFree) {
  // p = (255 - v) / 255: 205 -> 0.196, 204 -> 0.2 (at free_thresh: unknown), 102 -> 0.6 (at
  // occupied_thresh: unknown, not occupied), 101 -> 0.604 (occupied). Only free is free.
  TempDir dir;
  std::vector<int> values = {205, 204, 103, 102, 101};
  auto at = load(dir, yaml("m.pgm", "", "occupied_thresh: 0.6\nfree_thresh: 0.2\n"), greymap(5, 1, values));
  ASSERT_TRUE(at.map) << at.diagnostics;
  EXPECT_EQ(drawing(at.map->grid), (std::vector<std::string>{".####"}));
  auto higher = load(dir, yaml("m.pgm", "", "occupied_thresh: 0.6\nfree_thresh: 0.2000001\n"), greymap(5, 1, values));
  ASSERT_TRUE(higher.map) << higher.diagnostics;
  EXPECT_EQ(drawing(higher.map->grid), (std::vector<std::string>{"..###"}));
}

TEST(RosMap, TrinaryModeAveragesAlphaInScaleAndRawDoNot) {
  // White transparent, grey 128 opaque, black opaque (tests/maps/ros_rgba.png).
  TempDir dir;
  std::string image = (kFixtures / "ros_rgba.png").string();
  auto trinary = load(dir, dir.write("t.yaml", yaml(image)));
  auto scale = load(dir, dir.write("s.yaml", yaml(image, "mode: scale\n")));
  auto raw = load(dir, dir.write("r.yaml", yaml(image, "mode: raw\n")));
  ASSERT_TRUE(trinary.map && scale.map && raw.map) << trinary.diagnostics << scale.diagnostics << raw.diagnostics;
  EXPECT_EQ(drawing(trinary.map->grid), (std::vector<std::string>{"###"}));  // (255*3 + 0) / 4: p = 0.25
  EXPECT_EQ(drawing(scale.map->grid), (std::vector<std::string>{".##"}));    // 255: p = 0; 128: a cost
  EXPECT_EQ(drawing(raw.map->grid), (std::vector<std::string>{"##."}));      // the value: only 0 is free
}

TEST(RosMap, ColourChannelsAreAveragedAndGreyWithAlphaIsWidenedToRgba) {
  TempDir dir;
  auto rgb = load(dir, dir.write("a.yaml", yaml((kFixtures / "ros_rgb.png").string())));
  ASSERT_TRUE(rgb.map) << rgb.diagnostics;
  EXPECT_EQ(drawing(rgb.map->grid), (std::vector<std::string>{"#."}));  // averages 170 and 236.7
  std::string grey_alpha = (kFixtures / "ros_grey_alpha.png").string();
  auto trinary = load(dir, dir.write("b.yaml", yaml(grey_alpha)));
  auto scale = load(dir, dir.write("c.yaml", yaml(grey_alpha, "mode: scale\n")));
  ASSERT_TRUE(trinary.map && scale.map) << trinary.diagnostics << scale.diagnostics;
  EXPECT_EQ(drawing(trinary.map->grid), (std::vector<std::string>{"##"}));
  EXPECT_EQ(drawing(scale.map->grid), (std::vector<std::string>{".#"}));
  auto wide = load(dir, dir.write("d.yaml", yaml((kFixtures / "ros_grey16.png").string())));
  ASSERT_TRUE(wide.map) << wide.diagnostics;
  EXPECT_EQ(drawing(wide.map->grid), (std::vector<std::string>{".#"}));
}

TEST(RosMap, RawModeIsFreeOnlyWhereTheValueIsZero) {
  TempDir dir;
  auto raw = load(dir, yaml("m.pgm", "mode: raw\n"), greymap(3, 1, {0, 1, 255}));
  ASSERT_TRUE(raw.map) << raw.diagnostics;
  EXPECT_EQ(drawing(raw.map->grid), (std::vector<std::string>{".##"}));
  auto negated = load(dir, "negate: 1\nmode: raw\n" + yaml("m.pgm").replace(yaml("m.pgm").find("negate: 0\n"), 10, ""),
                      greymap(3, 1, {0, 1, 255}));
  ASSERT_TRUE(negated.map) << negated.diagnostics;
  EXPECT_EQ(drawing(negated.map->grid), (std::vector<std::string>{"##."}));
}

TEST(RosMap, AMapAsMapSaverWritesItLoads) {
  TempDir dir;
  auto saved = load(dir, (kFixtures / "saver_map.yaml").string());
  ASSERT_TRUE(saved.map) << saved.diagnostics;
  EXPECT_EQ(saved.diagnostics, "");
  EXPECT_EQ(saved.map->image_path, (kFixtures / "saver_map.pgm").string());
  EXPECT_DOUBLE_EQ(saved.map->grid.resolution(), 0.05);
  EXPECT_DOUBLE_EQ(saved.map->grid.origin_x(), -0.5);
  EXPECT_DOUBLE_EQ(saved.map->grid.origin_y(), -0.25);
  // 254 is free; 205 (p = 0.19608 > 0.196) unknown, so occupied; 0 occupied.
  EXPECT_EQ(drawing(saved.map->grid), (std::vector<std::string>{"...#", ".###", "####"}));
}

TEST(RosMap, ImagePathsAreRelativeToTheYamlFilesFolderUnlessAbsolute) {
  TempDir dir;
  dir.write("img/m.pgm", greymap(1, 1, {0}));
  auto relative = load(dir, dir.write("maps/floor/map.yaml", yaml("../../img/m.pgm")));
  ASSERT_TRUE(relative.map) << relative.diagnostics;
  EXPECT_EQ(relative.map->image_path, dir.path() + "/maps/floor/../../img/m.pgm");
  auto absolute = load(dir, dir.write("maps/abs.yaml", yaml(dir.path() + "/img/m.pgm")));
  ASSERT_TRUE(absolute.map) << absolute.diagnostics;
  EXPECT_EQ(absolute.map->image_path, dir.path() + "/img/m.pgm");
}

TEST(RosMap, AMissingImageIsAnErrorAtTheImageKeyNamingThePathTried) {
  TempDir dir;
  auto missing = load(dir, dir.write("maps/map.yaml", yaml("nope.pgm")));
  EXPECT_FALSE(missing.map);
  EXPECT_EQ(missing.diagnostics,
            "maps/map.yaml:1:8: error: cannot read the image 'maps/nope.pgm': No such file or directory\n"
            "  image: nope.pgm\n"
            "         ^\n");
}

TEST(RosMap, AMissingOrUnreadableYamlFileIsAnErrorAboutTheWholeFile) {
  TempDir dir;
  EXPECT_EQ(load(dir, dir.path() + "/none.yaml").diagnostics,
            "none.yaml: error: cannot read the map file: No such file or directory\n");
  EXPECT_EQ(load(dir, dir.path()).diagnostics,
            dir.path() + ": error: cannot read the map file: it is not a regular file\n");
}

struct BadYaml {
  std::string text;      // written as map.yaml, beside a 1 x 1 m.pgm
  std::string expected;  // the diagnostics, rendered
  bool loads = false;    // warnings only
};

class RosMapLine : public testing::TestWithParam<BadYaml> {};

TEST_P(RosMapLine, DiagnosticsArePinnedWithFileLineColumnAndCaret) {
  TempDir dir;
  auto loaded = load(dir, GetParam().text, greymap(1, 1, {255}));
  EXPECT_EQ(loaded.diagnostics, GetParam().expected);
  EXPECT_EQ(loaded.map.has_value(), GetParam().loads);
}

const std::string kNeeds = "' (map_server needs image, resolution, origin, negate, occupied_thresh and free_thresh)\n";

INSTANTIATE_TEST_SUITE_P(
    RosMapYaml, RosMapLine,
    testing::Values(
        BadYaml{yaml("m.pgm").replace(25, 3, "abc"),
                "map.yaml:2:13: error: resolution must be a number, got 'abc'\n  resolution: abc\n              ^\n"},
        BadYaml{yaml("m.pgm").replace(25, 3, "-0.05"),
                "map.yaml:2:13: error: resolution must be positive (metres a pixel), got '-0.05'\n"
                "  resolution: -0.05\n              ^\n"},
        BadYaml{yaml("m.pgm").replace(25, 3, ".nan"),
                "map.yaml:2:13: error: resolution must be finite, got '.nan'\n  resolution: .nan\n              ^\n"},
        BadYaml{yaml("m.pgm", "", "occupied_thresh: 0.65\n"),
                "map.yaml:1:1: error: missing key 'free_thresh" + kNeeds + "  image: m.pgm\n  ^\n"},
        BadYaml{"", "map.yaml:1:1: error: missing key 'image" + kNeeds + "  \n  ^\n" +
                        "map.yaml:1:1: error: missing key 'resolution" + kNeeds + "  \n  ^\n" +
                        "map.yaml:1:1: error: missing key 'origin" + kNeeds + "  \n  ^\n" +
                        "map.yaml:1:1: error: missing key 'negate" + kNeeds + "  \n  ^\n" +
                        "map.yaml:1:1: error: missing key 'occupied_thresh" + kNeeds + "  \n  ^\n" +
                        "map.yaml:1:1: error: missing key 'free_thresh" + kNeeds + "  \n  ^\n"},
        BadYaml{yaml("m.pgm", "color: red\n"),
                "map.yaml:7:1: warning: unknown key 'color' (map_server ignores it)\n  color: red\n  ^\n", true},
        BadYaml{yaml("m.pgm", "", "occupied_thresh: 0.65\nfree_thres: 0.196\n"),
                "map.yaml:1:1: error: missing key 'free_thresh" + kNeeds + "  image: m.pgm\n  ^\n" +
                    "map.yaml:6:1: warning: unknown key 'free_thres' (map_server ignores it); did you mean "
                    "'free_thresh'?\n  free_thres: 0.196\n  ^\n"},
        BadYaml{yaml("m.pgm", "mode: binary\n"),
                "map.yaml:7:7: error: mode must be trinary, scale or raw, got 'binary'\n  mode: binary\n        ^\n"},
        BadYaml{yaml("m.pgm").replace(37, 15, "[1, 2]"),
                "map.yaml:3:10: error: origin must be a list of three numbers, [x, y, yaw]\n  origin: [1, 2]\n"
                "           ^\n"},
        BadYaml{
            yaml("m.pgm").replace(37, 15, "[1, 2, 3"),
            std::string("map.yaml:3:9: error: this list is not closed on its line\n  origin: [1, 2, 3\n          ^\n") +
                "map.yaml:1:1: error: missing key 'origin" + kNeeds + "  image: m.pgm\n  ^\n"},
        BadYaml{yaml("m.pgm").replace(37, 15, "[1, x, 0]"),
                "map.yaml:3:13: error: origin's y must be a number, got 'x'\n  origin: [1, x, 0]\n              ^\n"},
        BadYaml{yaml("m.pgm").replace(37, 15, "[1, 2, 0.5]"),
                "map.yaml:3:16: warning: a rotated map (yaw 0.5) is not supported: the map is used unrotated, as "
                "most of ROS uses it\n  origin: [1, 2, 0.5]\n                 ^\n",
                true},
        BadYaml{
            yaml("\"m.pgm"),
            std::string(
                "map.yaml:1:8: error: this quoted string is not closed on its line\n  image: \"m.pgm\n         ^\n") +
                "map.yaml:1:1: error: missing key 'image" + kNeeds + "  image: \"m.pgm\n  ^\n"},
        BadYaml{yaml("m.pgm", "negate: 1\n"),
                "map.yaml:7:1: error: duplicate key 'negate' (first on line 4)\n  negate: 1\n  ^\n"},
        BadYaml{yaml("m.pgm", "just some words\n"),
                "map.yaml:7:1: error: expected 'key: value'\n  just some words\n  ^\n"},
        BadYaml{yaml("m.pgm", "  mode: scale\n"),
                "map.yaml:7:3: error: unexpected indentation: a map file has one 'key: value' a line\n"
                "    mode: scale\n    ^\n"},
        BadYaml{yaml("m.pgm").replace(61, 1, "maybe"),
                "map.yaml:4:9: error: negate must be 0 or 1 (or true or false), got 'maybe'\n  negate: maybe\n"
                "          ^\n"},
        BadYaml{yaml("m.pgm", "mode: {a: 1}\n"),
                "map.yaml:7:7: error: inline maps ('{ ... }') are not supported in a map file\n  mode: {a: 1}\n"
                "        ^\n"},
        BadYaml{yaml("m.pgm", "mode: trinary\x01\n"),
                "map.yaml:7:14: error: a control character (0x01) cannot appear in a map file\n  mode: trinary?\n"
                "               ^\n"},
        BadYaml{yaml("m.pgm", "mode: a: b\n"),
                "map.yaml:7:8: error: ': ' cannot appear in a plain value; quote the value\n  mode: a: b\n"
                "         ^\n"},
        BadYaml{yaml("m.pgm", "---\nmode: raw\n"),
                "map.yaml:7:1: warning: a second YAML document: map_server reads the first only\n  ---\n  ^\n", true},
        BadYaml{yaml("m.pgm", "- 1\n"), "map.yaml:7:1: error: a list item ('- ...') outside a list\n  - 1\n  ^\n"},
        BadYaml{yaml("m.pgm", "mode: \"\\q\"\n"),
                "map.yaml:7:8: error: unknown escape '\\q'\n  mode: \"\\q\"\n         ^\n"}));

TEST(RosMap, QuotesCommentsBlockListsCrlfAndAByteOrderMarkAreRead) {
  TempDir dir;
  dir.write("my map's.pgm", greymap(2, 1, {0, 255}));
  std::string text =
      "\xEF\xBB\xBF# a map\r\n"
      "---\r\n"
      "image: \"my map\\u0027s.pgm\"  # the image\r\n"
      "'resolution': 0.5\r\n"
      "origin:\r\n"
      "  - -1\r\n"
      "  - 2   # y\r\n"
      "  - 0\r\n"
      "negate: false\r\n"
      "occupied_thresh: '0.65'\r\n"
      "free_thresh: 1.96e-1\r\n"
      "mode: trinary\r\n";
  auto loaded = load(dir, dir.write("map.yaml", text));
  ASSERT_TRUE(loaded.map) << loaded.diagnostics;
  EXPECT_EQ(loaded.diagnostics, "");
  EXPECT_EQ(loaded.map->image_path, dir.path() + "/my map's.pgm");
  EXPECT_DOUBLE_EQ(loaded.map->grid.origin_x(), -1);
  EXPECT_DOUBLE_EQ(loaded.map->grid.origin_y(), 2);
  EXPECT_EQ(drawing(loaded.map->grid), (std::vector<std::string>{"#."}));
  auto single = load(dir, dir.write("single.yaml", yaml("'my map''s.pgm'")));
  ASSERT_TRUE(single.map) << single.diagnostics;
  auto hash = load(dir, dir.write("hash.yaml", yaml("m#1.pgm")));  // '#' after no blank is text
  EXPECT_EQ(hash.diagnostics,
            "hash.yaml:1:8: error: cannot read the image 'm#1.pgm': No such file or directory\n"
            "  image: m#1.pgm\n         ^\n");
}

TEST(RosMap, AbsurdImagesAreRefused) {
  TempDir dir;
  auto huge = load(dir, yaml("m.pgm"), "P5\n20000 20000\n255\n");
  EXPECT_FALSE(huge.map);
  EXPECT_EQ(huge.diagnostics,
            "map.yaml:1:8: error: cannot load the image 'm.pgm': it is 20000 x 20000 pixels, more than spbd loads\n"
            "  image: m.pgm\n         ^\n");
}

TEST(RosMap, AnyBytesGiveDiagnosticsNeverACrashOrAHang) {
  TempDir dir;
  dir.write("m.pgm", greymap(2, 2, {0, 255, 255, 0}));
  const std::vector<std::string> pieces = {"image",
                                           "resolution",
                                           "origin",
                                           "negate",
                                           "occupied_thresh",
                                           "free_thresh",
                                           "mode",
                                           ": ",
                                           ":",
                                           " ",
                                           "\t",
                                           "[",
                                           "]",
                                           ",",
                                           "#",
                                           "\"",
                                           "'",
                                           "\\",
                                           "\n",
                                           "\r\n",
                                           "- ",
                                           "---",
                                           "m.pgm",
                                           "0.05",
                                           "-1",
                                           "1e999",
                                           "{",
                                           "}",
                                           "trinary",
                                           "\\u12",
                                           "\xEF\xBB\xBF",
                                           "\xff",
                                           std::string(1, '\0')};
  std::mt19937 random(11);
  for (int i = 0; i < 500; ++i) {
    std::string text = i % 2 ? yaml("m.pgm") : "";
    for (size_t n = random() % 24; n > 0; --n) {
      if (random() % 8)
        text.insert(random() % (text.size() + 1), pieces[random() % pieces.size()]);
      else
        text += static_cast<char>(random() % 256);
    }
    WorldDiagnostics d;
    auto map = load_ros_map(dir.write("any.yaml", text), d);
    EXPECT_TRUE(map || d.has_errors()) << text;
    EXPECT_FALSE(d.render().empty() && !map);
  }
}

}  // namespace
}  // namespace spbd::world
