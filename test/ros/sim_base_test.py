#!/usr/bin/python3
"""rostest: the simulated base seen from outside, through its topics, tf and services."""
import math
import os
import sys
import threading
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseWithCovarianceStamped, Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Bool
from std_srvs.srv import Trigger
from visualization_msgs.msg import Marker, MarkerArray

from harmonic_nav.srv import AddObstacle, AddObstacleRequest, RemoveObstacle

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import place_robot, yaw_of  # noqa: E402

RADIUS = 0.2
WALL_EAST = 2.95  # inner face of the east wall [m]


class SimBaseTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('sim_base_test')
        cls.lock = threading.Lock()
        cls.odom = []
        cls.truth = None
        cls.collision = None
        rospy.Subscriber('/odom', Odometry, cls.on_odom)
        rospy.Subscriber('/sim_base/ground_truth', Odometry, cls.on_truth)
        rospy.Subscriber('/collision', Bool, cls.on_collision)
        cls.cmd = rospy.Publisher('/cmd_vel', Twist, queue_size=10)
        cls.pose = rospy.Publisher('/initialpose', PoseWithCovarianceStamped, queue_size=1, latch=True)
        cls.tf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.tf)
        rospy.wait_for_message('/sim_base/ground_truth', Odometry, timeout=20)
        rospy.wait_for_message('/map', rospy.AnyMsg, timeout=20)
        rospy.sleep(0.5)  # the base has received the map

    @classmethod
    def on_odom(cls, msg):
        with cls.lock:
            cls.odom.append(msg)

    @classmethod
    def on_truth(cls, msg):
        cls.truth = msg

    @classmethod
    def on_collision(cls, msg):
        cls.collision = msg.data

    def true_pose(self):
        p = self.truth.pose.pose
        return p.position.x, p.position.y, yaw_of(p.orientation)

    def place(self, x, y, yaw):
        """Teleports the base (rviz's 2D Pose Estimate) and waits until it is there."""
        if not place_robot(self.pose, self.true_pose, x, y, yaw, settle=0.1, check_yaw=True):
            self.fail('the base did not move to (%g, %g, %g)' % (x, y, yaw))

    def drive(self, vx, wz, seconds, rate=20.0):
        t = Twist()
        t.linear.x, t.angular.z = vx, wz
        r = rospy.Rate(rate)
        end = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < end:
            self.cmd.publish(t)
            r.sleep()
        self.cmd.publish(Twist())

    def test_1_tf_and_odom(self):
        self.place(1.0, 1.0, 0.0)
        msg = rospy.wait_for_message('/odom', Odometry, timeout=5)
        self.assertEqual(msg.header.frame_id, 'odom')
        self.assertEqual(msg.child_frame_id, 'base_link')
        t = self.tf.lookup_transform('map', 'base_link', rospy.Time(0), rospy.Duration(5))
        self.assertAlmostEqual(t.transform.translation.x, 1.0, places=6)
        self.assertAlmostEqual(t.transform.translation.y, 1.0, places=6)
        self.assertAlmostEqual(yaw_of(t.transform.rotation), 0.0, places=6)
        self.tf.lookup_transform('base_link', 'base_laser', rospy.Time(0), rospy.Duration(5))
        # The second robot, in namespace robot2 with prefixed frames, on the same map.
        t2 = self.tf.lookup_transform('map', 'robot2/base_link', rospy.Time(0), rospy.Duration(5))
        self.assertAlmostEqual(t2.transform.translation.x, 2.0, places=6)
        self.assertAlmostEqual(yaw_of(t2.transform.rotation), math.pi / 2, places=5)
        o2 = rospy.wait_for_message('/robot2/odom', Odometry, timeout=5)
        self.assertEqual(o2.header.frame_id, 'robot2/odom')

    def test_2_scan_matches_hand_computed_wall_distances(self):
        self.place(1.0, 1.0, 0.0)
        rospy.sleep(0.25)
        scan = rospy.wait_for_message('/scan', LaserScan, timeout=5)
        self.assertEqual(len(scan.ranges), 361)
        self.assertEqual(scan.header.frame_id, 'base_laser')
        self.assertAlmostEqual(scan.angle_increment, math.pi / 360, places=6)
        # From (1, 1): east wall 1.95 m ahead, north and south walls 0.95 m to the sides, and
        # at 45 degrees the north wall at 0.95 / sin 45 = 1.3435 m.
        self.assertAlmostEqual(scan.ranges[180], 1.95, places=4)
        self.assertAlmostEqual(scan.ranges[360], 0.95, places=4)
        self.assertAlmostEqual(scan.ranges[0], 0.95, places=4)
        self.assertAlmostEqual(scan.ranges[270], 0.95 / math.sin(math.pi / 4), places=4)
        # Turned to face west: the west wall's inner face x = 0.05 is 0.95 m ahead.
        self.place(1.0, 1.0, math.pi)
        rospy.sleep(0.25)
        scan = rospy.wait_for_message('/scan', LaserScan, timeout=5)
        self.assertAlmostEqual(scan.ranges[180], 0.95, places=4)

    def test_3_drives_straight_the_commanded_distance(self):
        self.place(1.0, 1.0, 0.0)
        x0 = self.true_pose()[0]
        with self.lock:
            self.odom[:] = []
        self.drive(0.2, 0.0, 1.0)
        rospy.sleep(0.6)
        x, y, yaw = self.true_pose()
        # 1 s at 0.2 m/s: 0.2 m (the acceleration ramps up and down cancel); the tolerance covers
        # the test's own publishing jitter of about one 20 Hz period.
        self.assertAlmostEqual(x - x0, 0.2, delta=0.02)
        self.assertAlmostEqual(y, 1.0, places=9)
        self.assertAlmostEqual(yaw, 0.0, places=9)
        with self.lock:
            last = self.odom[-1]
        self.assertAlmostEqual(last.pose.pose.position.x, x - 1.0, places=6)  # odom starts at 0 after place()
        self.assertEqual(last.twist.twist.linear.x, 0.0)

    def test_4_rotates_in_place(self):
        self.place(1.0, 1.0, 0.0)
        self.drive(0.0, 0.5, 1.0)
        rospy.sleep(0.6)
        x, y, yaw = self.true_pose()
        self.assertAlmostEqual(yaw, 0.5, delta=0.05)
        self.assertAlmostEqual(x, 1.0, places=9)
        self.assertAlmostEqual(y, 1.0, places=9)

    def test_5_respects_velocity_and_acceleration_limits(self):
        self.place(0.4, 1.0, 0.0)
        with self.lock:
            self.odom[:] = []
        self.drive(3.0, 0.0, 1.2)
        rospy.sleep(0.5)
        with self.lock:
            msgs = list(self.odom)
        vx = [m.twist.twist.linear.x for m in msgs]
        self.assertGreater(len(vx), 50)
        self.assertAlmostEqual(max(vx), 0.5, places=9)  # max_vel_x
        for a, b in zip(msgs, msgs[1:]):
            dt = (b.header.stamp - a.header.stamp).to_sec()
            if dt > 0:
                self.assertLessEqual(abs(b.twist.twist.linear.x - a.twist.twist.linear.x), 1.0 * dt + 1e-6)
        # Turning: max_vel_theta 1.0.
        self.place(1.0, 1.0, 0.0)
        with self.lock:
            self.odom[:] = []
        self.drive(0.0, 5.0, 1.0)
        with self.lock:
            wz = [m.twist.twist.angular.z for m in self.odom]
        self.assertAlmostEqual(max(wz), 1.0, places=9)

    def test_6_collision_stops_the_base(self):
        self.place(2.0, 1.0, 0.0)
        self.assertFalse(self.collision)
        self.drive(0.4, 0.0, 3.5)
        self.assertTrue(self.collision, 'no collision reported on /collision')
        x, _, _ = self.true_pose()
        self.assertLessEqual(x + RADIUS, WALL_EAST + 1e-9)   # never overlapped the wall
        self.assertGreater(x + RADIUS, WALL_EAST - 0.02)      # stopped at it
        self.assertEqual(self.truth.twist.twist.linear.x, 0.0)
        # It stays stopped while commanded on.
        self.drive(0.4, 0.0, 0.5)
        self.assertAlmostEqual(self.true_pose()[0], x, places=12)
        # Being placed elsewhere clears the collision.
        self.place(1.0, 1.0, 0.0)
        rospy.sleep(0.2)
        self.assertFalse(self.collision)

    def test_7_obstacles_added_and_removed_at_run_time(self):
        self.place(1.0, 1.0, 0.0)
        rospy.wait_for_service('/sim_base/add_obstacle', timeout=5)
        add = rospy.ServiceProxy('/sim_base/add_obstacle', AddObstacle)
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)
        # A disc of 0.1 m at x = 2.005 occupies the cells from x = 1.90 on: 0.90 m ahead.
        req = AddObstacleRequest()
        req.id, req.radius = 'block', 0.1
        req.pose.x, req.pose.y = 2.005, 1.0
        res = add(req)
        self.assertTrue(res.success, res.message)
        rospy.sleep(0.3)
        scan = rospy.wait_for_message('/scan', LaserScan, timeout=5)
        self.assertAlmostEqual(scan.ranges[180], 0.90, places=4)
        # On the robot: refused.
        req2 = AddObstacleRequest()
        req2.id, req2.radius = 'on_robot', 0.1
        req2.pose.x, req2.pose.y = 1.1, 1.0
        res = add(req2)
        self.assertFalse(res.success)
        self.assertIn('overlaps_robot', res.message)
        # A moving one: 0.3 m/s toward -x from (2.5, 1.6); shown as a marker.
        req3 = AddObstacleRequest()
        req3.id, req3.radius = 'walker', 0.1
        req3.pose.x, req3.pose.y = 2.5, 1.6
        req3.velocity.linear.x = -0.3
        self.assertTrue(add(req3).success)
        rospy.sleep(1.0)
        markers = rospy.wait_for_message('/sim_base/obstacles', MarkerArray, timeout=5)
        walker = [m for m in markers.markers if m.action == m.ADD and abs(m.pose.position.y - 1.6) < 1e-9]
        self.assertEqual(len(walker), 1)
        self.assertLess(walker[0].pose.position.x, 2.5 - 0.2)
        self.assertGreater(walker[0].pose.position.x, 2.5 - 0.45)
        # Removed: the wall is seen again.
        res = remove('block')
        self.assertEqual(res.removed, 1)
        rospy.sleep(0.3)
        scan = rospy.wait_for_message('/scan', LaserScan, timeout=5)
        self.assertAlmostEqual(scan.ranges[180], 1.95, places=4)
        self.assertEqual(remove('').removed, 1)

    def test_8_footprint_marker_follows_base_link(self):
        m = rospy.wait_for_message('/sim_base/footprint_marker', Marker, timeout=5)  # latched
        self.assertEqual(m.header.frame_id, 'base_link')
        self.assertTrue(m.frame_locked)
        self.assertEqual(m.type, Marker.LINE_STRIP)
        outline, heading = m.points[:-2], m.points[-2:]
        self.assertEqual((outline[0].x, outline[0].y), (outline[-1].x, outline[-1].y))  # closed
        for q in outline:
            self.assertAlmostEqual(math.hypot(q.x, q.y), RADIUS, places=5)
        self.assertAlmostEqual(heading[0].x, RADIUS, places=6)  # a line to the front
        self.assertEqual((heading[1].x, heading[1].y), (0.0, 0.0))

    def test_9_reset_random_obstacles(self):
        self.place(1.0, 1.0, 0.0)
        rospy.wait_for_service('/sim_base/reset_random_obstacles', timeout=5)
        reset = rospy.ServiceProxy('/sim_base/reset_random_obstacles', Trigger)
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)

        def scatter(seed):
            rospy.set_param('/sim_base/random_obstacles/seed', seed)
            res = reset()
            self.assertTrue(res.success, res.message)
            rospy.sleep(0.3)
            markers = rospy.wait_for_message('/sim_base/obstacles', MarkerArray, timeout=5)
            return sorted((m.pose.position.x, m.pose.position.y) for m in markers.markers if m.action == m.ADD)

        rospy.set_param('/sim_base/random_obstacles/count', 3)
        rospy.set_param('/sim_base/random_obstacles/radius', 0.1)
        rospy.set_param('/sim_base/random_obstacles/speed', 0.0)  # they stay where they are placed
        rospy.set_param('/sim_base/random_obstacles/clearance', 0.3)
        try:
            a = scatter(5)
            self.assertEqual(len(a), 3)
            for x, y in a:
                self.assertGreaterEqual(math.hypot(x - 1.0, y - 1.0), 0.1 + RADIUS + 0.3 - 1e-9)
            self.assertEqual(scatter(5), a)  # replaced, not added: the same three again
            self.assertNotEqual(scatter(6), a)
            # A bad parameter is named and nothing changes.
            rospy.set_param('/sim_base/obstacle_motion/patience', -1.0)
            res = reset()
            self.assertFalse(res.success)
            self.assertIn('patience', res.message)
        finally:
            rospy.delete_param('/sim_base/obstacle_motion/patience')
            rospy.set_param('/sim_base/random_obstacles/count', 0)
            remove('')


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'sim_base', SimBaseTest, sys.argv)
