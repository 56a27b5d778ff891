"""Helpers shared by the rostest nodes that drive sim_base (imported like pgm.py)."""
import math
import unittest

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool


def yaw_of(q):
    """Heading [rad] of a geometry_msgs/Quaternion."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def set_yaw(q, yaw):
    """Sets a geometry_msgs/Quaternion to a rotation of `yaw` [rad] about z."""
    q.z, q.w = math.sin(yaw / 2), math.cos(yaw / 2)


def goal_at(x, y, yaw, frame='map'):
    """A move_base_msgs/MoveBaseGoal at (x, y) [m] with heading `yaw` [rad] in `frame`."""
    g = MoveBaseGoal()
    g.target_pose = stamped(x, y, yaw, frame)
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


def stamped(x, y, yaw, frame='map'):
    """A geometry_msgs/PoseStamped at (x, y) [m] with heading `yaw` [rad] in `frame`."""
    p = PoseStamped()
    p.header.frame_id = frame
    p.pose.position.x, p.pose.position.y = x, y
    set_yaw(p.pose.orientation, yaw)
    return p


class SimBaseCase(unittest.TestCase):
    """A rostest case that drives sim_base through move_base.

    `setUpClass` calls `cls.start(node_name)`: it subscribes to sim_base's ground truth
    (`cls.truth`, the latest Odometry; `cls.truth_count`) and to /collision (`cls.collisions`,
    the messages that reported one; `cls.collision_seen`), opens /initialpose (`cls.pose_pub`)
    and the move_base action (`cls.client`), and waits for the server and the first ground truth.
    A subclass that needs more from each ground truth overrides `on_truth` and calls
    `SimBaseCase.on_truth.__func__(cls, msg)` first."""

    @classmethod
    def start(cls, node_name, server_timeout=30.0):
        rospy.init_node(node_name)
        cls.truth = None
        cls.truth_count = 0
        cls.collisions = 0
        cls.collision_seen = False
        rospy.Subscriber('/sim_base/ground_truth', Odometry, cls.on_truth)
        rospy.Subscriber('/collision', Bool, cls.on_collision)
        cls.pose_pub = rospy.Publisher('/initialpose', PoseWithCovarianceStamped, queue_size=1,
                                       latch=True)
        cls.client = actionlib.SimpleActionClient('move_base', MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(server_timeout)), \
            'no move_base action server in %.0f s' % server_timeout
        rospy.wait_for_message('/sim_base/ground_truth', Odometry, timeout=20)

    @classmethod
    def on_truth(cls, msg):
        cls.truth = msg
        cls.truth_count += 1

    @classmethod
    def on_collision(cls, msg):
        if msg.data:
            cls.collisions += 1
            cls.collision_seen = True

    def pose(self):
        """The true (x, y, yaw) of the robot."""
        p = self.truth.pose.pose
        return p.position.x, p.position.y, yaw_of(p.orientation)

    def place(self, x, y, yaw, settle=0.3):
        """Teleports the robot (place_robot) and waits `settle` seconds; fails the test if it
        does not arrive."""
        if not place_robot(self.pose_pub, self.pose, x, y, yaw, settle=settle):
            self.fail('could not place the robot at (%.2f, %.2f, %.2f)' % (x, y, yaw))

    def reach(self, x, y, yaw, timeout=40.0, xy_tol=0.13):
        """Sends a goal and asserts it SUCCEEDED within `timeout`, the robot within `xy_tol` of
        (x, y), and no collision."""
        self.client.send_goal(goal_at(x, y, yaw))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)),
                        'no result for (%.1f, %.1f) in %.0f s' % (x, y, timeout))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED,
                         self.client.get_goal_status_text())
        px, py, _ = self.pose()
        self.assertLess(math.hypot(px - x, py - y), xy_tol, 'at (%.3f, %.3f)' % (px, py))
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')

    def assert_cancel_stops(self, goal, drive_s, min_x, max_x):
        """Sends `goal` (eastward), cancels it after `drive_s` seconds once the robot is past
        `min_x`, and asserts PREEMPTED, the robot standing still within a second (zero twist),
        short of `max_x`, and no collision."""
        self.client.send_goal(goal)
        rospy.sleep(drive_s)
        self.assertGreater(self.pose()[0], min_x, 'not on its way after %.1f s' % drive_s)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5)), 'no result 5 s after cancel')
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        rospy.sleep(1.0)  # deceleration
        x_stopped = self.pose()[0]
        rospy.sleep(1.0)
        self.assertAlmostEqual(self.pose()[0], x_stopped, places=6)
        self.assertEqual(self.truth.twist.twist.linear.x, 0.0)
        self.assertLess(x_stopped, max_x)
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')
