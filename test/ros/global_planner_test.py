#!/usr/bin/python3
"""rostest: global_planner's ~potential (navfn's) and its run-time tunables (dynamic_reconfigure)."""
import math
import os
import sys
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Path
from nav_msgs.srv import GetPlan

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import set_yaw  # noqa: E402


def stamped(x, y, yaw=0.0):
    p = PoseStamped()
    p.header.frame_id = 'map'
    p.pose.position.x, p.pose.position.y = x, y
    set_yaw(p.pose.orientation, yaw)
    return p


def points(plan):
    return [(p.pose.position.x, p.pose.position.y) for p in plan.poses]


def length(pts):
    return sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))


class GlobalPlannerReconfigureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('global_planner_test')
        cls.plans = []
        rospy.Subscriber('/global_planner/plan', Path, lambda m: cls.plans.append((time.time(), m)))
        cls.map = rospy.wait_for_message('/map', OccupancyGrid, timeout=20)
        rospy.wait_for_service('/global_planner/make_plan', timeout=20)
        cls.make_plan = rospy.ServiceProxy('/global_planner/make_plan', GetPlan)
        cls.client = dynamic_reconfigure.client.Client('/global_planner', timeout=20)
        cls.goal_pub = rospy.Publisher('/move_base/current_goal', PoseStamped, queue_size=1, latch=True)
        rospy.sleep(1.0)

    def occupied(self):
        info = self.map.info
        return [(info.origin.position.x + (i % info.width + 0.5) * info.resolution,
                 info.origin.position.y + (i // info.width + 0.5) * info.resolution)
                for i, v in enumerate(self.map.data) if v >= 65]

    def clearance(self, pts):
        occ = self.occupied()
        return min(min(math.hypot(x - ox, y - oy) for ox, oy in occ) for x, y in pts)

    def test_0_potential(self):
        # navfn's ~potential: the cost to the goal from every cell on a rank scale, 0 at the goal,
        # never increasing along the plan toward it, -1 on the map's obstacles.
        pots = []
        sub = rospy.Subscriber('/global_planner/potential', OccupancyGrid, pots.append)
        try:
            deadline = time.time() + 5
            while time.time() < deadline and sub.get_num_connections() == 0:
                rospy.sleep(0.05)
            plan = self.make_plan(stamped(0.5, 0.5), stamped(0.4, 2.4), 0.0).plan
            self.assertGreater(len(plan.poses), 10)
            deadline = time.time() + 5
            while time.time() < deadline and not pots:
                rospy.sleep(0.05)
        finally:
            sub.unregister()
        self.assertTrue(pots, 'no /global_planner/potential after make_plan')
        g = pots[-1]
        self.assertEqual((g.info.width, g.info.height), (self.map.info.width, self.map.info.height))

        def at(x, y):
            i = int((x - g.info.origin.position.x) / g.info.resolution)
            j = int((y - g.info.origin.position.y) / g.info.resolution)
            return g.data[j * g.info.width + i]
        values = [at(*p) for p in points(plan)]
        self.assertEqual(values[-1], 0)
        self.assertGreater(values[0], 10)  # a rank: the share of reached cells nearer the goal
        self.assertTrue(all(a >= b for a, b in zip(values, values[1:])), values)
        self.assertTrue(all(g.data[i] == -1 for i, v in enumerate(self.map.data) if v >= 65))

    def test_1_starts_from_the_node_parameters(self):
        c = self.client.get_configuration(timeout=10)
        # launch/global_planner.yaml, and the structs' defaults for what it leaves unset
        self.assertEqual(c['planner'], 'dijkstra')
        self.assertEqual(c['default_tolerance'], 0.0)
        self.assertAlmostEqual(c['robot_radius'], 0.15)
        self.assertAlmostEqual(c['cspace_tolerance'], 0.05)
        self.assertAlmostEqual(c['inflation_radius'], 0.55)
        self.assertEqual(c['planner_frequency'], 0.0)

    def test_2_default_tolerance(self):
        wall = stamped(1.98, 2.2)  # inside lse_arena's middle wall
        self.assertEqual(len(self.make_plan(stamped(0.5, 0.5), wall, 0.0).plan.poses), 0)
        self.client.update_configuration({'default_tolerance': 0.3})
        res = self.make_plan(stamped(0.5, 0.5), wall, 0.0)  # 0: the (new) default
        self.assertGreater(len(res.plan.poses), 0)
        end = res.plan.poses[-1].pose.position
        self.assertLessEqual(math.hypot(end.x - 1.98, end.y - 2.2), 0.3 + 1e-6)
        self.client.update_configuration({'default_tolerance': 0.0})
        self.assertEqual(len(self.make_plan(stamped(0.5, 0.5), wall, 0.0).plan.poses), 0)

    def test_3_planner_and_cspace(self):
        start, goal = stamped(0.5, 0.5), stamped(3.4, 2.5)
        dijkstra = points(self.make_plan(start, goal, 0.0).plan)
        self.assertGreater(len(dijkstra), 10)
        self.client.update_configuration({'planner': 'path_transform', 'alpha': 50.0, 'influence_distance': 0.6})
        pt = points(self.make_plan(start, goal, 0.0).plan)
        self.assertGreater(len(pt), 10)
        # The path transform trades length for clearance: no shorter, and farther from the walls.
        self.assertGreaterEqual(length(pt), length(dijkstra) - 1e-6)
        self.assertGreater(self.clearance(pt), self.clearance(dijkstra) + 0.02)
        # A bad name is refused; the planner in force stays.
        # (update_configuration answers the configuration in force; get_configuration may
        # still hold the previous parameter_updates message.)
        self.assertEqual(self.client.update_configuration({'planner': 'no_such_planner'})['planner'], 'path_transform')
        self.assertEqual(points(self.make_plan(start, goal, 0.0).plan), pt)
        self.client.update_configuration({'planner': 'dijkstra'})
        self.assertEqual(points(self.make_plan(start, goal, 0.0).plan), dijkstra)
        # A robot too wide for lse_arena (the start 0.5 m from two walls, the passages under
        # 1.3 m): the C-space is rebuilt and no path is left. (inflation_radius must stay at
        # least the grown radius: CSpaceOptions refuses it otherwise, and the old values stay.)
        self.assertAlmostEqual(self.client.update_configuration({'robot_radius': 0.6})['robot_radius'], 0.15)
        self.assertAlmostEqual(
            self.client.update_configuration({'robot_radius': 0.6, 'inflation_radius': 1.0})['robot_radius'], 0.6)
        self.assertEqual(len(self.make_plan(start, goal, 0.0).plan.poses), 0)
        self.client.update_configuration({'robot_radius': 0.15, 'inflation_radius': 0.55})
        self.assertEqual(points(self.make_plan(start, goal, 0.0).plan), dijkstra)

    def test_4_planner_frequency(self):
        self.goal_pub.publish(stamped(3.4, 2.5))
        rospy.sleep(1.0)  # the plan for the new goal
        n0 = len(self.plans)
        rospy.sleep(2.0)
        self.assertLessEqual(len(self.plans) - n0, 0, 'replanned with planner_frequency 0')
        self.client.update_configuration({'planner_frequency': 4.0})
        t0 = time.time()
        rospy.sleep(3.0)
        stamps = [t for t, _ in self.plans if t > t0 + 0.3]
        self.assertGreaterEqual(len(stamps), 9, 'about 4 Hz over 2.7 s')
        self.assertLessEqual(len(stamps), 13)
        self.client.update_configuration({'planner_frequency': 0.0})
        rospy.sleep(0.5)
        n1 = len(self.plans)
        rospy.sleep(1.5)
        self.assertEqual(len(self.plans), n1, 'still replanning after planner_frequency 0')


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'global_planner', GlobalPlannerReconfigureTest, sys.argv)
