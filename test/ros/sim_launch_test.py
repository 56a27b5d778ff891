#!/usr/bin/python3
"""rostest: launch/sim.launch end to end -- rates, drift and re-localisation, two robots."""
import math
import sys
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseAction
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Trigger
from harmonic_nav.srv import RemoveObstacle
from visualization_msgs.msg import MarkerArray


class SimLaunchTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('sim_launch_test')
        cls.tf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.tf)
        cls.truth = None
        rospy.Subscriber('/sim_base/ground_truth', Odometry, cls.on_truth)
        cls.cmd = rospy.Publisher('/cmd_vel', Twist, queue_size=10)
        rospy.wait_for_message('/map', OccupancyGrid, timeout=20)
        rospy.wait_for_message('/sim_base/ground_truth', Odometry, timeout=20)

    @classmethod
    def on_truth(cls, msg):
        cls.truth = msg

    def rate_of(self, topic, cls, seconds=2.0):
        stamps = []
        sub = rospy.Subscriber(topic, cls, lambda m: stamps.append(m.header.stamp.to_sec()))
        rospy.sleep(seconds)
        sub.unregister()
        self.assertGreater(len(stamps), 2, topic)
        return (len(stamps) - 1) / (stamps[-1] - stamps[0])

    def estimate_error(self):
        t = self.tf.lookup_transform('map', 'base_link', rospy.Time(0), rospy.Duration(2))
        p = self.truth.pose.pose.position
        return math.hypot(t.transform.translation.x - p.x, t.transform.translation.y - p.y)

    def test_1_rates(self):
        # launch/sim_base.yaml: rate 50 Hz, scan_rate 10 Hz.
        self.assertAlmostEqual(self.rate_of('/odom', Odometry), 50.0, delta=5.0)
        self.assertAlmostEqual(self.rate_of('/scan', LaserScan), 10.0, delta=1.5)
        scan = rospy.wait_for_message('/scan', LaserScan, timeout=5)
        self.assertEqual(len(scan.ranges), 271)

    def test_2_drift_and_relocalisation(self):
        # Re-localise now (the estimate is exact then, and the next periodic one is 4 s away).
        rospy.wait_for_service('/sim_base/relocalize', timeout=10)
        relocalize = rospy.ServiceProxy('/sim_base/relocalize', Trigger)
        self.assertTrue(relocalize().success)
        rospy.sleep(0.2)
        self.assertLess(self.estimate_error(), 1e-6)
        # Drive 1 s at 0.3 m/s along the free bottom of lse_arena: with a 20 % distance error
        # the tf estimate runs ahead of the truth by about 0.2 * distance.
        x0 = self.truth.pose.pose.position.x
        t = Twist()
        t.linear.x = 0.3
        r = rospy.Rate(20)
        end = rospy.Time.now() + rospy.Duration(1.0)
        while rospy.Time.now() < end:
            self.cmd.publish(t)
            r.sleep()
        self.cmd.publish(Twist())
        rospy.sleep(0.6)
        travelled = self.truth.pose.pose.position.x - x0
        self.assertGreater(travelled, 0.2)
        err = self.estimate_error()
        if err < 1e-6:
            self.fail('no drift seen (a periodic re-localisation may have hit; period 4 s)')
        self.assertAlmostEqual(err, 0.2 * travelled, delta=0.02)
        self.assertTrue(relocalize().success)
        rospy.sleep(0.2)
        self.assertLess(self.estimate_error(), 1e-6)

    def test_3_periodic_relocalisation(self):
        # Within one period (4 s after test_2's re-localisation) map -> odom is corrected
        # without being asked.
        t = Twist()
        t.linear.x = -0.1
        r = rospy.Rate(20)
        seen_error, corrected = False, False
        end = rospy.Time.now() + rospy.Duration(5.0)
        while rospy.Time.now() < end:
            self.cmd.publish(t)
            r.sleep()
            e = self.estimate_error()
            seen_error = seen_error or e > 1e-3
            corrected = corrected or (seen_error and e < 1e-3)
        self.cmd.publish(Twist())
        self.assertTrue(seen_error)
        self.assertTrue(corrected, 'map -> odom was not corrected within 5 s')

    def test_4_second_robot(self):
        t = self.tf.lookup_transform('map', 'robot2/base_link', rospy.Time(0), rospy.Duration(5))
        self.assertAlmostEqual(t.transform.translation.x, 3.0, places=6)
        self.assertAlmostEqual(t.transform.translation.y, 0.7, places=6)
        scan = rospy.wait_for_message('/robot2/scan', LaserScan, timeout=5)
        self.assertEqual(scan.header.frame_id, 'robot2/base_laser')
        # It has seen the shared map: facing west from x = 3.0 the west wall is not hidden.
        self.assertTrue(any(math.isfinite(r) for r in scan.ranges))

    def test_5_random_obstacles_and_move_base(self):
        markers = rospy.wait_for_message('/sim_base/obstacles', MarkerArray, timeout=5)
        discs = [m for m in markers.markers if m.action == m.ADD and m.type == m.CYLINDER]
        self.assertEqual(len(discs), 2)
        for m in discs:
            self.assertAlmostEqual(m.scale.x, 0.2, places=9)
        client = actionlib.SimpleActionClient('move_base', MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(10)))

    def test_6_robots_see_each_other(self):
        # Take the random obstacles away, so that only the other robot stands between them.
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)
        self.assertEqual(remove('random_0').removed + remove('random_1').removed, 2)
        rospy.sleep(0.3)
        x1 = self.truth.pose.pose.position.x
        y1 = self.truth.pose.pose.position.y
        self.assertAlmostEqual(y1, 0.7, places=6)
        # Robot 1 faces east (beam 135 of 271 is straight ahead); robot 2 stands at x = 3.0
        # facing west, a disc of 0.15 m painted from the cell boundary x = 2.85 on (one cell of
        # slack for the painting of its 32-gon).
        scan = rospy.wait_for_message('/scan', LaserScan, timeout=5)
        self.assertAlmostEqual(scan.ranges[135], 2.85 - x1, delta=0.06)
        scan2 = rospy.wait_for_message('/robot2/scan', LaserScan, timeout=5)
        self.assertAlmostEqual(scan2.ranges[135], 3.0 - (x1 + 0.15), delta=0.06)
        markers = rospy.wait_for_message('/sim_base/obstacles', MarkerArray, timeout=5)
        self.assertEqual(len([m for m in markers.markers if m.action == m.ADD]), 1)  # robot 2


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'sim_launch', SimLaunchTest, sys.argv)
