// ROS map_server map files: YAML metadata plus a PGM or PNG image, read and written with
// map_server's own rules (image_loader.cpp and map_saver.cpp of ros-planning/navigation).
//
// Errors throw harmonic_nav::InputError naming the file, the key or line, and the bad value.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "harmonic_nav/core/occupancy.hpp"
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
  std::string image;  ///< image path as written in the YAML (relative to it or absolute)
  double resolution = 0.05;        ///< [m/cell], > 0
  Pose2D origin;                   ///< lower-left pixel's pose in the map frame [m, m, rad]
  bool negate = false;             ///< true: white is occupied
  double occupied_thresh = occupancy::kOccupiedThresh;  ///< p > occupied_thresh is occupied
  double free_thresh = occupancy::kFreeThresh;          ///< p < free_thresh is free
  MapMode mode = MapMode::kTrinary;

  /// Throws std::invalid_argument naming the bad field and its value.
  void validate() const;
};

/// An 8-bit image as decoded from the file: rows top first, `channels` bytes per pixel
/// (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA).
///
/// decodeImage() lays the pixels out exactly as SDL_image 1.2 (map_server's loader) hands
/// them to map_server, because map_server averages the raw bytes of each pixel:
///  - PNG grey (any bit depth)         -> 1 channel, the grey value (1/2/4-bit scaled to 0..255)
///  - PNG grey+alpha                   -> 4 channels (grey, grey, grey, alpha): SDL expands it
///                                        to RGBA, so the grey counts three times in an average
///  - PNG RGB                          -> 3 channels (no alpha; a tRNS colour key is ignored)
///  - PNG RGBA                         -> 4 channels
///  - PNG palette                      -> 1 channel holding the palette INDEX (not its colour;
///                                        `palette` gives the colours), unless the tRNS chunk
///                                        has more than one transparent entry or a partly
///                                        transparent one: then 4 channels RGBA
///  - 16-bit PNG samples               -> the high byte (libpng's png_set_strip_16, as SDL)
///  - PGM (P2/P5), PPM (P3/P6)         -> 1 or 3 channels; maxval != 255 scaled v*255/maxval,
///                                        truncated (SDL_image's formula; SDL itself rejects
///                                        maxval > 255, harmonic_nav accepts up to 65535)
/// Images built by hand may also use 2 channels (grey+alpha).
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<std::uint8_t> pixels;  ///< height * width * channels
  /// RGB triples of a PNG palette when `pixels` are palette indices (channels 1); else empty.
  std::vector<std::uint8_t> palette;

  bool hasAlpha() const { return channels == 2 || channels == 4; }
  const std::uint8_t* pixel(int x, int row) const {
    return pixels.data() + (static_cast<std::size_t>(row) * width + x) * channels;
  }
};

/// The largest image decodeImage() accepts by default [pixels] (16384 x 16384).
constexpr std::size_t kDefaultMaxImagePixels = std::size_t(1) << 28;

/// Decodes PGM (P2 or P5, maxval up to 65535; 16-bit values are scaled to 8 bits), PPM (P3,
/// P6) or PNG (grey, grey+alpha, palette, RGB, RGBA; 16-bit reduced to 8) by the file's
/// signature, with SDL_image's channel layout (see Image8). `name` is used in error messages;
/// an image of more than `max_pixels` pixels is refused (InputError).
Image8 decodeImage(const std::uint8_t* data, std::size_t size, const std::string& name,
                   std::size_t max_pixels = kDefaultMaxImagePixels);
/// Reads and decodes an image file.
Image8 readImage(const std::string& path);

/// map_server's thresholding of an image into an occupancy grid (image_loader.cpp of ROS 1
/// noetic, byte for byte): row 0 of the grid is the image's bottom row. The grid's resolution
/// and origin come from `meta`. Per pixel, with n = channels:
///  - average over all n bytes in trinary mode or when the image has no alpha channel
///    (n = 1 or 3), over the first n - 1 bytes otherwise (scale/raw with n = 2 or 4);
///  - alpha = 1 for n = 1, else the LAST byte -- also for RGB images, where map_server takes
///    the blue byte as "alpha" (scale mode: a mid-grey pixel whose blue is 0 becomes -1);
///  - negate: avg = 255 - avg; raw: value = (unsigned char)avg, stored as int8 like
///    nav_msgs' int8[] data, so raw values 128..255 read back as -128..-1;
///  - p = (255 - avg) / 255; p > occupied_thresh -> 100; p < free_thresh -> 0; else -1 in
///    trinary mode or when alpha < 1, else (unsigned char)(1 + 98 * ratio),
///    ratio = (p - free_thresh) / (occupied_thresh - free_thresh).
/// Throws InputError (naming `name`) when the image is empty or malformed.
OccupancyGrid imageToOccupancy(const Image8& image, const MapMetadata& meta,
                               const std::string& name = "");

/// Parses map_server YAML text; `name` is the file name used in error messages. Required
/// keys (as map_server requires them): image, resolution, origin, negate, occupied_thresh,
/// free_thresh; optional: mode (default trinary). `negate` accepts 0/1 and true/false. The
/// image path is kept as written (loadMap resolves it against the YAML's folder).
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
OccupancyCounts countOccupancy(const OccupancyGrid& grid,
                               int threshold_free = occupancy::kFreeThreshold,
                               int threshold_occupied = occupancy::kOccupiedThreshold);

/// How map_saver writes a map.
struct MapSaveOptions {
  int threshold_free =
      occupancy::kFreeThreshold;  ///< value <= this (and >= 0) is written free (254)
  int threshold_occupied =
      occupancy::kOccupiedThreshold;  ///< value >= this is written occupied (0); the rest 205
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
