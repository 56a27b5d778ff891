// team_world's rviz markers (team_nodes.hpp): sectors (searched green, the rest grey), hidden
// obstacles, targets (small yellow, big orange, returned green), the goal, the robots (failed
// ones grey) with their generic mode as text, and the bonds of carrying pairs. Frame "map".
#pragma once

#include "harmonic_nav/ros/team_nodes.hpp"

namespace harmonic_nav_ros {

namespace team_markers {

inline visualization_msgs::Marker base(const std::string& ns, int id, int type) {
  visualization_msgs::Marker m;
  m.header.frame_id = "map";
  m.header.stamp = ros::Time::now();
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color.a = 1.0f;
  return m;
}

inline geometry_msgs::Point point(double x, double y, double z = 0.0) {
  geometry_msgs::Point p;
  p.x = x, p.y = y, p.z = z;
  return p;
}

inline std_msgs::ColorRGBA rgba(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r, c.g = g, c.b = b, c.a = a;
  return c;
}

}  // namespace team_markers

inline void TeamWorldNode::publishMarkers() {
  namespace mk = team_markers;
  using visualization_msgs::Marker;
  const tm::TeamScenario& sc = world_->scenario();
  const tm::TeamOptions& o = world_->options();
  visualization_msgs::MarkerArray arr;
  // Sectors: one flat cube each, coloured by whether the team has searched it.
  Marker sectors = mk::base("sectors", 0, Marker::CUBE_LIST);
  if (!sc.sectors.empty()) {
    const tm::Sector& s0 = sc.sectors.front();
    sectors.scale.x = 0.95 * (s0.x1 - s0.x0);
    sectors.scale.y = 0.95 * (s0.y1 - s0.y0);
  }
  sectors.scale.z = 0.01;
  for (std::size_t k = 0; k < sc.sectors.size(); ++k) {
    const tm::Sector& s = sc.sectors[k];
    sectors.points.push_back(mk::point(0.5 * (s.x0 + s.x1), 0.5 * (s.y0 + s.y1), -0.01));
    const bool done = searched_.count(static_cast<int>(k)) > 0;
    sectors.colors.push_back(done ? mk::rgba(0.2f, 0.8f, 0.2f, 0.25f)
                                  : mk::rgba(0.5f, 0.5f, 0.5f, 0.15f));
  }
  arr.markers.push_back(sectors);
  int id = 0;
  for (const harmonic_nav::team::ObstacleInfo& ob : sc.obstacles) {
    Marker m = mk::base("obstacles", id++, Marker::CYLINDER);
    m.pose.position = mk::point(ob.centre.x(), ob.centre.y(), 0.1);
    m.scale.x = m.scale.y = 2.0 * ob.radius;
    m.scale.z = 0.2;
    m.color = mk::rgba(0.3f, 0.3f, 0.3f, 1.0f);
    arr.markers.push_back(m);
  }
  Marker goal = mk::base("goal", 0, Marker::CYLINDER);
  goal.pose.position = mk::point(sc.goal.x(), sc.goal.y(), 0.0);
  goal.scale.x = goal.scale.y = 2.0 * o.goal_radius;
  goal.scale.z = 0.02;
  goal.color = mk::rgba(0.1f, 0.4f, 1.0f, 0.4f);
  arr.markers.push_back(goal);
  for (std::size_t t = 0; t < sc.targets.size(); ++t) {
    const int ti = static_cast<int>(t);
    const tm::Vec2 p = world_->targetPosition(ti);
    Marker m = mk::base("targets", ti, Marker::SPHERE);
    m.pose.position = mk::point(p.x(), p.y(), 0.15);
    m.scale.x = m.scale.y = m.scale.z = sc.targets[t].big ? 0.2 : 0.1;
    m.color = world_->targetReturned(ti) ? mk::rgba(0.1f, 0.9f, 0.1f, 1.0f)
              : sc.targets[t].big        ? mk::rgba(1.0f, 0.5f, 0.0f, 1.0f)
                                         : mk::rgba(1.0f, 0.9f, 0.0f, 1.0f);
    arr.markers.push_back(m);
  }
  Marker bonds = mk::base("bonds", 0, Marker::LINE_LIST);
  bonds.scale.x = 0.03;
  bonds.color = mk::rgba(0.9f, 0.1f, 0.9f, 1.0f);
  for (int i = 0; i < world_->robots(); ++i) {
    const tm::Vec2 p = world_->position(i);
    const bool alive = world_->alive(i);
    Marker body = mk::base("robots", i, Marker::CYLINDER);
    body.pose.position = mk::point(p.x(), p.y(), 0.05);
    body.scale.x = body.scale.y = 2.0 * o.robot_radius;
    body.scale.z = 0.1;
    body.color = alive ? mk::rgba(0.1f, 0.3f, 0.9f, 1.0f) : mk::rgba(0.5f, 0.5f, 0.5f, 1.0f);
    arr.markers.push_back(body);
    Marker text = mk::base("modes", i, Marker::TEXT_VIEW_FACING);
    text.pose.position = mk::point(p.x(), p.y(), 0.35);
    text.scale.z = 0.15;
    text.color = mk::rgba(1.0f, 1.0f, 1.0f, 1.0f);
    text.text = std::to_string(i) + " " + (alive ? tm::toString(world_->mode(i)) : "failed");
    arr.markers.push_back(text);
    const int partner = world_->bond(i);
    if (partner >= 0) {
      const tm::Vec2 q = world_->position(partner);
      bonds.points.push_back(mk::point(p.x(), p.y(), 0.1));
      bonds.points.push_back(mk::point(q.x(), q.y(), 0.1));
    }
  }
  if (bonds.points.empty()) bonds.action = Marker::DELETE;
  arr.markers.push_back(bonds);
  markers_.publish(arr);
}

}  // namespace harmonic_nav_ros
