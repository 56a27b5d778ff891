// A potential sampled on a Grid<double> (e.g. the harmonic potential) as a Field.
//
// Grid values are taken at cell centres. At a point q of the map frame:
//   value     bilinear interpolation of the four surrounding cell-centre values;
//   gradient  bilinear interpolation of the central-difference gradients at those centres (the
//             seed 000 way of answering a steering request), rotated into the map frame;
//   Hessian   bilinear interpolation of the central second differences (d2/dx2, d2/dy2 and the
//             mixed difference over the four diagonal neighbours), rotated into the map frame.
// For a quadratic potential all three are exact; for a smooth one their error is O(h^2) with h the
// resolution. At the grid border and next to non-finite cells the first differences fall back to
// one-sided ones and the second differences to 0. Points outside the grid are clamped to the
// outermost cell centres.
//
// Header-only; standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "harmonic_nav/core/fields/field.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {
namespace fields {

class GridField : public Field {
 public:
  explicit GridField(Grid<double> grid) : g_(std::move(grid)) {
    if (g_.empty()) throw std::invalid_argument("GridField: the grid is empty");
    const double c = std::cos(g_.info().origin.yaw), s = std::sin(g_.info().origin.yaw);
    R_ << c, -s, s, c;
  }
  const Grid<double>& grid() const { return g_; }

  FieldSample sample(const Vec2& q) const override {
    int i0, j0;
    double fx, fy;
    locate(q, i0, j0, fx, fy);
    const int i1 = std::min(i0 + 1, g_.width() - 1), j1 = std::min(j0 + 1, g_.height() - 1);
    const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
    FieldSample s;
    s.value = w00 * at(i0, j0) + w10 * at(i1, j0) + w01 * at(i0, j1) + w11 * at(i1, j1);
    Vec2 g = w00 * grad(i0, j0) + w10 * grad(i1, j0) + w01 * grad(i0, j1) + w11 * grad(i1, j1);
    Mat2 H = w00 * hess(i0, j0) + w10 * hess(i1, j0) + w01 * hess(i0, j1) + w11 * hess(i1, j1);
    const double h = g_.resolution();
    s.gradient = R_ * g / h;
    s.hessian = R_ * H * R_.transpose() / (h * h);
    return s;
  }
  double value(const Vec2& q) const override {
    int i0, j0;
    double fx, fy;
    locate(q, i0, j0, fx, fy);
    const int i1 = std::min(i0 + 1, g_.width() - 1), j1 = std::min(j0 + 1, g_.height() - 1);
    return (1 - fx) * (1 - fy) * at(i0, j0) + fx * (1 - fy) * at(i1, j0) +
           (1 - fx) * fy * at(i0, j1) + fx * fy * at(i1, j1);
  }

 private:
  // Cell-centre lattice coordinates of q: sample (i, j) is the centre of cell (i, j).
  void locate(const Vec2& q, int& i0, int& j0, double& fx, double& fy) const {
    double gx, gy;
    g_.info().worldToGrid(q.x(), q.y(), gx, gy);
    const double u = std::clamp(gx - 0.5, 0.0, static_cast<double>(g_.width() - 1));
    const double v = std::clamp(gy - 0.5, 0.0, static_cast<double>(g_.height() - 1));
    i0 = std::min(static_cast<int>(std::floor(u)), std::max(0, g_.width() - 2));
    j0 = std::min(static_cast<int>(std::floor(v)), std::max(0, g_.height() - 2));
    fx = g_.width() > 1 ? u - i0 : 0.0;
    fy = g_.height() > 1 ? v - j0 : 0.0;
  }
  double at(int i, int j) const { return g_(i, j); }
  bool ok(int i, int j) const { return g_.inBounds(i, j) && std::isfinite(g_(i, j)); }
  // First difference along one axis [per cell].
  double d1(int i, int j, int dx, int dy) const {
    const bool p = ok(i + dx, j + dy), m = ok(i - dx, j - dy), c = ok(i, j);
    if (p && m) return 0.5 * (at(i + dx, j + dy) - at(i - dx, j - dy));
    if (p && c) return at(i + dx, j + dy) - at(i, j);
    if (m && c) return at(i, j) - at(i - dx, j - dy);
    return 0.0;
  }
  Vec2 grad(int i, int j) const { return Vec2(d1(i, j, 1, 0), d1(i, j, 0, 1)); }
  Mat2 hess(int i, int j) const {
    Mat2 H = Mat2::Zero();
    if (!ok(i, j)) return H;
    if (ok(i + 1, j) && ok(i - 1, j)) H(0, 0) = at(i + 1, j) - 2 * at(i, j) + at(i - 1, j);
    if (ok(i, j + 1) && ok(i, j - 1)) H(1, 1) = at(i, j + 1) - 2 * at(i, j) + at(i, j - 1);
    if (ok(i + 1, j + 1) && ok(i - 1, j - 1) && ok(i + 1, j - 1) && ok(i - 1, j + 1))
      H(0, 1) = H(1, 0) =
          0.25 * (at(i + 1, j + 1) - at(i + 1, j - 1) - at(i - 1, j + 1) + at(i - 1, j - 1));
    return H;
  }

  Grid<double> g_;
  Mat2 R_;
};

}  // namespace fields
}  // namespace harmonic_nav
