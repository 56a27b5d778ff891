"""Helpers shared by the rostest nodes that drive sim_base (imported like pgm.py)."""
import math

import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from move_base_msgs.msg import MoveBaseGoal


def yaw_of(q):
    """Heading [rad] of a geometry_msgs/Quaternion."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def set_yaw(q, yaw):
    """Sets a geometry_msgs/Quaternion to a rotation of `yaw` [rad] about z."""
    q.z, q.w = math.sin(yaw / 2), math.cos(yaw / 2)


def goal_at(x, y, yaw, frame='map'):
    """A move_base_msgs/MoveBaseGoal at (x, y) [m] with heading `yaw` [rad] in `frame`."""
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = frame
    g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
    set_yaw(g.target_pose.pose.orientation, yaw)
    return g


def place_robot(publisher, true_pose, x, y, yaw, settle, timeout=5.0, check_yaw=False):
    """Teleports sim_base through /initialpose (rviz's 2D Pose Estimate) and waits until
    `true_pose()` (x, y, yaw) reports it there, then `settle` seconds more. False on timeout."""
    m = PoseWithCovarianceStamped()
    m.header.frame_id = 'map'
    m.header.stamp = rospy.Time.now()
    m.pose.pose.position.x, m.pose.pose.position.y = x, y
    set_yaw(m.pose.pose.orientation, yaw)
    publisher.publish(m)
    deadline = rospy.Time.now() + rospy.Duration(timeout)
    while rospy.Time.now() < deadline:
        px, py, pa = true_pose()
        if abs(px - x) < 1e-6 and abs(py - y) < 1e-6 and (not check_yaw or abs(pa - yaw) < 1e-6):
            rospy.sleep(settle)
            return True
        rospy.sleep(0.02)
    return False
