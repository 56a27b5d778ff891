// OctoMap octrees made by the test from point lists: .bt/.ot round trips, height-band
// projection against the point list, and FCL box/cylinder collision against voxel geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <unistd.h>

#include "harmonic_nav/core/collision/octomap.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::octo;
using Key = std::tuple<int, int, int>;

namespace {

constexpr double kRes = 0.1;

Key keyOf(const Eigen::Vector3d& p) {
  return Key{static_cast<int>(std::floor(p.x() / kRes)), static_cast<int>(std::floor(p.y() / kRes)),
             static_cast<int>(std::floor(p.z() / kRes))};
}
Eigen::Vector3d centreOf(int i, int j, int k) {
  return Eigen::Vector3d((i + 0.5) * kRes, (j + 0.5) * kRes, (k + 0.5) * kRes);
}

/// A room corner: a wall at x in [1.0, 1.1), a table top at z in [0.7, 0.8), a lamp at z 2.5.
std::vector<Eigen::Vector3d> scene() {
  std::vector<Eigen::Vector3d> pts;
  for (int j = -10; j < 10; ++j)
    for (int k = 0; k < 15; ++k) pts.push_back(centreOf(10, j, k));
  for (int i = -6; i < -2; ++i)
    for (int j = 3; j < 7; ++j) pts.push_back(centreOf(i, j, 7));
  pts.push_back(centreOf(-8, -8, 25));
  return pts;
}

/// Occupied voxels of the finest level, expanding pruned leaves.
std::set<Key> occupiedKeys(const Octree& t) {
  std::set<Key> s;
  for (const Voxel& v : t.leaves()) {
    if (!v.occupied) continue;
    const int n = static_cast<int>(std::lround(v.size / kRes));
    const Eigen::Vector3d lo = v.centre.array() - 0.5 * v.size;
    const Key k0 = keyOf(lo + Eigen::Vector3d::Constant(0.5 * kRes));
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < n; ++c)
          s.insert(Key{std::get<0>(k0) + a, std::get<1>(k0) + b, std::get<2>(k0) + c});
  }
  return s;
}

std::string tempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/harmonic_nav_octo_" + std::to_string(::getpid()) +
         "_" + name;
}

}  // namespace

TEST(Octree, BuildsFromPointsAndRoundTripsThroughBtAndOt) {
  Octree t(kRes);
  const auto pts = scene();
  t.insertOccupied(pts);
  std::set<Key> want;
  for (const auto& p : pts) want.insert(keyOf(p));
  EXPECT_EQ(occupiedKeys(t), want);
  const OctreeInfo info = t.info();
  EXPECT_DOUBLE_EQ(info.resolution, kRes);
  EXPECT_EQ(info.free_leaves, 0u);
  EXPECT_NEAR(info.max.z(), 2.6, 1e-6);
  EXPECT_EQ(t.at(centreOf(10, 0, 3)), Occupancy::kOccupied);
  EXPECT_EQ(t.at(centreOf(0, 0, 3)), Occupancy::kUnknown);

  for (const std::string ext : {"bt", "ot"}) {
    const std::string path = tempPath("scene." + ext);
    t.save(path);
    const Octree r = Octree::load(path);
    EXPECT_DOUBLE_EQ(r.resolution(), kRes) << ext;
    EXPECT_EQ(occupiedKeys(r), want) << ext;
    EXPECT_EQ(r.info().leaves, info.leaves) << ext;
    std::remove(path.c_str());
  }
}

TEST(Octree, ScansMarkFreeSpaceAlongRays) {
  Octree t(kRes);
  std::vector<Eigen::Vector3d> hits;
  for (int j = -5; j < 5; ++j) hits.push_back(centreOf(10, j, 5));
  const Eigen::Vector3d sensor = centreOf(0, 0, 5);
  t.insertScan(hits, sensor);
  for (const auto& h : hits) EXPECT_EQ(t.at(h), Occupancy::kOccupied);
  EXPECT_EQ(t.at(centreOf(5, 0, 5)), Occupancy::kFree);    // on the ray to (10, 0)
  EXPECT_EQ(t.at(centreOf(5, 0, 12)), Occupancy::kUnknown);  // nowhere near a ray
  EXPECT_GT(t.info().free_leaves, 0u);

  ProjectionOptions o;
  o.z_min = 0.4;
  o.z_max = 0.6;
  const Projection p = projectToGrid(t, o);
  EXPECT_EQ(p.occupied_cells, hits.size());
  EXPECT_GT(p.free_cells, 20u);
  const GridInfo& gi = p.grid.info();
  Cell c;
  ASSERT_TRUE(gi.worldToCell(0.55, 0.05, c));
  EXPECT_EQ(p.grid[c], occupancy::kFree);
  ASSERT_TRUE(gi.worldToCell(1.05, 0.05, c));
  EXPECT_EQ(p.grid[c], occupancy::kOccupied);
  o.mark_free = false;
  EXPECT_EQ(projectToGrid(t, o).free_cells, 0u);
}

TEST(Octree, ProjectionOverAHeightBandMatchesThePointList) {
  Octree t(kRes);
  const auto pts = scene();
  t.insertOccupied(pts);
  for (const auto& band :
       std::vector<std::pair<double, double>>{{0.05, 2.0}, {0.65, 0.85}, {0.0, 3.0}, {1.55, 2.4}}) {
    ProjectionOptions o;
    o.z_min = band.first;
    o.z_max = band.second;
    const Projection p = projectToGrid(t, o);
    // Oracle: the (x, y) keys of the points whose voxel's z extent overlaps the band.
    std::set<std::pair<int, int>> want;
    for (const auto& q : pts) {
      const Key k = keyOf(q);
      const double z0 = std::get<2>(k) * kRes, z1 = z0 + kRes;
      if (z1 > o.z_min && z0 < o.z_max) want.insert({std::get<0>(k), std::get<1>(k)});
    }
    std::set<std::pair<int, int>> got;
    const GridInfo& gi = p.grid.info();
    if (want.empty()) {
      EXPECT_EQ(p.grid.size(), 0u);  // nothing in the band: an empty grid
    } else {
      EXPECT_DOUBLE_EQ(gi.resolution, kRes);
    }
    for (int y = 0; y < gi.height; ++y)
      for (int x = 0; x < gi.width; ++x)
        if (p.grid(x, y) == occupancy::kOccupied)
          got.insert({static_cast<int>(std::lround(gi.origin.x / kRes)) + x,
                      static_cast<int>(std::lround(gi.origin.y / kRes)) + y});
    EXPECT_EQ(got, want) << "band " << o.z_min << " .. " << o.z_max;
    EXPECT_EQ(p.occupied_cells, want.size());
    EXPECT_EQ(p.free_cells, 0u);  // no scan, no free voxels
  }
  ProjectionOptions coarse;
  coarse.resolution = 0.2;
  const Projection pc = projectToGrid(t, coarse);
  EXPECT_DOUBLE_EQ(pc.grid.info().resolution, 0.2);
  EXPECT_GT(pc.occupied_cells, 0u);
  ProjectionOptions bad;
  bad.z_max = bad.z_min;
  EXPECT_THROW(projectToGrid(t, bad), std::invalid_argument);
  bad = ProjectionOptions();
  bad.resolution = -1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Octree, FclCollisionOfBoxAndCylinderMatchesVoxelGeometry) {
  Octree t(kRes);
  const auto pts = scene();
  t.insertOccupied(pts);
  std::set<Key> occ;
  for (const auto& p : pts) occ.insert(keyOf(p));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ux(-1.0, 1.5), uy(-1.2, 1.2), uz(0.0, 1.6), us(0.1, 0.6);
  int compared = 0, hits = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const bool box = trial % 2 == 0;
    const Eigen::Vector3d c(ux(rng), uy(rng), uz(rng));
    const Eigen::Vector3d half(0.5 * us(rng), 0.5 * us(rng), 0.5 * us(rng));
    const double radius = half.x(), h2 = half.z();
    // Oracle: any occupied voxel cube overlapping the body (positive-volume overlap); pairs
    // within 1 mm of touching are not compared.
    bool want = false, near = false;
    for (const Key& k : occ) {
      const Eigen::Vector3d lo(std::get<0>(k) * kRes, std::get<1>(k) * kRes, std::get<2>(k) * kRes);
      const Eigen::Vector3d hi = lo.array() + kRes;
      double gap;  // > 0 apart, < 0 overlapping
      if (box) {
        gap = -1e9;
        for (int a = 0; a < 3; ++a)
          gap = std::max(gap, std::max(lo[a] - (c[a] + half[a]), (c[a] - half[a]) - hi[a]));
      } else {
        const double dx = std::max({lo.x() - c.x(), 0.0, c.x() - hi.x()}),
                     dy = std::max({lo.y() - c.y(), 0.0, c.y() - hi.y()});
        const double inside_xy =
            c.x() > lo.x() && c.x() < hi.x() && c.y() > lo.y() && c.y() < hi.y()
                ? -std::min({c.x() - lo.x(), hi.x() - c.x(), c.y() - lo.y(), hi.y() - c.y()})
                : std::hypot(dx, dy);
        const double gz = std::max(lo.z() - (c.z() + h2), (c.z() - h2) - hi.z());
        gap = std::max(inside_xy - radius, gz);
      }
      if (std::fabs(gap) < 1e-3) near = true;
      if (gap < 0) want = true;
    }
    if (near) continue;
    const Body body =
        box ? Body::box(2 * half.x(), 2 * half.y(), 2 * half.z()) : Body::cylinder(radius, 2 * h2);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = c;
    const Collision3D r = collide(t, body, pose);
    EXPECT_EQ(r.status == CollisionStatus3D::kCollision, want)
        << (box ? "box" : "cylinder") << " at " << c.transpose() << " half " << half.transpose();
    ++compared;
    hits += want;
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(hits, 40);
  EXPECT_LT(hits, compared - 40);
  // A robot body on the floor: 0.4 x 0.4 x 0.5 box next to the wall (x face at 1.0).
  EXPECT_EQ(collide(t, Body::box(0.4, 0.4, 0.5), Pose2D{0.7, 0.0, 0.0}).status,
            CollisionStatus3D::kFree);
  EXPECT_EQ(collide(t, Body::box(0.4, 0.4, 0.5), Pose2D{0.85, 0.0, 0.0}).status,
            CollisionStatus3D::kCollision);
  // Rotated by 45 degrees its half-diagonal is 0.283 m: at x = 0.75 it reaches the wall.
  EXPECT_EQ(collide(t, Body::box(0.4, 0.4, 0.5), Pose2D{0.75, 0.0, 0.785398163}).status,
            CollisionStatus3D::kCollision);
  // Under the table top (z 0.7 .. 0.8) a 0.6 m tall cylinder fits, a 0.8 m one does not.
  EXPECT_EQ(collide(t, Body::cylinder(0.1, 0.6), Pose2D{-0.45, 0.5, 0.0}).status,
            CollisionStatus3D::kFree);
  EXPECT_EQ(collide(t, Body::cylinder(0.1, 0.8), Pose2D{-0.45, 0.5, 0.0}).status,
            CollisionStatus3D::kCollision);
  Collision3DOptions co;
  co.contacts = true;
  co.max_contacts = 10;
  const Collision3D deep = collide(t, Body::cylinder(0.1, 0.8), Pose2D{-0.45, 0.5, 0.0}, co);
  EXPECT_GE(deep.contacts, 1u);
  EXPECT_GT(deep.max_penetration_depth, 0.0);
}

TEST(Octree, BadFilesAndOptionsGiveClearErrors) {
  EXPECT_THROW(Octree(0.0), std::invalid_argument);
  EXPECT_THROW(Octree(std::nan("")), std::invalid_argument);
  try {
    Octree::load(tempPath("missing.bt"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Octree::load(tempPath("scene.txt")), InputError);
  for (const std::string ext : {"bt", "ot"}) {
    const std::string path = tempPath("garbage." + ext);
    std::ofstream(path) << "this is not an octree\n";
    EXPECT_THROW(Octree::load(path), InputError) << ext;
    std::remove(path.c_str());
  }
  Octree t(kRes);
  EXPECT_THROW(t.save(tempPath("x.png")), InputError);
  EXPECT_THROW(t.insertOccupied({Eigen::Vector3d(0, std::nan(""), 0)}), std::invalid_argument);
  EXPECT_THROW(Body::box(0.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Body::cylinder(0.2, -1.0), std::invalid_argument);
  EXPECT_THROW(collide(t, Body::box(1, 1, 1), Pose2D{std::nan(""), 0, 0}), std::invalid_argument);
  EXPECT_EQ(projectToGrid(t).grid.size(), 0u);  // empty tree, empty grid
}
