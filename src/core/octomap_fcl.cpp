// The only place where OctoMap and FCL are used (see
// include/harmonic_nav/core/collision/octomap.hpp).
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "harmonic_nav/core/collision/octomap.hpp"

namespace harmonic_nav {
namespace octo {

struct Octree::Impl {
  std::shared_ptr<octomap::OcTree> tree;
};

namespace {

std::string fmt(double v) { return showNumber(v, 10); }  // core/error.hpp

std::string extensionOf(const std::string& path) {
  const auto dot = path.rfind('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void requireFinite(const Eigen::Vector3d& p, const std::string& what) {
  if (!p.allFinite()) throw std::invalid_argument(what + " must be finite");
}

}  // namespace

const char* toString(Occupancy o) {
  switch (o) {
    case Occupancy::kUnknown: return "unknown";
    case Occupancy::kFree: return "free";
    case Occupancy::kOccupied: return "occupied";
  }
  return "?";
}
const char* toString(CollisionStatus3D s) {
  return s == CollisionStatus3D::kCollision ? "collision" : "free";
}

std::string OctreeInfo::summary() const {
  std::ostringstream s;
  s << "octree: resolution " << resolution << " m, " << leaves << " leaves (" << occupied_leaves
    << " occupied, " << free_leaves << " free), bounds [" << min.transpose() << "] .. ["
    << max.transpose() << "] m";
  return s.str();
}

Octree::Octree(double resolution) : impl_(std::make_unique<Impl>()) {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument("Octree.resolution must be a finite number > 0 (got " +
                                fmt(resolution) + ")");
  impl_->tree = std::make_shared<octomap::OcTree>(resolution);
}
Octree::Octree(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Octree::~Octree() = default;
Octree::Octree(Octree&&) noexcept = default;
Octree& Octree::operator=(Octree&&) noexcept = default;

Octree Octree::load(const std::string& path) {
  const std::string ext = extensionOf(path);
  if (ext != "bt" && ext != "ot")
    throw InputError(path, "", "expected an OctoMap file ending in .bt or .ot");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot open the file");
  auto impl = std::make_unique<Impl>();
  if (ext == "bt") {
    auto t = std::make_shared<octomap::OcTree>(0.1);
    // readBinary checks the header and reports errors on std::cerr; it returns false on failure.
    if (!t->readBinary(f))
      throw InputError(path, "header", "not a valid OctoMap binary (.bt) file");
    impl->tree = t;
  } else {
    std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(f));
    if (!t) throw InputError(path, "header", "not a valid OctoMap full (.ot) file");
    auto* oc = dynamic_cast<octomap::OcTree*>(t.get());
    if (!oc)
      throw InputError(path, "header",
                       "the .ot file holds a '" + t->getTreeType() + "', not an OcTree");
    t.release();
    impl->tree.reset(oc);
  }
  if (!(impl->tree->getResolution() > 0.0))
    throw InputError(path, "header", "resolution is not positive");
  return Octree(std::move(impl));
}

void Octree::save(const std::string& path) const {
  const std::string ext = extensionOf(path);
  if (ext != "bt" && ext != "ot")
    throw InputError(path, "", "OctoMap files must end in .bt or .ot");
  bool ok = false;
  if (ext == "bt") {
    ok = impl_->tree->writeBinaryConst(path);
  } else {
    ok = impl_->tree->write(path);
  }
  if (!ok) throw InputError(path, "", "cannot write the OctoMap file");
}

void Octree::insertOccupied(const std::vector<Eigen::Vector3d>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    requireFinite(points[i], "Octree::insertOccupied: point " + std::to_string(i));
    impl_->tree->updateNode(
        octomap::point3d(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()),
                         static_cast<float>(points[i].z())),
        true);
  }
  impl_->tree->updateInnerOccupancy();
}

void Octree::insertScan(const std::vector<Eigen::Vector3d>& points,
                        const Eigen::Vector3d& sensor_origin, double max_range) {
  requireFinite(sensor_origin, "Octree::insertScan: sensor_origin");
  octomap::Pointcloud cloud;
  for (std::size_t i = 0; i < points.size(); ++i) {
    requireFinite(points[i], "Octree::insertScan: point " + std::to_string(i));
    cloud.push_back(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()),
                    static_cast<float>(points[i].z()));
  }
  impl_->tree->insertPointCloud(
      cloud,
      octomap::point3d(static_cast<float>(sensor_origin.x()), static_cast<float>(sensor_origin.y()),
                       static_cast<float>(sensor_origin.z())),
      max_range);
  impl_->tree->updateInnerOccupancy();
}

double Octree::resolution() const { return impl_->tree->getResolution(); }

OctreeInfo Octree::info() const {
  OctreeInfo r;
  const octomap::OcTree& t = *impl_->tree;
  r.resolution = t.getResolution();
  bool first = true;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) {
    ++r.leaves;
    (t.isNodeOccupied(*it) ? r.occupied_leaves : r.free_leaves)++;
    const double h = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    if (first) r.min = c.array() - h, r.max = c.array() + h, first = false;
    r.min = r.min.cwiseMin((c.array() - h).matrix());
    r.max = r.max.cwiseMax((c.array() + h).matrix());
  }
  return r;
}

Occupancy Octree::at(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) throw std::invalid_argument("Octree::at: point must be finite");
  const octomap::OcTreeNode* n = impl_->tree->search(
      static_cast<double>(p.x()), static_cast<double>(p.y()), static_cast<double>(p.z()));
  if (!n) return Occupancy::kUnknown;
  return impl_->tree->isNodeOccupied(n) ? Occupancy::kOccupied : Occupancy::kFree;
}

std::vector<Voxel> Octree::leaves() const {
  std::vector<Voxel> out;
  const octomap::OcTree& t = *impl_->tree;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it)
    out.push_back(Voxel{Eigen::Vector3d(it.getX(), it.getY(), it.getZ()), it.getSize(),
                        t.isNodeOccupied(*it)});
  return out;
}

void ProjectionOptions::validate() const {
  if (!std::isfinite(z_min) || !std::isfinite(z_max) || !(z_max > z_min))
    throw std::invalid_argument("ProjectionOptions.z_max must be finite and > z_min (got z_min " +
                                fmt(z_min) + ", z_max " + fmt(z_max) + ")");
  if (!(resolution >= 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument(
        "ProjectionOptions.resolution must be 0 (the octree's) or a finite number > 0 (got " +
        fmt(resolution) + ")");
}

Projection projectToGrid(const Octree& tree, const ProjectionOptions& o) {
  o.validate();
  Projection p;
  const double res = o.resolution > 0.0 ? o.resolution : tree.resolution();
  std::vector<Voxel> band;
  for (const Voxel& v : tree.leaves()) {
    const double h = 0.5 * v.size;
    if (v.centre.z() + h > o.z_min && v.centre.z() - h < o.z_max) band.push_back(v);
  }
  p.voxels_in_band = band.size();
  if (band.empty()) {
    p.summary = "projection: no voxel in the band [" + fmt(o.z_min) + ", " + fmt(o.z_max) + "] m";
    return p;
  }
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const Voxel& v : band) {
    const double h = 0.5 * v.size;
    x0 = std::min(x0, v.centre.x() - h), y0 = std::min(y0, v.centre.y() - h);
    x1 = std::max(x1, v.centre.x() + h), y1 = std::max(y1, v.centre.y() + h);
  }
  // Snap the origin to multiples of the cell size (octomap voxel faces lie on multiples of
  // the resolution), so that cells and voxels line up.
  const double eps = 1e-6 * res;
  const double ox = std::floor((x0 + eps) / res) * res, oy = std::floor((y0 + eps) / res) * res;
  GridInfo info;
  info.resolution = res;
  info.origin.x = ox;
  info.origin.y = oy;
  info.width = std::max(1, static_cast<int>(std::ceil((x1 - ox - eps) / res)));
  info.height = std::max(1, static_cast<int>(std::ceil((y1 - oy - eps) / res)));
  p.grid = OccupancyGrid(info, occupancy::kUnknown);
  for (int pass = 0; pass < 2; ++pass)  // free first, then occupied wins
    for (const Voxel& v : band) {
      if (v.occupied != (pass == 1)) continue;
      if (!v.occupied && !o.mark_free) continue;
      const double h = 0.5 * v.size;
      const int cx0 =
          std::max(0, static_cast<int>(std::floor((v.centre.x() - h - ox + eps) / res)));
      const int cy0 =
          std::max(0, static_cast<int>(std::floor((v.centre.y() - h - oy + eps) / res)));
      const int cx1 = std::min(
          info.width - 1, static_cast<int>(std::ceil((v.centre.x() + h - ox - eps) / res)) - 1);
      const int cy1 = std::min(
          info.height - 1, static_cast<int>(std::ceil((v.centre.y() + h - oy - eps) / res)) - 1);
      for (int y = cy0; y <= cy1; ++y)
        for (int x = cx0; x <= cx1; ++x)
          p.grid(x, y) = v.occupied ? occupancy::kOccupied : occupancy::kFree;
    }
  for (std::int8_t v : p.grid)
    (v == occupancy::kOccupied ? p.occupied_cells
     : v == occupancy::kFree   ? p.free_cells
                               : p.unknown_cells)++;
  p.summary = "projection of " + std::to_string(band.size()) + " voxels in [" + fmt(o.z_min) +
              ", " + fmt(o.z_max) + "] m: " + std::to_string(info.width) + " x " +
              std::to_string(info.height) + " cells, " + std::to_string(p.occupied_cells) +
              " occupied, " + std::to_string(p.free_cells) + " free, " +
              std::to_string(p.unknown_cells) + " unknown";
  return p;
}

Body Body::box(double sx, double sy, double sz) {
  Body b;
  b.kind = Kind::kBox;
  b.size = Eigen::Vector3d(sx, sy, sz);
  b.validate();
  return b;
}
Body Body::cylinder(double r, double h) {
  Body b;
  b.kind = Kind::kCylinder;
  b.radius = r;
  b.height = h;
  b.validate();
  return b;
}
void Body::validate() const {
  if (kind == Kind::kBox) {
    if (!(size.minCoeff() > 0.0) || !size.allFinite())
      throw std::invalid_argument("Body.size (box edges) must be finite numbers > 0");
  } else {
    if (!(radius > 0.0) || !std::isfinite(radius))
      throw std::invalid_argument("Body.radius must be a finite number > 0 (got " + fmt(radius) +
                                  ")");
    if (!(height > 0.0) || !std::isfinite(height))
      throw std::invalid_argument("Body.height must be a finite number > 0 (got " + fmt(height) +
                                  ")");
  }
}
void Collision3DOptions::validate() const {
  if (max_contacts < 1) throw std::invalid_argument("Collision3DOptions.max_contacts must be >= 1");
}

Collision3D collide(const Octree& tree, const Body& body, const Eigen::Isometry3d& pose,
                    const Collision3DOptions& o) {
  body.validate();
  o.validate();
  if (!pose.matrix().allFinite()) throw std::invalid_argument("collide: body pose must be finite");
  auto fcl_tree = std::make_shared<fcl::OcTree<double>>(
      std::shared_ptr<const octomap::OcTree>(tree.impl().tree));
  fcl::CollisionObject<double> tree_obj(fcl_tree, fcl::Transform3d::Identity());
  std::shared_ptr<fcl::CollisionGeometry<double>> geom;
  if (body.kind == Body::Kind::kBox)
    geom = std::make_shared<fcl::Box<double>>(body.size.x(), body.size.y(), body.size.z());
  else
    geom = std::make_shared<fcl::Cylinder<double>>(body.radius, body.height);
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = pose.linear();
  T.translation() = pose.translation();
  fcl::CollisionObject<double> body_obj(geom, T);
  fcl::CollisionRequest<double> req(o.max_contacts, o.contacts);
  fcl::CollisionResult<double> res;
  fcl::collide(&tree_obj, &body_obj, req, res);
  Collision3D r;
  r.status = res.isCollision() ? CollisionStatus3D::kCollision : CollisionStatus3D::kFree;
  r.contacts = res.numContacts();
  for (std::size_t i = 0; i < res.numContacts(); ++i) {
    const auto& c = res.getContact(i);
    if (i == 0 || c.penetration_depth > r.max_penetration_depth) {
      r.max_penetration_depth = c.penetration_depth;
      r.contact_point = c.pos;
    }
  }
  r.summary = std::string(toString(r.status)) + " (" + std::to_string(r.contacts) + " contacts" +
              (o.contacts ? ", max depth " + fmt(r.max_penetration_depth) + " m" : std::string()) +
              ")";
  return r;
}

Collision3D collide(const Octree& tree, const Body& body, const Pose2D& pose,
                    const Collision3DOptions& o) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw))
    throw std::invalid_argument("collide: planar pose must be finite");
  body.validate();
  const double h = body.kind == Body::Kind::kBox ? body.size.z() : body.height;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.x, pose.y, 0.5 * h);
  return collide(tree, body, T, o);
}

}  // namespace octo
}  // namespace harmonic_nav
