// harmonic_nav_steering's pictures: a view of the plane, a field drawn over it with its
// obstacles, tracks and markers, and writing them under --out. Part of the tool only.
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "harmonic_nav/core/fields/field.hpp"
#include "harmonic_nav/core/fields/gaussian.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/render.hpp"
#include "harmonic_nav/core/steering/rollout.hpp"
#include "harmonic_nav/core/steering/steepest_descent.hpp"

namespace steering_tool {

using namespace harmonic_nav;
using namespace harmonic_nav::fields;
using namespace harmonic_nav::steering;
using render::Colour;

inline std::string out_dir;

// A rectangular window of the plane rendered at `res` metres per pixel-cell.
struct View {
  double x0, y0, x1, y1, res;
  GridInfo info() const {
    GridInfo g;
    g.resolution = res;
    g.width = static_cast<int>(std::ceil((x1 - x0) / res));
    g.height = static_cast<int>(std::ceil((y1 - y0) / res));
    g.origin = Pose2D{x0, y0, 0.0};
    return g;
  }
};

inline RgbImage drawScene(const Field& f, const View& v,
                          const std::function<bool(const Vec2&)>& blocked, int scale = 1) {
  const GridInfo info = v.info();
  Grid<double> val(info, 0.0);
  Grid<std::uint8_t> occ(info, 0);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      double wx, wy;
      info.cellToWorld(Cell{x, y}, wx, wy);
      const Vec2 q(wx, wy);
      occ(x, y) = blocked && blocked(q) ? 1 : 0;
      val(x, y) = occ(x, y) ? 0.0 : f.value(q);
    }
  RgbImage img(info.width * scale, info.height * scale);
  render::drawField(img, val, scale, [&](int x, int y) { return occ(x, y) == 0; }, false, true);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x)
      if (occ(x, y)) render::fillCell(img, info, scale, x, y, Colour{40, 40, 40});
  return img;
}

inline std::vector<Pose2D> poses(const std::vector<Vec2>& p) {
  std::vector<Pose2D> r;
  for (const Vec2& q : p) r.push_back(Pose2D{q.x(), q.y(), 0.0});
  return r;
}

inline void drawTrack(RgbImage& img, const View& v, const std::vector<Vec2>& path, Colour c,
                      int scale = 1) {
  render::drawPath(img, v.info(), scale, poses(path), c, 2);
}

inline void mark(RgbImage& img, const View& v, const Vec2& q, Colour c, int scale = 1, int r = 4) {
  render::drawMarker(img, v.info(), scale, Pose2D{q.x(), q.y(), 0.0}, c, r);
}

inline void save(const RgbImage& img, const std::string& name) {
  if (out_dir.empty()) return;
  const std::string path = out_dir + "/" + name;
  writePng(img, path);
  std::printf("wrote %s\n", path.c_str());
}

inline const Colour kRed{220, 30, 30}, kBlue{20, 60, 230}, kWhite{255, 255, 255},
    kMagenta{200, 0, 200}, kOrange{250, 140, 0}, kCyan{0, 200, 220}, kBlack{0, 0, 0};

// Seed 002's scene: one Gaussian target, three Gaussian obstacles beside the straight line.
struct PaperScene {
  Vec2 start{0.5, 0.5}, goal{8.0, 4.75};
  std::vector<Vec2> obstacles;
  SumField field;
  PaperScene(double sigma_a = 5.0, double sigma_o = 1.0, double w_o = 0.4, double gap = 0.6) {
    field.add(std::make_shared<GaussianAttractor>(goal, sigma_a));
    const Vec2 u = (goal - start).normalized(), n(-u.y(), u.x());
    const Vec2 mid = start + 0.45 * (goal - start);
    obstacles = {mid + gap * n, mid - gap * n, start + 0.75 * (goal - start) - 0.6 * n};
    for (const Vec2& c : obstacles)
      field.add(std::make_shared<GaussianRepulsor>(c, sigma_o, 1, w_o));
  }
};

// The scene's picture with the steepest-descent track (red), the Newton track (white), the
// obstacles (black), the start (blue) and the goal (magenta).
inline const View kPaperView{0, 0, 9, 6, 0.015};
inline RgbImage drawPaperScene(const PaperScene& sc, const std::vector<Vec2>& steepest,
                               const std::vector<Vec2>& newton) {
  const View& v = kPaperView;
  RgbImage img = drawScene(sc.field, v, {});
  drawTrack(img, v, steepest, kRed);
  drawTrack(img, v, newton, kWhite);
  for (const Vec2& o : sc.obstacles) mark(img, v, o, kBlack, 1, 5);
  mark(img, v, sc.start, kBlue, 1, 6);
  mark(img, v, sc.goal, kMagenta, 1, 6);
  return img;
}

inline void printRow(const char* label, const RolloutResult& r) {
  std::printf("| %-26s | %-9s | %6d | %7.2f | %9.0f | %7d |\n", label, toString(r.status),
              r.metrics.steps, r.metrics.length, deg(r.metrics.total_turning), r.metrics.zigzag);
}

}  // namespace steering_tool
