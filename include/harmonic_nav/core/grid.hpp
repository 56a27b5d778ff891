// The one grid type of harmonic_nav.
//
// A Grid<T> is a row-major array of width x height cells with a metric frame: `resolution`
// metres per cell and an `origin` pose, which is the pose of the lower-left corner of cell (0, 0)
// in the map frame -- exactly nav_msgs/OccupancyGrid's MapMetaData. Cell (x, y) is column x,
// row y; row 0 is the lower edge of the map (the image's bottom row), and cell (x, y) is stored
// at index y * width + x, as in nav_msgs/OccupancyGrid::data.
//
// The core knows nothing of ROS; this header uses the standard library only.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace harmonic_nav {

/// A planar pose: position [m] and heading [rad], counter-clockwise from the x axis.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// Integer cell coordinates: x is the column, y the row (row 0 at the bottom).
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell& a, const Cell& b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(const Cell& a, const Cell& b) { return !(a == b); }
};

/// Occupancy values, as nav_msgs/OccupancyGrid uses them: -1 unknown, 0 free ... 100 occupied.
namespace occupancy {
constexpr std::int8_t kUnknown = -1;
constexpr std::int8_t kFree = 0;
constexpr std::int8_t kOccupied = 100;
}  // namespace occupancy

/// Size and metric frame of a grid (nav_msgs/MapMetaData without the time stamp).
struct GridInfo {
  int width = 0;            ///< cells along x (columns)
  int height = 0;           ///< cells along y (rows)
  double resolution = 1.0;  ///< [m/cell], > 0
  Pose2D origin;            ///< pose of the lower-left corner of cell (0, 0) in the map frame

  std::size_t size() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  bool empty() const { return width <= 0 || height <= 0; }

  bool inBounds(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  bool inBounds(const Cell& c) const { return inBounds(c.x, c.y); }

  /// Row-major index of cell (x, y); the cell must be in bounds.
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  }
  std::size_t index(const Cell& c) const { return index(c.x, c.y); }
  Cell cellOf(std::size_t idx) const {
    return Cell{static_cast<int>(idx % static_cast<std::size_t>(width)),
                static_cast<int>(idx / static_cast<std::size_t>(width))};
  }

  /// World (map frame) point -> continuous grid coordinates in cells (cell (i, j) spans
  /// [i, i+1) x [j, j+1)). Handles a rotated origin.
  void worldToGrid(double wx, double wy, double& gx, double& gy) const {
    const double dx = wx - origin.x, dy = wy - origin.y;
    const double c = std::cos(origin.yaw), s = std::sin(origin.yaw);
    gx = (c * dx + s * dy) / resolution;
    gy = (-s * dx + c * dy) / resolution;
  }
  /// Continuous grid coordinates [cells] -> world point.
  void gridToWorld(double gx, double gy, double& wx, double& wy) const {
    const double c = std::cos(origin.yaw), s = std::sin(origin.yaw);
    const double lx = gx * resolution, ly = gy * resolution;
    wx = origin.x + c * lx - s * ly;
    wy = origin.y + s * lx + c * ly;
  }
  /// The cell containing a world point; false when it lies outside the grid (cell still set).
  bool worldToCell(double wx, double wy, Cell& cell) const {
    double gx = 0.0, gy = 0.0;
    worldToGrid(wx, wy, gx, gy);
    if (!std::isfinite(gx) || !std::isfinite(gy)) return false;
    const double fx = std::floor(gx), fy = std::floor(gy);
    if (fx < -2e9 || fx > 2e9 || fy < -2e9 || fy > 2e9) return false;
    cell = Cell{static_cast<int>(fx), static_cast<int>(fy)};
    return inBounds(cell);
  }
  /// World coordinates of the centre of a cell.
  void cellToWorld(const Cell& cell, double& wx, double& wy) const {
    gridToWorld(cell.x + 0.5, cell.y + 0.5, wx, wy);
  }
  Pose2D cellCentre(const Cell& cell) const {
    Pose2D p;
    cellToWorld(cell, p.x, p.y);
    return p;
  }

  /// Throws std::invalid_argument naming the bad field.
  void validate() const {
    if (width < 0 || height < 0)
      throw std::invalid_argument("GridInfo: width and height must be >= 0 (got " +
                                  std::to_string(width) + " x " + std::to_string(height) + ")");
    if (!(resolution > 0.0) || !std::isfinite(resolution))
      throw std::invalid_argument("GridInfo.resolution must be a finite number > 0 (got " +
                                  std::to_string(resolution) + ")");
    if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(origin.yaw))
      throw std::invalid_argument("GridInfo.origin must be finite");
  }

  bool sameFrame(const GridInfo& o) const {
    return width == o.width && height == o.height && resolution == o.resolution &&
           origin.x == o.origin.x && origin.y == o.origin.y && origin.yaw == o.origin.yaw;
  }
};

/// A row-major grid of T with a metric frame.
template <class T>
class Grid {
 public:
  using value_type = T;

  Grid() = default;
  explicit Grid(const GridInfo& info, const T& fill = T()) : info_(info) {
    info_.validate();
    data_.assign(info_.size(), fill);
  }
  Grid(int width, int height, double resolution = 1.0, const T& fill = T()) {
    info_.width = width;
    info_.height = height;
    info_.resolution = resolution;
    info_.validate();
    data_.assign(info_.size(), fill);
  }
  /// Adopts `data`, which must hold width * height values in row-major order.
  Grid(const GridInfo& info, std::vector<T> data) : info_(info), data_(std::move(data)) {
    info_.validate();
    if (data_.size() != info_.size())
      throw std::invalid_argument(
          "Grid: data has " + std::to_string(data_.size()) +
          " values, expected width*height = " + std::to_string(info_.size()));
  }

  const GridInfo& info() const { return info_; }
  int width() const { return info_.width; }
  int height() const { return info_.height; }
  double resolution() const { return info_.resolution; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }
  bool inBounds(int x, int y) const { return info_.inBounds(x, y); }
  bool inBounds(const Cell& c) const { return info_.inBounds(c); }
  std::size_t index(int x, int y) const { return info_.index(x, y); }
  std::size_t index(const Cell& c) const { return info_.index(c); }

  T& operator()(int x, int y) { return data_[info_.index(x, y)]; }
  const T& operator()(int x, int y) const { return data_[info_.index(x, y)]; }
  T& operator[](const Cell& c) { return data_[info_.index(c)]; }
  const T& operator[](const Cell& c) const { return data_[info_.index(c)]; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

  /// Bounds-checked access; throws std::out_of_range naming the cell.
  T& at(int x, int y) {
    check(x, y);
    return (*this)(x, y);
  }
  const T& at(int x, int y) const {
    check(x, y);
    return (*this)(x, y);
  }
  /// The value at (x, y), or `outside` when the cell is out of bounds.
  T get(int x, int y, const T& outside) const { return inBounds(x, y) ? (*this)(x, y) : outside; }

  std::vector<T>& data() { return data_; }
  const std::vector<T>& data() const { return data_; }
  typename std::vector<T>::iterator begin() { return data_.begin(); }
  typename std::vector<T>::iterator end() { return data_.end(); }
  typename std::vector<T>::const_iterator begin() const { return data_.begin(); }
  typename std::vector<T>::const_iterator end() const { return data_.end(); }

  void fill(const T& v) { data_.assign(data_.size(), v); }

  /// Calls f(x, y, value&) for every cell, row by row from the bottom.
  template <class F>
  void forEach(F&& f) {
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) f(x, y, (*this)(x, y));
  }
  template <class F>
  void forEach(F&& f) const {
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) f(x, y, (*this)(x, y));
  }

  /// A grid of another type with the same frame.
  template <class U>
  Grid<U> like(const U& fill = U()) const {
    return Grid<U>(info_, fill);
  }

 private:
  void check(int x, int y) const {
    if (!inBounds(x, y))
      throw std::out_of_range("Grid: cell (" + std::to_string(x) + ", " + std::to_string(y) +
                              ") is outside " + std::to_string(info_.width) + " x " +
                              std::to_string(info_.height));
  }

  GridInfo info_;
  std::vector<T> data_;
};

/// nav_msgs/OccupancyGrid's cell type: -1 unknown, 0..100 probability of occupancy in percent.
using OccupancyGrid = Grid<std::int8_t>;

/// The 8 neighbour offsets, orthogonal ones first: E, N, W, S, NE, NW, SW, SE.
constexpr int kNeighbourDx[8] = {1, 0, -1, 0, 1, -1, -1, 1};
constexpr int kNeighbourDy[8] = {0, 1, 0, -1, 1, 1, -1, -1};

}  // namespace harmonic_nav
