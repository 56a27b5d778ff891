// map_server map files: YAML keys, image decoding with SDL_image's channel layout, map_server's
// thresholding, map_saver's writing, and the errors on bad input.
//
// Oracles: (1) the real ROS maps in maps/, counted here straight from the PGM bytes with an
// integer form of map_server's rule, and counted once independently with numpy (constants
// below); (2) crafted 4 x 2 images written by test/data/maps/make_images.py with zlib and
// struct only, whose expected cells are worked out by hand from image_loader.cpp's formula in
// the comments next to them.
#include "input_error.hpp"
#include "harmonic_nav/core/map_io.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace hn = harmonic_nav;

namespace {

const std::string kData = HARMONIC_NAV_TEST_DATA;
const std::string kMaps = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps";
const std::string kShared = HARMONIC_NAV_SHARED_MAPS;

std::string crafted(const std::string& name) { return kData + "/maps/" + name; }

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// A fresh temporary folder for the round-trip tests.
std::string tempDir() {
  char tmpl[] = "/tmp/hn_test_map_io_XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  return d ? std::string(d) : std::string("/tmp");
}

hn::MapMetadata meta(hn::MapMode mode, bool negate = false, double occ = 0.65, double fr = 0.196) {
  hn::MapMetadata m;
  m.image = "x";
  m.resolution = 0.05;
  m.mode = mode;
  m.negate = negate;
  m.occupied_thresh = occ;
  m.free_thresh = fr;
  return m;
}

/// Checks a 4 x 2 grid against the image's top and bottom rows (image top = grid row 1).
void expectCells(const hn::OccupancyGrid& g, const std::vector<int>& top,
                 const std::vector<int>& bottom, const std::string& what) {
  ASSERT_EQ(g.width(), 4) << what;
  ASSERT_EQ(g.height(), 2) << what;
  for (int x = 0; x < 4; ++x) {
    EXPECT_EQ(static_cast<int>(g(x, 1)), top[x]) << what << ": image top row, x = " << x;
    EXPECT_EQ(static_cast<int>(g(x, 0)), bottom[x]) << what << ": image bottom row, x = " << x;
  }
}

hn::OccupancyGrid thresholdFile(const std::string& name, hn::MapMode mode, bool negate = false) {
  return hn::imageToOccupancy(hn::readImage(crafted(name)), meta(mode, negate), name);
}

using harmonic_nav_test::expectInputError;

// ---- raw PGM oracle --------------------------------------------------------------------

struct RawPgm {
  int width = 0, height = 0;
  std::vector<unsigned char> bytes;  // top row first
};

// A deliberately plain P5 reader (header tokens, '#' comments), separate from the library's.
RawPgm readRawPgm(const std::string& path) {
  const std::string s = slurp(path);
  RawPgm p;
  std::size_t i = 2;
  long vals[3];
  for (int k = 0; k < 3; ++k) {
    for (;;) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i < s.size() && s[i] == '#') {
        while (i < s.size() && s[i] != '\n') ++i;
        continue;
      }
      break;
    }
    long v = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])))
      v = v * 10 + (s[i++] - '0');
    vals[k] = v;
  }
  ++i;  // the single whitespace after maxval
  p.width = static_cast<int>(vals[0]);
  p.height = static_cast<int>(vals[1]);
  p.bytes.assign(s.begin() + static_cast<long>(i), s.end());
  return p;
}

struct RosMap {
  const char* yaml;
  int width, height;
  // Counts computed once with numpy, independently of this project, by
  //   /usr/bin/python3 -c "import numpy as np,re; b=open('maps/X.pgm','rb').read();
  //     t=re.sub(rb'#[^\n]*\n',b'\n',b[:200]).split(); w,h=int(t[1]),int(t[2]);
  //     p=(255-np.frombuffer(b[-w*h:],np.uint8).astype(float))/255;
  //     print(w,h,(p<0.196).sum(),(p>0.65).sum(),((p>=0.196)&(p<=0.65)).sum())"
  std::size_t free, occupied, unknown;
  double free_share, occupied_share, unknown_share;  // maps/SOURCES.md (percent), +-1
};

const RosMap kRosMaps[] = {
    {"lse_arena/lse_arena.yaml", 80, 60, 4455, 345, 0, 92.8, 7.2, 0.0},
    {"turtlebot3_world/map.yaml", 384, 384, 7903, 870, 138683, -1, -1, 94.0},
    {"intel_lab/intel.yaml", 888, 848, 212980, 12855, 527189, -1, -1, 70.0},
    {"willow_full/willow-full-0.05.yaml", 1165, 945, 549308, 13459, 538158, 50.0, -1, 49.0},
};

}  // namespace

// ------------------------------------------------------------------------------------------
// Real maps

TEST(RosMaps, EveryMapLoadsWithMapServerCounts) {
  for (const RosMap& m : kRosMaps) {
    SCOPED_TRACE(m.yaml);
    const hn::LoadedMap lm = hn::loadMap(kMaps + "/" + m.yaml);
    ASSERT_EQ(lm.grid.width(), m.width);
    ASSERT_EQ(lm.grid.height(), m.height);
    EXPECT_EQ(lm.meta.mode, hn::MapMode::kTrinary);
    const hn::OccupancyCounts c = hn::countOccupancy(lm.grid, 0, 100);
    EXPECT_EQ(c.free, m.free);
    EXPECT_EQ(c.occupied, m.occupied);
    EXPECT_EQ(c.unknown, m.unknown);
    EXPECT_EQ(c.free + c.occupied + c.unknown, lm.grid.size());
    const double n = static_cast<double>(lm.grid.size());
    if (m.free_share >= 0) { EXPECT_NEAR(100.0 * c.free / n, m.free_share, 1.0); }
    if (m.occupied_share >= 0) { EXPECT_NEAR(100.0 * c.occupied / n, m.occupied_share, 1.0); }
    if (m.unknown_share >= 0) { EXPECT_NEAR(100.0 * c.unknown / n, m.unknown_share, 1.0); }
  }
}

TEST(RosMaps, CellByCellEqualsIntegerFormOfMapServerRule) {
  // With occupied_thresh 0.65 and free_thresh 0.196: p = (255 - v) / 255 > 0.65 <=> v <= 89,
  // p < 0.196 <=> v >= 206. Image row r is grid row height - 1 - r.
  for (const RosMap& m : kRosMaps) {
    SCOPED_TRACE(m.yaml);
    const hn::LoadedMap lm = hn::loadMap(kMaps + "/" + m.yaml);
    const RawPgm raw = readRawPgm(lm.image_path);
    ASSERT_EQ(raw.width, m.width);
    ASSERT_EQ(raw.height, m.height);
    ASSERT_EQ(raw.bytes.size(), static_cast<std::size_t>(m.width) * m.height);
    std::size_t mismatches = 0;
    for (int r = 0; r < raw.height; ++r)
      for (int x = 0; x < raw.width; ++x) {
        const int v = raw.bytes[static_cast<std::size_t>(r) * raw.width + x];
        const int expected = v <= 89 ? 100 : (v >= 206 ? 0 : -1);
        if (lm.grid(x, raw.height - 1 - r) != expected) ++mismatches;
      }
    EXPECT_EQ(mismatches, 0u);
  }
}

TEST(RosMaps, MetadataAndRelativeImagePath) {
  const hn::LoadedMap tb = hn::loadMap(kMaps + "/turtlebot3_world/map.yaml");
  EXPECT_EQ(tb.meta.image, "./map.pgm");
  EXPECT_EQ(tb.image_path, kMaps + "/turtlebot3_world/./map.pgm");
  EXPECT_DOUBLE_EQ(tb.grid.resolution(), 0.05);
  EXPECT_DOUBLE_EQ(tb.grid.info().origin.x, -10.0);
  EXPECT_DOUBLE_EQ(tb.grid.info().origin.y, -10.0);
  EXPECT_DOUBLE_EQ(tb.meta.occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(tb.meta.free_thresh, 0.196);
  EXPECT_FALSE(tb.meta.negate);
}

TEST(RosMaps, SharedCopiesEqualTheRepositoryCopies) {
  const std::string shared_ros = kShared + "/ros";
  if (!exists(shared_ros))
    GTEST_SKIP() << "../shared/maps is absent (" << shared_ros << "); skipped";
  for (const RosMap& m : kRosMaps) {
    SCOPED_TRACE(m.yaml);
    const std::string path = shared_ros + "/" + m.yaml;
    if (!exists(path)) continue;
    const hn::LoadedMap a = hn::loadMap(path);
    const hn::LoadedMap b = hn::loadMap(kMaps + "/" + m.yaml);
    EXPECT_EQ(a.grid.data(), b.grid.data());
  }
}

// ------------------------------------------------------------------------------------------
// Crafted images: PNG colour types as SDL_image lays them out

TEST(ImageDecode, ChannelLayoutFollowsSdlImage) {
  struct Case {
    const char* file;
    int channels;
    bool palette;
  };
  const Case cases[] = {
      {"grey8.png", 1, false},       {"grey1.png", 1, false},   {"grey16.png", 1, false},
      {"grey_alpha8.png", 4, false},  // SDL: png_set_gray_to_rgb -> RGBA
      {"rgb8.png", 3, false},        {"rgba8.png", 4, false},
      {"palette8.png", 1, true},     // indices, not colours
      {"palette8_key.png", 1, true},  // one transparent index: colour key, still indices
      {"palette_alpha.png", 4, false},  // partly transparent entry: expanded to RGBA
      {"palette2.png", 1, true},     {"grey_p2.pgm", 1, false},  {"grey_p5_max15.pgm", 1, false},
      {"grey_p5_16bit.pgm", 1, false}, {"grey8_interlaced.png", 1, false},
      {"rgb_p6.ppm", 3, false},        {"rgb_p3.ppm", 3, false},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const hn::Image8 img = hn::readImage(crafted(c.file));
    EXPECT_EQ(img.width, 4);
    EXPECT_EQ(img.height, 2);
    EXPECT_EQ(img.channels, c.channels);
    EXPECT_EQ(img.pixels.size(), 8u * c.channels);
    EXPECT_EQ(!img.palette.empty(), c.palette);
  }
}

TEST(ImageDecode, PixelValues) {
  // grey 1-bit expands to 0 / 255; 16-bit keeps the high byte (libpng strip_16, as SDL).
  EXPECT_EQ(hn::readImage(crafted("grey1.png")).pixels,
            (std::vector<std::uint8_t>{0, 255, 0, 255, 255, 255, 0, 0}));
  EXPECT_EQ(hn::readImage(crafted("grey16.png")).pixels,
            (std::vector<std::uint8_t>{0, 0x59, 0x5A, 0x80, 0xCD, 0xCE, 0xFE, 0xFF}));
  // grey+alpha (0,255) -> RGBA (0,0,0,255)
  const hn::Image8 ga = hn::readImage(crafted("grey_alpha8.png"));
  EXPECT_EQ(std::vector<std::uint8_t>(ga.pixels.begin() + 4, ga.pixels.begin() + 8),
            (std::vector<std::uint8_t>{0, 0, 0, 255}));
  // palette: indices in the pixels, inverted grey in the palette
  const hn::Image8 pal = hn::readImage(crafted("palette8.png"));
  EXPECT_EQ(pal.pixels, (std::vector<std::uint8_t>{0, 89, 90, 128, 205, 206, 254, 255}));
  ASSERT_EQ(pal.palette.size(), 256u * 3);
  EXPECT_EQ(pal.palette[3 * 89], 255 - 89);
  // 2-bit palette indices unpacked one per byte
  EXPECT_EQ(hn::readImage(crafted("palette2.png")).pixels,
            (std::vector<std::uint8_t>{0, 1, 2, 3, 3, 2, 1, 0}));
  // palette with translucency expanded: index 1 = (0, 0, 0) with alpha 128
  const hn::Image8 pa = hn::readImage(crafted("palette_alpha.png"));
  EXPECT_EQ(std::vector<std::uint8_t>(pa.pixels.begin() + 4, pa.pixels.begin() + 8),
            (std::vector<std::uint8_t>{0, 0, 0, 128}));
  // PGM: P2 with comments; maxval 15 -> v * 255 / 15; 16-bit -> v * 255 / 65535 truncated
  EXPECT_EQ(hn::readImage(crafted("grey_p2.pgm")).pixels,
            (std::vector<std::uint8_t>{0, 89, 90, 128, 205, 206, 254, 255}));
  EXPECT_EQ(hn::readImage(crafted("grey_p5_max15.pgm")).pixels,
            (std::vector<std::uint8_t>{0, 85, 136, 255, 204, 221, 238, 255}));
  EXPECT_EQ(hn::readImage(crafted("grey_p5_16bit.pgm")).pixels,
            (std::vector<std::uint8_t>{0, 90, 128, 254, 205, 206, 255, 100}));
}

// grey8.png: top row 0 89 90 128, bottom row 205 206 254 255; p = (255 - v) / 255.
//   v = 0: p = 1 > 0.65 -> 100;  v = 89: p = 166/255 = 0.6510 > 0.65 -> 100
//   v = 90: p = 0.6471 -> between; v = 128: p = 0.4980 -> between
//   v = 205: p = 50/255 = 0.19608 >= 0.196 -> between;  v = 206: p = 0.1922 < 0.196 -> 0
// scale: 1 + 98 * (p - 0.196) / 0.454, truncated:
//   v = 90: 1 + 98 * 0.99352 = 98.37 -> 98;  v = 128: 1 + 98 * 0.66528 = 66.20 -> 66
//   v = 205: 1 + 98 * 0.000173 = 1.017 -> 1
// raw: the value stored as int8: 128 -> -128, 205 -> -51, 206 -> -50, 254 -> -2, 255 -> -1
TEST(Threshold, GreyTrinaryScaleRawNegate) {
  expectCells(thresholdFile("grey8.png", hn::MapMode::kTrinary), {100, 100, -1, -1}, {-1, 0, 0, 0},
              "trinary");
  expectCells(thresholdFile("grey8.png", hn::MapMode::kScale), {100, 100, 98, 66}, {1, 0, 0, 0},
              "scale");
  expectCells(thresholdFile("grey8.png", hn::MapMode::kRaw), {0, 89, 90, -128}, {-51, -50, -2, -1},
              "raw");
  // negate: v' = 255 - v: top 255 166 165 127 -> p = 0, 0.349, 0.353, 0.502; bottom 50 49 1 0
  // -> p = 0.804 and above.
  expectCells(thresholdFile("grey8.png", hn::MapMode::kTrinary, true), {0, -1, -1, -1},
              {100, 100, 100, 100}, "negate trinary");
  // negate raw: 255 -> -1, 166 -> -90, 165 -> -91, 127; 50, 49, 1, 0
  expectCells(thresholdFile("grey8.png", hn::MapMode::kRaw, true), {-1, -90, -91, 127},
              {50, 49, 1, 0}, "negate raw");
}

TEST(Threshold, OtherThresholdsInScaleMode) {
  // occupied 0.9, free 0.1: 1 + 98 * (p - 0.1) / 0.8
  //   v = 89: p = 0.65098 -> 68.50 -> 68;  v = 90: p = 0.64706 -> 68.01 -> 68
  //   v = 128: p = 0.49804 -> 49.76 -> 49; v = 205: p = 0.19608 -> 12.77 -> 12
  //   v = 206: p = 0.19216 -> 12.29 -> 12; v = 254: p = 0.0039 < 0.1 -> 0
  const auto g = hn::imageToOccupancy(hn::readImage(crafted("grey8.png")),
                                      meta(hn::MapMode::kScale, false, 0.9, 0.1));
  expectCells(g, {100, 68, 68, 49}, {12, 12, 0, 0}, "scale 0.9/0.1");
}

TEST(Threshold, SixteenBitAndOneBitAndPgmVariants) {
  // grey16.png's high bytes are grey8.png's values (0x59FF -> 89, not the rounded 90).
  expectCells(thresholdFile("grey16.png", hn::MapMode::kTrinary), {100, 100, -1, -1}, {-1, 0, 0, 0},
              "grey16");
  // grey1.png: 0 255 0 255 / 255 255 0 0
  expectCells(thresholdFile("grey1.png", hn::MapMode::kTrinary), {100, 0, 100, 0}, {0, 0, 100, 100},
              "grey1");
  expectCells(thresholdFile("grey_p2.pgm", hn::MapMode::kTrinary), {100, 100, -1, -1},
              {-1, 0, 0, 0}, "P2");
  // maxval 15: 0 85 136 255 / 204 221 238 255 -> p = 1, 0.667, 0.467, 0 / 0.2, 0.133, 0.067, 0
  expectCells(thresholdFile("grey_p5_max15.pgm", hn::MapMode::kTrinary), {100, 100, -1, 0},
              {-1, 0, 0, 0}, "P5 maxval 15");
  // 16-bit PGM: 0 90 128 254 / 205 206 255 100
  expectCells(thresholdFile("grey_p5_16bit.pgm", hn::MapMode::kTrinary), {100, -1, -1, 0},
              {-1, 0, 0, -1}, "P5 16-bit");
}

TEST(Threshold, GreyAlphaIsAveragedAsRgba) {
  // SDL turns grey+alpha into RGBA (g, g, g, a). Trinary averages all 4: (3g + a) / 4.
  //   top (255,255) -> 255 -> 0; (0,255) -> 63.75, p = 0.75 -> 100 [a 2-channel mean would give
  //   127.5 -> unknown]; (0,0) -> 0 -> 100; (255,120) -> 221.25, p = 0.132 -> 0 [2-channel mean
  //   187.5 -> unknown]
  //   bottom (128,255) -> 159.75 p = 0.374; (128,0) -> 96 p = 0.624; (200,0) -> 150 p = 0.412;
  //   (100,255) -> 138.75 p = 0.456: all unknown
  expectCells(thresholdFile("grey_alpha8.png", hn::MapMode::kTrinary), {0, 100, 100, 0},
              {-1, -1, -1, -1}, "GA trinary");
  // Scale averages the 3 colour bytes (= g); alpha < 1 makes a between-value unknown.
  //   (128,255) -> p = 0.498 -> 66; (128,0) -> -1; (200,0) -> p = 0.216, alpha 0 -> -1;
  //   (100,255) -> p = 0.6078 -> 1 + 98 * 0.90714 = 89.9 -> 89
  expectCells(thresholdFile("grey_alpha8.png", hn::MapMode::kScale), {0, 100, 100, 0},
              {66, -1, -1, 89}, "GA scale");
  // Raw: mean of the 3 colour bytes: 255 -> -1, 0, 0, 255 -> -1 / 128 -> -128, -128, 200 -> -56,
  // 100
  expectCells(thresholdFile("grey_alpha8.png", hn::MapMode::kRaw), {-1, 0, 0, -1},
              {-128, -128, -56, 100}, "GA raw");
}

TEST(Threshold, RgbUsesBlueAsAlphaInScaleMode) {
  // rgb8.png top (255,255,255) (0,0,0) (255,0,0) (10,20,30): means 255, 0, 85, 20
  //   -> 0, 100, p = 0.667 -> 100, p = 0.922 -> 100
  // bottom (200,210,0) (128,128,128) (90,90,90) (100,200,50): means 136.67, 128, 90, 116.67
  //   p = 0.464, 0.498, 0.647, 0.542 -> all unknown in trinary mode
  expectCells(thresholdFile("rgb8.png", hn::MapMode::kTrinary), {0, 100, 100, 100},
              {-1, -1, -1, -1}, "RGB trinary");
  // scale: map_server's "alpha" is the last byte, here blue: (200,210,0) has blue 0 -> unknown
  // (map_server quirk); 128 -> 66; 90 -> 98; 116.67 -> 1 + 98 * 0.76318 = 75.8 -> 75
  expectCells(thresholdFile("rgb8.png", hn::MapMode::kScale), {0, 100, 100, 100}, {-1, 66, 98, 75},
              "RGB scale");
  // raw: (unsigned char) mean: 255 -> -1, 0, 85, 20 / 136 -> -120, 128 -> -128, 90, 116
  expectCells(thresholdFile("rgb8.png", hn::MapMode::kRaw), {-1, 0, 85, 20}, {-120, -128, 90, 116},
              "RGB raw");
  // The same pixels as PPM (binary and ASCII) decode to the same bytes and cells.
  const hn::Image8 png = hn::readImage(crafted("rgb8.png"));
  EXPECT_EQ(hn::readImage(crafted("rgb_p6.ppm")).pixels, png.pixels);
  EXPECT_EQ(hn::readImage(crafted("rgb_p3.ppm")).pixels, png.pixels);
  expectCells(thresholdFile("rgb_p6.ppm", hn::MapMode::kScale), {0, 100, 100, 100},
              {-1, 66, 98, 75}, "PPM scale");
}

TEST(Threshold, InterlacedPngEqualsPlain) {
  EXPECT_EQ(hn::readImage(crafted("grey8_interlaced.png")).pixels,
            hn::readImage(crafted("grey8.png")).pixels);
  expectCells(thresholdFile("grey8_interlaced.png", hn::MapMode::kTrinary), {100, 100, -1, -1},
              {-1, 0, 0, 0}, "interlaced");
}

TEST(Threshold, RgbaAlphaInTrinaryMeanButNotInScale) {
  // rgba8.png top (255,255,255,255) (0,0,0,255) (0,0,0,0) (255,255,255,0)
  //   trinary means over 4: 255 -> 0; 63.75 -> 100; 0 -> 100; 191.25, p = 0.25 -> -1
  // bottom (128,128,128,255) (128,128,128,0) (60,90,120,255) (200,100,0,128)
  //   trinary means: 159.75, 96, 131.25, 107 -> p = 0.374, 0.624, 0.485, 0.580 -> all -1
  expectCells(thresholdFile("rgba8.png", hn::MapMode::kTrinary), {0, 100, 100, -1},
              {-1, -1, -1, -1}, "RGBA trinary");
  // scale means over RGB: top 255, 0, 0, 255 -> 0, 100, 100, 0 (alpha matters only between)
  //   bottom 128 (a 255) -> 66; 128 (a 0) -> -1; 90 (a 255) -> 98; 100 (a 128) -> 89
  expectCells(thresholdFile("rgba8.png", hn::MapMode::kScale), {0, 100, 100, 0}, {66, -1, 98, 89},
              "RGBA scale");
}

TEST(Threshold, PaletteIndicesAreWhatMapServerAverages) {
  // palette8.png holds the indices 0 89 90 128 / 205 206 254 255 with colour 255 - index;
  // map_server (through SDL) averages the INDEX, so the cells equal grey8.png's, not the
  // inverted colours'.
  expectCells(thresholdFile("palette8.png", hn::MapMode::kTrinary), {100, 100, -1, -1},
              {-1, 0, 0, 0}, "palette");
  expectCells(thresholdFile("palette8_key.png", hn::MapMode::kTrinary), {100, 100, -1, -1},
              {-1, 0, 0, 0}, "palette with colour key");
  // palette2.png: indices 0..3 -> means 0..3 -> p >= 0.988 -> all occupied, although index 0 is
  // white (the quirk in full).
  expectCells(thresholdFile("palette2.png", hn::MapMode::kTrinary), {100, 100, 100, 100},
              {100, 100, 100, 100}, "2-bit palette");
  // palette_alpha.png is expanded to RGBA: index 0 (255,255,255,255), 1 (0,0,0,128),
  // 2 (128,128,128,255), 3 (90,90,90,255); top 0 1 2 3, bottom 3 2 1 0.
  //   trinary means: 255 -> 0; 32 -> 100; 159.75 -> -1; 131.25 -> -1
  //   scale means: 255 -> 0; 0 -> 100; 128 -> 66; 90 -> 98
  expectCells(thresholdFile("palette_alpha.png", hn::MapMode::kTrinary), {0, 100, -1, -1},
              {-1, -1, 100, 0}, "palette alpha trinary");
  expectCells(thresholdFile("palette_alpha.png", hn::MapMode::kScale), {0, 100, 66, 98},
              {98, 66, 100, 0}, "palette alpha scale");
}

TEST(Threshold, HandMadeTwoChannelImageCountsAsGreyAlpha) {
  hn::Image8 img;
  img.width = 2;
  img.height = 1;
  img.channels = 2;
  // (128, 255): trinary mean (128 + 255) / 2 = 191.5 -> p = 0.249 -> -1; scale mean 128 -> 66
  // (128, 0): scale: alpha 0 -> -1
  img.pixels = {128, 255, 128, 0};
  const auto t = hn::imageToOccupancy(img, meta(hn::MapMode::kTrinary));
  const auto s = hn::imageToOccupancy(img, meta(hn::MapMode::kScale));
  EXPECT_EQ(t(0, 0), -1);
  EXPECT_EQ(s(0, 0), 66);
  EXPECT_EQ(s(1, 0), -1);
}

// ------------------------------------------------------------------------------------------
// YAML

TEST(MapYaml, LoadsCraftedMapWithFrame) {
  const hn::LoadedMap m = hn::loadMap(crafted("grey8.yaml"));
  EXPECT_EQ(m.image_path, crafted("grey8.png"));
  EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.1);
  EXPECT_DOUBLE_EQ(m.grid.info().origin.x, 1.5);
  EXPECT_DOUBLE_EQ(m.grid.info().origin.y, -2.0);
  EXPECT_DOUBLE_EQ(m.grid.info().origin.yaw, 0.3);
  expectCells(m.grid, {100, 100, -1, -1}, {-1, 0, 0, 0}, "grey8.yaml");

  const hn::LoadedMap s = hn::loadMap(crafted("grey8_scale.yaml"));
  EXPECT_EQ(s.meta.mode, hn::MapMode::kScale);
  EXPECT_FALSE(s.meta.negate);
  expectCells(s.grid, {100, 100, 98, 66}, {1, 0, 0, 0}, "grey8_scale.yaml");

  const hn::LoadedMap r = hn::loadMap(crafted("sub/relative.yaml"));
  EXPECT_EQ(r.image_path, crafted("sub/../grey_p2.pgm"));
  expectCells(r.grid, {100, 100, -1, -1}, {-1, 0, 0, 0}, "sub/relative.yaml");
}

TEST(MapYaml, AbsoluteImagePath) {
  const std::string dir = tempDir();
  const std::string yaml = dir + "/abs.yaml";
  std::ofstream(yaml) << "image: " << crafted("grey8.png")
                      << "\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 1\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: raw\n";
  const hn::LoadedMap m = hn::loadMap(yaml);
  EXPECT_EQ(m.image_path, crafted("grey8.png"));
  EXPECT_TRUE(m.meta.negate);
  expectCells(m.grid, {-1, -90, -91, 127}, {50, 49, 1, 0}, "negate raw via YAML");
}

TEST(MapYaml, NegateForms) {
  const std::string base = "image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: ";
  EXPECT_FALSE(hn::parseMapYaml(base + "0\n", "t.yaml").negate);
  EXPECT_TRUE(hn::parseMapYaml(base + "1\n", "t.yaml").negate);
  EXPECT_TRUE(hn::parseMapYaml(base + "true\n", "t.yaml").negate);
  EXPECT_FALSE(hn::parseMapYaml(base + "false\n", "t.yaml").negate);
  expectInputError([&] { hn::parseMapYaml(base + "2\n", "t.yaml"); },
                   {"t.yaml", "key 'negate'", "'2'"});
  expectInputError([&] { hn::parseMapYaml(base + "maybe\n", "t.yaml"); },
                   {"t.yaml", "key 'negate'", "line 6", "'maybe'"});
}

TEST(MapYaml, ErrorsNameFileKeyAndValue) {
  const std::string good = "image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  EXPECT_NO_THROW(hn::parseMapYaml(good, "good.yaml"));
  auto replace = [&](const std::string& key_line, const std::string& with) {
    std::string s = good;
    const std::size_t at = s.find(key_line);
    const std::size_t end = s.find('\n', at);
    return s.replace(at, end - at, with);
  };
  // missing keys
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"})
    expectInputError(
        [&] { hn::parseMapYaml(replace(std::string(key) + ":", "# removed"), "m.yaml"); },
        {"m.yaml", std::string("key '") + key + "'", "missing"});
  expectInputError([&] { hn::parseMapYaml(replace("resolution:", "resolution: 0"), "m.yaml"); },
                   {"m.yaml", "key 'resolution'", "line 2", "'0'"});
  expectInputError([&] { hn::parseMapYaml(replace("resolution:", "resolution: -0.05"), "m.yaml"); },
                   {"m.yaml", "key 'resolution'", "'-0.05'"});
  expectInputError([&] { hn::parseMapYaml(replace("resolution:", "resolution: fine"), "m.yaml"); },
                   {"m.yaml", "key 'resolution'", "'fine'"});
  expectInputError([&] { hn::parseMapYaml(replace("resolution:", "resolution: .nan"), "m.yaml"); },
                   {"m.yaml", "key 'resolution'"});
  expectInputError(
      [&] { hn::parseMapYaml(replace("occupied_thresh:", "occupied_thresh: 1.5"), "m.yaml"); },
      {"m.yaml", "key 'occupied_thresh'", "'1.5'"});
  expectInputError(
      [&] { hn::parseMapYaml(replace("free_thresh:", "free_thresh: -0.1"), "m.yaml"); },
      {"m.yaml", "key 'free_thresh'", "'-0.1'"});
  expectInputError([&] { hn::parseMapYaml(replace("free_thresh:", "free_thresh: 0.7"), "m.yaml"); },
                   {"m.yaml", "key 'free_thresh'", "0.7", "0.65"});
  expectInputError([&] { hn::parseMapYaml(good + "mode: fuzzy\n", "m.yaml"); },
                   {"m.yaml", "key 'mode'", "'fuzzy'"});
  expectInputError([&] { hn::parseMapYaml(replace("origin:", "origin: [0, 0]"), "m.yaml"); },
                   {"m.yaml", "key 'origin'", "2 elements"});
  expectInputError([&] { hn::parseMapYaml(replace("origin:", "origin: [0, x, 0]"), "m.yaml"); },
                   {"m.yaml", "key 'origin'", "'x'"});
  expectInputError([&] { hn::parseMapYaml(replace("image:", "image: ''"), "m.yaml"); },
                   {"m.yaml", "key 'image'", "empty"});
  // not a map at all
  expectInputError([&] { hn::parseMapYaml("just a string\n", "s.yaml"); }, {"s.yaml", "mapping"});
  expectInputError([&] { hn::parseMapYaml("- 1\n- 2\n", "q.yaml"); }, {"q.yaml", "sequence"});
  expectInputError([&] { hn::parseMapYaml("", "e.yaml"); }, {"e.yaml", "null"});
  expectInputError([&] { hn::parseMapYaml("image: [a\nresolution: 1\n", "broken.yaml"); },
                   {"broken.yaml", "line", "not valid YAML"});
  // modes
  EXPECT_EQ(hn::parseMapYaml(good + "mode: scale\n", "m.yaml").mode, hn::MapMode::kScale);
  EXPECT_EQ(hn::parseMapYaml(good + "mode: raw\n", "m.yaml").mode, hn::MapMode::kRaw);
  EXPECT_EQ(hn::parseMapYaml(good + "mode: trinary\n", "m.yaml").mode, hn::MapMode::kTrinary);
  EXPECT_EQ(hn::parseMapYaml(good, "m.yaml").mode, hn::MapMode::kTrinary);
}

TEST(MapYaml, ModeStringsAndValidate) {
  for (hn::MapMode m : {hn::MapMode::kTrinary, hn::MapMode::kScale, hn::MapMode::kRaw})
    EXPECT_EQ(hn::mapModeFromString(hn::toString(m)), m);
  EXPECT_THROW(hn::mapModeFromString("Trinary"), std::invalid_argument);
  hn::MapMetadata m;
  EXPECT_NO_THROW(m.validate());
  m.resolution = 0;
  try {
    m.validate();
    ADD_FAILURE() << "validate accepted resolution 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos);
  }
}

TEST(MapFiles, MissingAndBrokenFilesGiveInputErrors) {
  expectInputError([] { hn::loadMap(crafted("no_such.yaml")); }, {"no_such.yaml", "cannot open"});
  // directories, as the YAML itself, as its image, and as an image file
  expectInputError([] { hn::loadMap(crafted("sub")); }, {"sub", "directory"});
  expectInputError([] { hn::readImage(crafted("sub")); }, {"sub", "directory"});
  {
    const std::string dir = tempDir();
    std::ofstream(dir + "/d.yaml") << "image: .\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    expectInputError([&] { hn::loadMap(dir + "/d.yaml"); }, {"d.yaml", "key 'image'", "directory"});
  }
  expectInputError([] { hn::loadMap(crafted("missing_image.yaml")); },
                   {"missing_image.yaml", "key 'image'", "no_such_image.pgm"});
  expectInputError([] { hn::readImage(crafted("truncated.pgm")); },
                   {"truncated.pgm", "truncated", "expected 8 bytes", "found 5"});
  expectInputError([] { hn::readImage(crafted("truncated.png")); }, {"truncated.png", "PNG"});
  expectInputError([] { hn::readImage(crafted("bad_crc.png")); }, {"bad_crc.png", "CRC"});
  expectInputError([] { hn::readImage(crafted("huge_header.png")); },
                   {"huge_header.png", "100000 x 100000", "exceeds the limit"});
  expectInputError([] { hn::readImage(crafted("over_maxval.pgm")); },
                   {"over_maxval.pgm", "pixel 6", "101", "maxval 100"});
  expectInputError([] { hn::readImage(crafted("not_an_image.pgm")); },
                   {"not_an_image.pgm", "not a PNG or PGM"});
  const std::uint8_t empty[1] = {0};
  expectInputError([&] { hn::decodeImage(empty, 0, "nothing.png"); }, {"nothing.png", "empty"});
  const std::string zero = "P5\n0 3\n255\n";
  expectInputError(
      [&] {
        hn::decodeImage(reinterpret_cast<const std::uint8_t*>(zero.data()), zero.size(), "z.pgm");
      },
      {"z.pgm", "zero size"});
  const std::string maxval0 = "P2\n1 1\n0\n0\n";
  expectInputError(
      [&] {
        hn::decodeImage(reinterpret_cast<const std::uint8_t*>(maxval0.data()), maxval0.size(),
                        "m.pgm");
      },
      {"m.pgm", "maxval", "got 0"});
  const std::string big = "P5\n100000 100000\n255\n";
  expectInputError(
      [&] {
        hn::decodeImage(reinterpret_cast<const std::uint8_t*>(big.data()), big.size(), "b.pgm");
      },
      {"b.pgm", "exceeds the limit"});
  // P2 data that ends early
  const std::string p2 = "P2\n3 1\n255\n1 2";
  expectInputError(
      [&] {
        hn::decodeImage(reinterpret_cast<const std::uint8_t*>(p2.data()), p2.size(), "p2.pgm");
      },
      {"p2.pgm", "truncated", "3 samples expected, found 2"});
}

// ------------------------------------------------------------------------------------------
// Writing

TEST(MapSave, RoundTripGivesTheSameTrinaryGrid) {
  const hn::LoadedMap src = hn::loadMap(kMaps + "/willow_full/willow-full-0.05.yaml");
  const std::string dir = tempDir();
  for (bool png : {false, true}) {
    SCOPED_TRACE(png ? "PNG" : "PGM");
    hn::MapSaveOptions opt;
    opt.png = png;
    const std::string yaml = dir + (png ? "/willow_png.yaml" : "/willow_pgm.yaml");
    hn::saveMap(src.grid, yaml, opt);
    const hn::LoadedMap back = hn::loadMap(yaml);
    EXPECT_EQ(back.image_path, dir + (png ? "/willow_png.png" : "/willow_pgm.pgm"));
    ASSERT_TRUE(back.grid.info().sameFrame(src.grid.info()));
    EXPECT_EQ(back.grid.data(), src.grid.data());
  }
}

TEST(MapSave, MapSaverValuesThresholdsAndExactFrame) {
  hn::GridInfo info;
  info.width = 4;
  info.height = 2;
  info.resolution = 0.025;
  info.origin = {-12.345678901, 3.1, 0.1234567890123};
  // bottom row (grid row 0): 0, 25, 26, 64; top row: 65, 100, -1, -50
  hn::OccupancyGrid g(info, std::vector<std::int8_t>{0, 25, 26, 64, 65, 100, -1, -50});
  const std::string yaml = tempDir() + "/small.yaml";
  hn::saveMap(g, yaml);
  // map_saver: v in [0, 25] -> 254, v >= 65 -> 0, else 205; image top row first
  const hn::Image8 img = hn::readImage(yaml.substr(0, yaml.size() - 5) + ".pgm");
  EXPECT_EQ(img.pixels, (std::vector<std::uint8_t>{0, 0, 205, 205, 254, 254, 205, 205}));
  const std::string text = slurp(yaml);
  EXPECT_NE(text.find("image: small.pgm\n"), std::string::npos) << text;
  EXPECT_NE(text.find("negate: 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("occupied_thresh: 0.65\n"), std::string::npos) << text;
  EXPECT_NE(text.find("free_thresh: 0.196\n"), std::string::npos) << text;
  const hn::LoadedMap back = hn::loadMap(yaml);
  EXPECT_TRUE(back.grid.info().sameFrame(info));  // numbers written so that they read back exactly
  // trinary reading of what was written: 254 -> 0, 0 -> 100, 205 -> -1
  expectCells(back.grid, {100, 100, -1, -1}, {0, 0, -1, -1}, "saved");

  hn::MapSaveOptions bad;
  bad.threshold_free = 70;
  expectInputError([&] { hn::saveMap(g, yaml, bad); }, {"small.yaml", "threshold_free"});
  expectInputError([&] { hn::saveMap(g, "/nonexistent_dir_hn/x.yaml"); },
                   {"/nonexistent_dir_hn/x.pgm"});
}

TEST(WritePng, RgbAndImage8ReadBack) {
  const std::string dir = tempDir();
  hn::RgbImage rgb(3, 2, 10);
  rgb.set(0, 0, 255, 0, 0);
  rgb.set(2, 1, 1, 2, 3);
  hn::writePng(rgb, dir + "/rgb.png");
  const hn::Image8 a = hn::readImage(dir + "/rgb.png");
  EXPECT_EQ(a.channels, 3);
  EXPECT_EQ(a.pixels, rgb.rgb);

  for (int ch : {1, 2, 3, 4}) {
    hn::Image8 img;
    img.width = 3;
    img.height = 2;
    img.channels = ch;
    for (int i = 0; i < 6 * ch; ++i) img.pixels.push_back(static_cast<std::uint8_t>(i * 37 % 256));
    const std::string path = dir + "/c" + std::to_string(ch) + ".png";
    hn::writePng(img, path);
    const hn::Image8 b = hn::readImage(path);
    if (ch == 2) {  // grey+alpha comes back as SDL's RGBA
      ASSERT_EQ(b.channels, 4);
      for (int p = 0; p < 6; ++p) {
        EXPECT_EQ(b.pixels[4 * p], img.pixels[2 * p]);
        EXPECT_EQ(b.pixels[4 * p + 2], img.pixels[2 * p]);
        EXPECT_EQ(b.pixels[4 * p + 3], img.pixels[2 * p + 1]);
      }
    } else {
      EXPECT_EQ(b.channels, ch);
      EXPECT_EQ(b.pixels, img.pixels);
    }
  }
  hn::RgbImage empty;
  expectInputError([&] { hn::writePng(empty, dir + "/e.png"); }, {"e.png", "empty"});
  expectInputError([&] { hn::writePng(rgb, "/nonexistent_dir_hn/r.png"); },
                   {"/nonexistent_dir_hn/r.png"});
}

TEST(CountOccupancy, ThresholdsOfMapSaver) {
  hn::GridInfo info;
  info.width = 7;
  info.height = 1;
  hn::OccupancyGrid g(info, std::vector<std::int8_t>{-1, 0, 25, 26, 64, 65, 100});
  const hn::OccupancyCounts c = hn::countOccupancy(g);  // 25 / 65
  EXPECT_EQ(c.free, 2u);                                // 0, 25
  EXPECT_EQ(c.occupied, 2u);                            // 65, 100
  EXPECT_EQ(c.unknown, 3u);                             // -1, 26, 64
  const hn::OccupancyCounts t = hn::countOccupancy(g, 0, 100);
  EXPECT_EQ(t.free, 1u);
  EXPECT_EQ(t.occupied, 1u);
  EXPECT_EQ(t.unknown, 5u);
}
