// map_server map files: YAML metadata (yaml-cpp) and the thresholding of image_loader.cpp;
// map_saver's way of writing a map.
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"
#include "read_file.hpp"

namespace harmonic_nav {

const char* toString(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "unknown";
}

MapMode mapModeFromString(const std::string& s) {
  if (s == "trinary") return MapMode::kTrinary;
  if (s == "scale") return MapMode::kScale;
  if (s == "raw") return MapMode::kRaw;
  throw std::invalid_argument("unknown map mode '" + s + "' (expected trinary, scale or raw)");
}

namespace {

// The shortest %g form that reads back as the same double (0.7, not 0.69999999999999996).
std::string fmt(double v) {
  char buf[64];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v || std::isnan(v)) break;
  }
  return buf;
}

}  // namespace

void MapMetadata::validate() const {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument("MapMetadata.resolution must be a finite number > 0 (got " +
                                fmt(resolution) + ")");
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(origin.yaw))
    throw std::invalid_argument("MapMetadata.origin must be finite (got [" + fmt(origin.x) + ", " +
                                fmt(origin.y) + ", " + fmt(origin.yaw) + "])");
  if (!(occupied_thresh >= 0.0 && occupied_thresh <= 1.0))
    throw std::invalid_argument("MapMetadata.occupied_thresh must be in [0, 1] (got " +
                                fmt(occupied_thresh) + ")");
  if (!(free_thresh >= 0.0 && free_thresh <= 1.0))
    throw std::invalid_argument("MapMetadata.free_thresh must be in [0, 1] (got " +
                                fmt(free_thresh) + ")");
  if (!(free_thresh < occupied_thresh))
    throw std::invalid_argument("MapMetadata.free_thresh (" + fmt(free_thresh) +
                                ") must be below occupied_thresh (" + fmt(occupied_thresh) + ")");
  if (mode != MapMode::kTrinary && mode != MapMode::kScale && mode != MapMode::kRaw)
    throw std::invalid_argument("MapMetadata.mode is not a MapMode value");
}

void MapSaveOptions::validate() const {
  if (threshold_free < 0 || threshold_free > 100)
    throw std::invalid_argument("MapSaveOptions.threshold_free must be in [0, 100] (got " +
                                std::to_string(threshold_free) + ")");
  if (threshold_occupied < 0 || threshold_occupied > 100)
    throw std::invalid_argument("MapSaveOptions.threshold_occupied must be in [0, 100] (got " +
                                std::to_string(threshold_occupied) + ")");
  if (threshold_free >= threshold_occupied)
    throw std::invalid_argument("MapSaveOptions.threshold_free (" + std::to_string(threshold_free) +
                                ") must be below threshold_occupied (" +
                                std::to_string(threshold_occupied) + ")");
}

// ------------------------------------------------------------------------------------------
// Thresholding (map_server/src/image_loader.cpp, ROS 1 noetic)

OccupancyGrid imageToOccupancy(const Image8& image, const MapMetadata& meta,
                               const std::string& name) {
  try {
    meta.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(name, "metadata", e.what());
  }
  const int n = image.channels;
  if (image.width <= 0 || image.height <= 0 || n < 1 || n > 4 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * n)
    throw InputError(name, "image", "image is empty or malformed (" + std::to_string(image.width) +
                                        " x " + std::to_string(image.height) + " x " +
                                        std::to_string(n) + " channels, " +
                                        std::to_string(image.pixels.size()) + " bytes)");
  GridInfo info;
  info.width = image.width;
  info.height = image.height;
  info.resolution = meta.resolution;
  info.origin = meta.origin;
  OccupancyGrid grid(info, std::int8_t(0));

  // SDL gives an alpha mask to 4-channel surfaces only (grey+alpha PNGs arrive as RGBA); a
  // hand-made 2-channel image counts as grey+alpha too.
  const bool has_amask = n == 2 || n == 4;
  const int avg_channels = (meta.mode == MapMode::kTrinary || !has_amask) ? n : n - 1;
  const double occ_th = meta.occupied_thresh, free_th = meta.free_thresh;
  // The value depends only on the channel sum and on whether alpha < 1, so it is tabulated
  // once per sum with map_server's own expression.
  auto cell = [&](int color_sum, bool alpha_below_one) -> std::int8_t {
    double color_avg = color_sum / static_cast<double>(avg_channels);
    if (meta.negate) color_avg = 255 - color_avg;
    unsigned char value = 0;
    if (meta.mode == MapMode::kRaw) {
      value = static_cast<unsigned char>(color_avg);
    } else {
      const double occ = (255 - color_avg) / 255.0;
      if (occ > occ_th) {
        value = 100;
      } else if (occ < free_th) {
        value = 0;
      } else if (meta.mode == MapMode::kTrinary || alpha_below_one) {
        value = static_cast<unsigned char>(-1);
      } else {
        const double ratio = (occ - free_th) / (occ_th - free_th);
        value = static_cast<unsigned char>(1 + 98 * ratio);
      }
    }
    // nav_msgs/OccupancyGrid's data is int8[]: the byte is kept, 128..255 read as negative.
    return static_cast<std::int8_t>(value);
  };
  const int max_sum = 255 * avg_channels;
  std::vector<std::int8_t> lut_opaque(static_cast<std::size_t>(max_sum) + 1);
  std::vector<std::int8_t> lut_transparent(static_cast<std::size_t>(max_sum) + 1);
  for (int sum = 0; sum <= max_sum; ++sum) {
    lut_opaque[static_cast<std::size_t>(sum)] = cell(sum, false);
    lut_transparent[static_cast<std::size_t>(sum)] = cell(sum, true);
  }
  for (int j = 0; j < image.height; ++j) {
    std::int8_t* out =
        grid.data().data() + static_cast<std::size_t>(image.height - j - 1) * image.width;
    const std::uint8_t* p = image.pixel(0, j);
    if (n == 1) {
      // alpha = 1 for one-channel images
      for (int i = 0; i < image.width; ++i) out[i] = lut_opaque[p[i]];
      continue;
    }
    for (int i = 0; i < image.width; ++i, p += n) {
      int color_sum = 0;
      for (int k = 0; k < avg_channels; ++k) color_sum += p[k];
      // alpha is the LAST byte of the pixel, also for RGB images (map_server); only alpha == 0
      // is below 1.
      out[i] = (p[n - 1] < 1 ? lut_transparent : lut_opaque)[static_cast<std::size_t>(color_sum)];
    }
  }
  return grid;
}

// ------------------------------------------------------------------------------------------
// YAML

namespace {

std::string keyWhere(const std::string& key, const YAML::Node& node) {
  std::string w = "key '" + key + "'";
  const YAML::Mark m = node.Mark();
  if (m.line >= 0) w += " (line " + std::to_string(m.line + 1) + ")";
  return w;
}

std::string scalarText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  if (node.IsNull()) return "nothing (null)";
  return "an undefined value";
}


double numberAt(const YAML::Node& node, const std::string& key, const std::string& name) {
  if (!node.IsScalar())
    throw InputError(name, keyWhere(key, node), "expected a number, got " + scalarText(node));
  double v = 0.0;
  if (!YAML::convert<double>::decode(node, v))
    throw InputError(name, keyWhere(key, node),
                     "expected a number, got '" + detail::printable(node.Scalar()) + "'");
  return v;
}

const YAML::Node requireKey(const YAML::Node& doc, const std::string& key,
                            const std::string& name) {
  const YAML::Node node = doc[key];
  if (!node.IsDefined() || node.IsNull())
    throw InputError(name, "key '" + key + "'",
                     "missing: a map_server YAML needs image, resolution, origin, negate, "
                     "occupied_thresh and free_thresh");
  return node;
}

}  // namespace

MapMetadata parseMapYaml(const std::string& text, const std::string& name) {
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const std::string where = e.mark.line >= 0 ? "line " + std::to_string(e.mark.line + 1) : "";
    throw InputError(name, where, "not valid YAML: " + e.msg);
  } catch (const std::exception& e) {
    throw InputError(name, "", std::string("not valid YAML: ") + e.what());
  }
  if (!doc.IsMap())
    throw InputError(name, "", "not a map_server YAML file: the document is " + scalarText(doc) +
                                   ", expected a mapping with keys image, resolution, origin, ...");
  MapMetadata meta;
  try {
    // image
    {
      const YAML::Node node = requireKey(doc, "image", name);
      if (!node.IsScalar() || node.Scalar().empty())
        throw InputError(name, keyWhere("image", node),
                         "expected a file name, got " +
                             (node.IsScalar() ? std::string("an empty string") : scalarText(node)));
      meta.image = node.Scalar();
    }
    // resolution
    {
      const YAML::Node node = requireKey(doc, "resolution", name);
      const double r = numberAt(node, "resolution", name);
      if (!(r > 0.0) || !std::isfinite(r))
        throw InputError(
            name, keyWhere("resolution", node),
            "must be a finite number > 0 [m/cell], got '" + detail::printable(node.Scalar()) + "'");
      meta.resolution = r;
    }
    // origin [x, y, yaw]
    {
      const YAML::Node node = requireKey(doc, "origin", name);
      if (!node.IsSequence() || node.size() != 3)
        throw InputError(name, keyWhere("origin", node),
                         "expected a sequence [x, y, yaw] of 3 numbers, got " +
                             (node.IsSequence() ? std::to_string(node.size()) + " elements"
                                                : scalarText(node)));
      double o[3];
      for (std::size_t i = 0; i < 3; ++i) {
        const YAML::Node e = node[i];
        o[i] = numberAt(e, "origin", name);
        if (!std::isfinite(o[i]))
          throw InputError(name, keyWhere("origin", e),
                           "element " + std::to_string(i) + " must be finite, got '" +
                               detail::printable(e.Scalar()) + "'");
      }
      meta.origin = Pose2D{o[0], o[1], o[2]};
    }
    // negate: 0/1 (map_server reads an int) or true/false
    {
      const YAML::Node node = requireKey(doc, "negate", name);
      if (!node.IsScalar())
        throw InputError(name, keyWhere("negate", node),
                         "expected 0, 1, true or false, got " + scalarText(node));
      int iv = 0;
      bool bv = false;
      if (YAML::convert<int>::decode(node, iv)) {
        if (iv != 0 && iv != 1)
          throw InputError(
              name, keyWhere("negate", node),
              "expected 0, 1, true or false, got '" + detail::printable(node.Scalar()) + "'");
        meta.negate = iv != 0;
      } else if (YAML::convert<bool>::decode(node, bv)) {
        meta.negate = bv;
      } else {
        throw InputError(
            name, keyWhere("negate", node),
            "expected 0, 1, true or false, got '" + detail::printable(node.Scalar()) + "'");
      }
    }
    // thresholds
    for (const char* key : {"occupied_thresh", "free_thresh"}) {
      const YAML::Node node = requireKey(doc, key, name);
      const double v = numberAt(node, key, name);
      if (!(v >= 0.0 && v <= 1.0))
        throw InputError(
            name, keyWhere(key, node),
            "must be a probability in [0, 1], got '" + detail::printable(node.Scalar()) + "'");
      (std::strcmp(key, "free_thresh") == 0 ? meta.free_thresh : meta.occupied_thresh) = v;
    }
    if (!(meta.free_thresh < meta.occupied_thresh))
      throw InputError(name, keyWhere("free_thresh", doc["free_thresh"]),
                       "free_thresh " + fmt(meta.free_thresh) +
                           " must be below occupied_thresh " + fmt(meta.occupied_thresh));
    // mode (optional)
    {
      const YAML::Node node = doc["mode"];
      if (node.IsDefined() && !node.IsNull()) {
        if (!node.IsScalar())
          throw InputError(name, keyWhere("mode", node),
                           "expected trinary, scale or raw, got " + scalarText(node));
        try {
          meta.mode = mapModeFromString(node.Scalar());
        } catch (const std::invalid_argument&) {
          throw InputError(name, keyWhere("mode", node),
                           "unknown mode '" + detail::printable(node.Scalar()) +
                               "' (expected trinary, scale or raw)");
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? "line " + std::to_string(e.mark.line + 1) : "",
                     "unexpected YAML structure: " + e.msg);
  }
  try {
    meta.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(name, "", e.what());
  }
  return meta;
}

// ------------------------------------------------------------------------------------------

namespace {

std::string dirName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string baseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string stripExtension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path;
  return path.substr(0, dot);
}

}  // namespace

LoadedMap loadMap(const std::string& yaml_path) {
  LoadedMap out;
  out.yaml_path = yaml_path;
  out.meta = parseMapYaml(detail::readWholeFile(yaml_path, "map YAML file"), yaml_path);
  // map_server: a path not starting with '/' is relative to the YAML file's folder.
  out.image_path =
      out.meta.image[0] == '/' ? out.meta.image : dirName(yaml_path) + "/" + out.meta.image;
  {
    struct stat st;
    if (::stat(out.image_path.c_str(), &st) != 0) {
      const int err = errno;
      throw InputError(yaml_path, "key 'image'",
                       "cannot open image file '" + out.image_path + "': " + std::strerror(err));
    }
    if (S_ISDIR(st.st_mode))
      throw InputError(yaml_path, "key 'image'",
                       "image path '" + out.image_path + "' is a directory");
  }
  const Image8 image = readImage(out.image_path);
  out.grid = imageToOccupancy(image, out.meta, out.image_path);
  return out;
}

OccupancyCounts countOccupancy(const OccupancyGrid& grid, int threshold_free,
                               int threshold_occupied) {
  OccupancyCounts c;
  for (const std::int8_t v : grid) {
    if (v >= 0 && v <= threshold_free)
      ++c.free;
    else if (v >= threshold_occupied)
      ++c.occupied;
    else
      ++c.unknown;
  }
  return c;
}

// ------------------------------------------------------------------------------------------
// Writing (map_server/src/map_saver.cpp)

namespace {

// The shortest of %.6f (map_saver's format) and %.17g that reads back as the same double.
std::string yamlNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%f", v);
  if (std::strtod(buf, nullptr) == v) return buf;
  for (int prec = 7; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  return buf;
}

}  // namespace

void saveMap(const OccupancyGrid& grid, const std::string& yaml_path,
             const MapSaveOptions& options) {
  try {
    options.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(yaml_path, "options", e.what());
  }
  if (grid.empty()) throw InputError(yaml_path, "", "cannot save an empty grid");
  const GridInfo& info = grid.info();
  const std::string image_path = stripExtension(yaml_path) + (options.png ? ".png" : ".pgm");

  // Pixels, top row first: free 254, occupied 0, unknown 205 (map_saver).
  Image8 img;
  img.width = info.width;
  img.height = info.height;
  img.channels = 1;
  img.pixels.resize(info.size());
  for (int y = 0; y < info.height; ++y) {
    const int row = info.height - 1 - y;
    for (int x = 0; x < info.width; ++x) {
      const int v = grid(x, y);
      std::uint8_t px = 205;
      if (v >= 0 && v <= options.threshold_free)
        px = 254;
      else if (v >= options.threshold_occupied)
        px = 0;
      img.pixels[static_cast<std::size_t>(row) * info.width + x] = px;
    }
  }
  if (options.png) {
    writePng(img, image_path);
  } else {
    std::ofstream out(image_path, std::ios::binary);
    if (!out) {
      const int err = errno;
      throw InputError(image_path, "", std::string("cannot write PGM: ") +
                                           (err ? std::strerror(err) : "unknown error"));
    }
    char header[128];
    std::snprintf(header, sizeof(header),
                  "P5\n# CREATOR: harmonic_nav saveMap %.3f m/pix\n%d %d\n255\n", info.resolution,
                  info.width, info.height);
    out << header;
    out.write(reinterpret_cast<const char*>(img.pixels.data()),
              static_cast<std::streamsize>(img.pixels.size()));
    if (!out) throw InputError(image_path, "", "write error");
  }

  std::ofstream yaml(yaml_path);
  if (!yaml) {
    const int err = errno;
    throw InputError(yaml_path, "", std::string("cannot write map YAML: ") +
                                        (err ? std::strerror(err) : "unknown error"));
  }
  // Unlike map_saver, the image is named by its base name, so the YAML still finds it when it
  // was saved into another folder; numbers are written so that they read back exactly.
  yaml << "image: " << baseName(image_path) << "\n"
       << "resolution: " << yamlNumber(info.resolution) << "\n"
       << "origin: [" << yamlNumber(info.origin.x) << ", " << yamlNumber(info.origin.y) << ", "
       << yamlNumber(info.origin.yaw) << "]\n"
       << "negate: 0\n"
       << "occupied_thresh: " << occupancy::kOccupiedThresh << "\n"  // map_saver: 0.65, 0.196
       << "free_thresh: " << occupancy::kFreeThresh << "\n\n";
  if (!yaml) throw InputError(yaml_path, "", "write error");
}

}  // namespace harmonic_nav
