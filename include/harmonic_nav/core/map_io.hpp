// ROS map_server map files: YAML metadata plus a PGM or PNG image, read and written with
// map_server's own rules (image_loader.cpp and map_saver.cpp of ros-planning/navigation).
//
// Errors throw harmonic_nav::InputError naming the file, the key or line, and the bad value.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {

/// map_server's interpretation modes.
enum class MapMode {
  kTrinary,  ///< free 0, occupied 100, everything between unknown -1
  kScale,    ///< free 0, occupied 100, between: 1 + 98 * ratio; transparent pixels unknown
  kRaw,      ///< the (possibly negated) grey value itself
};
const char* toString(MapMode mode);
/// Parses "trinary", "scale" or "raw"; throws std::invalid_argument otherwise.
MapMode mapModeFromString(const std::string& s);

/// The keys of a map_server YAML file.
struct MapMetadata {
  std::string image;               ///< image path as written in the YAML (relative to it or absolute)
  double resolution = 0.05;        ///< [m/cell], > 0
  Pose2D origin;                   ///< lower-left pixel's pose in the map frame [m, m, rad]
  bool negate = false;             ///< true: white is occupied
  double occupied_thresh = 0.65;   ///< p > occupied_thresh is occupied
  double free_thresh = 0.196;      ///< p < free_thresh is free
  MapMode mode = MapMode::kTrinary;

  /// Throws std::invalid_argument naming the bad field and its value.
  void validate() const;
};

/// An 8-bit image as decoded from the file: rows top first, `channels` bytes per pixel
/// (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA).
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<std::uint8_t> pixels;  ///< height * width * channels

  bool hasAlpha() const { return channels == 2 || channels == 4; }
  const std::uint8_t* pixel(int x, int row) const {
    return pixels.data() + (static_cast<std::size_t>(row) * width + x) * channels;
  }
};

/// Decodes PGM (P2 or P5, maxval up to 65535; 16-bit values are scaled to 8 bits) or PNG
/// (grey, grey+alpha, palette, RGB, RGBA; 16-bit scaled to 8) by the file's signature.
/// `name` is used in error messages.
Image8 decodeImage(const std::uint8_t* data, std::size_t size, const std::string& name);
/// Reads and decodes an image file.
Image8 readImage(const std::string& path);

/// map_server's thresholding of an image into an occupancy grid: row 0 of the grid is the
/// image's bottom row. The grid's resolution and origin come from `meta`.
OccupancyGrid imageToOccupancy(const Image8& image, const MapMetadata& meta,
                               const std::string& name = "");

/// Parses map_server YAML text. `base_dir` resolves a relative image path; `name` is the
/// file name used in error messages.
MapMetadata parseMapYaml(const std::string& text, const std::string& name);

/// A loaded map_server map.
struct LoadedMap {
  OccupancyGrid grid;
  MapMetadata meta;
  std::string yaml_path;   ///< as given
  std::string image_path;  ///< resolved path of the image that was read
};

/// Loads a map_server YAML file and its image (path relative to the YAML's folder).
LoadedMap loadMap(const std::string& yaml_path);

/// Counts of a grid's cells by map_server's trinary reading of OccupancyGrid values.
struct OccupancyCounts {
  std::size_t free = 0;      ///< value 0 .. free threshold (map_saver: <= 25; trinary maps: 0)
  std::size_t occupied = 0;  ///< value >= occupied threshold (map_saver: >= 65; trinary: 100)
  std::size_t unknown = 0;   ///< -1 and the values between
};
OccupancyCounts countOccupancy(const OccupancyGrid& grid, int threshold_free = 25,
                               int threshold_occupied = 65);

/// How map_saver writes a map.
struct MapSaveOptions {
  int threshold_free = 25;       ///< value <= this (and >= 0) is written free (254)
  int threshold_occupied = 65;   ///< value >= this is written occupied (0); the rest 205
  bool png = false;              ///< write PNG instead of PGM (P5)
  void validate() const;
};
/// Writes `grid` as map_saver does: YAML at `yaml_path` and the image beside it (same base
/// name, .pgm or .png), free 254, occupied 0, unknown 205, trinary thresholds 0.65 / 0.196.
void saveMap(const OccupancyGrid& grid, const std::string& yaml_path,
             const MapSaveOptions& options = MapSaveOptions());

/// An RGB picture for the CLI's --out images: rows top first.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< height * width * 3
  RgbImage() = default;
  RgbImage(int w, int h, std::uint8_t grey = 255)
      : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, grey) {}
  void set(int x, int row, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    std::uint8_t* p = rgb.data() + (static_cast<std::size_t>(row) * width + x) * 3;
    p[0] = r;
    p[1] = g;
    p[2] = b;
  }
};
/// Writes an 8-bit RGB PNG; throws InputError when the file cannot be written.
void writePng(const RgbImage& image, const std::string& path);
/// Writes an 8-bit grey (channels 1) or RGB(A) Image8 as PNG.
void writePng(const Image8& image, const std::string& path);

}  // namespace harmonic_nav
