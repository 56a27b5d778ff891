// 3D: OctoMap octrees (.bt and .ot), their projection to a 2D OccupancyGrid over a height band
// (for the planners), and FCL collision of a robot body (box or cylinder) with the octree.
//
// OctoMap and FCL are used only in src/core/octomap_fcl.cpp; this header uses the standard
// library and Eigen only. File errors throw harmonic_nav::InputError naming the file; bad
// options throw std::invalid_argument naming the field.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {
namespace octo {

/// Occupancy of a point as the octree knows it.
enum class Occupancy { kUnknown, kFree, kOccupied };
const char* toString(Occupancy o);

/// A leaf of the octree: an axis-aligned cube.
struct Voxel {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< [m]
  double size = 0.0;                                 ///< [m] edge length (>= resolution)
  bool occupied = false;
};

struct OctreeInfo {
  double resolution = 0.0;            ///< [m] finest voxel edge
  std::size_t leaves = 0;
  std::size_t occupied_leaves = 0;
  std::size_t free_leaves = 0;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< [m] metric bounding box of the leaves
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  std::string summary() const;
};

/// An OctoMap occupancy octree (octomap::OcTree behind a pimpl).
class Octree {
 public:
  /// An empty tree with voxels of `resolution` [m] (> 0, finite).
  explicit Octree(double resolution);
  ~Octree();
  Octree(Octree&&) noexcept;
  Octree& operator=(Octree&&) noexcept;
  Octree(const Octree&) = delete;
  Octree& operator=(const Octree&) = delete;

  /// Reads .bt (binary, octomap's writeBinary) or .ot (full, octomap's write) by extension.
  static Octree load(const std::string& path);
  /// Writes .bt (maximum-likelihood binary) or .ot (full probabilities) by extension.
  void save(const std::string& path) const;

  /// Marks the voxel holding each point occupied (one hit each, octomap's sensor model).
  void insertOccupied(const std::vector<Eigen::Vector3d>& points);
  /// Inserts a scan: rays from `sensor_origin` mark free space, end points occupied
  /// (octomap's insertPointCloud). max_range [m] < 0: unlimited.
  void insertScan(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& sensor_origin,
                  double max_range = -1.0);

  OctreeInfo info() const;
  double resolution() const;
  /// Occupancy at a point.
  Occupancy at(const Eigen::Vector3d& p) const;
  /// All leaves (occupied and free; unknown space has no leaves).
  std::vector<Voxel> leaves() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit Octree(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Projection of an octree to a 2D occupancy grid (as octomap_server's projected map).
struct ProjectionOptions {
  double z_min = 0.05;      ///< [m] band bottom: voxels overlapping [z_min, z_max] count
  double z_max = 2.0;       ///< [m] band top, > z_min
  double resolution = 0.0;  ///< [m/cell] grid resolution; 0: the octree's
  bool mark_free =
      true;  ///< cells with free voxels in the band (and no occupied) become free (0), else unknown
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct Projection {
  OccupancyGrid grid;  ///< 100 occupied, 0 free, -1 unknown; origin at the leaves' min x, y
                       ///< (snapped to the grid)
  std::size_t occupied_cells = 0;
  std::size_t free_cells = 0;
  std::size_t unknown_cells = 0;
  std::size_t voxels_in_band = 0;
  std::string summary;
};

/// Projects the leaves whose z extent overlaps the band: a cell is occupied when an occupied
/// leaf covers it in x, y. An empty tree gives an empty grid.
Projection projectToGrid(const Octree& tree,
                         const ProjectionOptions& options = ProjectionOptions());

/// A robot body for 3D collision: a box (size_x, size_y, size_z) or an upright cylinder
/// (radius, height), centred on its pose.
struct Body {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d(0.5, 0.5, 0.5);  ///< [m] box edges
  double radius = 0.25;                                   ///< [m] cylinder
  double height = 0.5;                                    ///< [m] cylinder
  static Body box(double sx, double sy, double sz);
  static Body cylinder(double radius, double height);
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

enum class CollisionStatus3D { kFree, kCollision };
const char* toString(CollisionStatus3D s);

struct Collision3DOptions {
  std::size_t max_contacts = 1;  ///< contacts FCL reports at most (>= 1)
  bool contacts = false;         ///< compute contact points and depths
  void validate() const;
};

struct Collision3D {
  CollisionStatus3D status = CollisionStatus3D::kFree;
  std::size_t contacts = 0;
  double max_penetration_depth = 0.0;  ///< [m], when contacts were asked for
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();
  std::string summary;
};

/// FCL collision of `body` at `pose` (map frame) with the occupied voxels of the octree
/// (fcl::OcTree over the octomap::OcTree; FCL's occupancy thresholds).
Collision3D collide(const Octree& tree, const Body& body, const Eigen::Isometry3d& pose,
                    const Collision3DOptions& options = Collision3DOptions());
/// The body standing on the floor plane z = 0 at a planar pose: centre at height/2.
Collision3D collide(const Octree& tree, const Body& body, const Pose2D& pose,
                    const Collision3DOptions& options = Collision3DOptions());

}  // namespace octo
}  // namespace harmonic_nav
