#!/usr/bin/python3
"""rostest: the harmonic navigation stack (global_planner + local_planner) on lse_arena."""
import math
import os
import sys
import time

import rospkg
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from nav_msgs.srv import GetPlan, LoadMap
from visualization_msgs.msg import Marker
from harmonic_nav.srv import AddObstacle, AddObstacleRequest, RemoveObstacle

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import SimBaseCase, goal_at, stamped  # noqa: E402

XY_TOL, YAW_TOL = 0.1, 0.1  # launch/local_planner.yaml


class NavigationTest(SimBaseCase):
    @classmethod
    def setUpClass(cls):
        cls.plans = []
        cls.potentials = []
        cls.windows = []
        cls.solver_diags = []
        cls.start('navigation_test')
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diag)
        rospy.Subscriber('/global_planner/plan', Path, cls.plans.append)
        rospy.Subscriber('/move_base/potential', OccupancyGrid, cls.potentials.append)
        rospy.Subscriber('/move_base/window', Marker, cls.windows.append)
        rospy.wait_for_service('/global_planner/make_plan', timeout=20)
        rospy.sleep(1.0)  # both planners have the map

    @classmethod
    def on_diag(cls, msg):
        cls.solver_diags.extend(st for st in msg.status if st.name.endswith('harmonic window'))

    def test_1_reaches_a_goal_across_the_map_without_collision(self):
        self.place(0.5, 0.5, 0.0)
        del self.plans[:]
        t0 = time.time()
        # Behind the west wall (y = 1.5 m, x < 0.8 m): the path goes around its end.
        self.client.send_goal(goal_at(0.4, 2.4, math.pi / 2))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(45)), 'no result in 45 s')
        elapsed = time.time() - t0
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        x, y, a = self.pose()
        self.assertLess(math.hypot(x - 0.4, y - 2.4), XY_TOL + 0.03, 'at (%.3f, %.3f)' % (x, y))
        self.assertLess(abs(math.atan2(math.sin(a - math.pi / 2), math.cos(a - math.pi / 2))), YAW_TOL + 0.05)
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')
        rospy.loginfo('goal across lse_arena reached in %.1f s', elapsed)
        # The global planner planned to the current goal; the local planner showed its window.
        self.assertTrue(self.plans and len(self.plans[-1].poses) > 10, 'no ~plan for the goal')
        end = self.plans[-1].poses[-1].pose.position
        self.assertLess(math.hypot(end.x - 0.4, end.y - 2.4), 0.05)
        self.assertTrue(self.potentials, 'no ~potential')
        grid = self.potentials[-1]
        self.assertEqual(grid.info.width, 40)
        self.assertEqual(max(grid.data), 100)
        self.assertEqual(min(v for v in grid.data if v >= 0), 0)
        self.assertTrue(self.windows and len(self.windows[-1].points) == 5)
        # The solver's state on /diagnostics: at least once certified for descent.
        self.assertTrue(self.solver_diags, 'no harmonic window diagnostics')
        certified = [st for st in self.solver_diags
                     if {kv.key: kv.value for kv in st.values}.get('descent certified') == 'true']
        self.assertTrue(certified, self.solver_diags[-1].message)
        rospy.loginfo('solver: %s', certified[-1].message)

    def test_2_unreachable_goal_is_aborted_with_a_reason(self):
        self.place(0.5, 0.5, 0.0)
        t0 = time.time()
        self.client.send_goal(goal_at(1.98, 2.2, 0.0))  # in the middle wall
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertLess(time.time() - t0, 5.0)
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertIn('unreachable', self.client.get_goal_status_text())
        self.assertIn('obstacle', self.client.get_goal_status_text())
        self.assertFalse(self.collision_seen)

    def test_3_cancel_stops_the_robot(self):
        self.place(0.5, 0.6, 0.0)
        self.assert_cancel_stops(goal_at(3.5, 0.6, 0.0), drive_s=2.5, min_x=0.7, max_x=3.0)

    def test_4_make_plan(self):
        make_plan = rospy.ServiceProxy('/global_planner/make_plan', GetPlan)
        res = make_plan(stamped(0.5, 0.5, 0.0), stamped(0.4, 2.4, 0.0), 0.0)
        self.assertGreater(len(res.plan.poses), 10)
        pts = [(p.pose.position.x, p.pose.position.y) for p in res.plan.poses]
        length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))
        self.assertGreater(length, math.hypot(0.1, 1.9) + 0.3)  # around the wall's end
        # A goal in the wall: empty without tolerance, a nearby free cell with 0.3 m.
        self.assertEqual(len(make_plan(stamped(0.5, 0.5, 0.0), stamped(1.98, 2.2, 0.0), 0.0).plan.poses), 0)
        res = make_plan(stamped(0.5, 0.5, 0.0), stamped(1.98, 2.2, 0.0), 0.3)
        self.assertGreater(len(res.plan.poses), 0)
        end = res.plan.poses[-1].pose.position
        self.assertLessEqual(math.hypot(end.x - 1.98, end.y - 2.2), 0.3 + 1e-6)

    def test_5_obstacle_appearing_on_the_path_is_avoided(self):
        # Discovery: a disc appears on the straight path while the robot drives; the laser hits
        # enter the window, the path is replanned around it, the goal is reached, no collision.
        self.place(0.5, 0.8, 0.0)
        add = rospy.ServiceProxy('/sim_base/add_obstacle', AddObstacle)
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)
        self.client.send_goal(goal_at(3.4, 0.8, 0.0))
        rospy.sleep(1.5)
        self.assertGreater(self.pose()[0], 0.6)
        req = AddObstacleRequest()
        req.id = 'box'
        req.radius = 0.15
        req.pose.x, req.pose.y = 2.2, 0.8
        res = add(req)
        self.assertTrue(res.success, res.message)
        closest = [float('inf')]

        def watch(msg):
            p = msg.pose.pose.position
            closest[0] = min(closest[0], math.hypot(p.x - 2.2, p.y - 0.8))
        sub = rospy.Subscriber('/sim_base/ground_truth', Odometry, watch)
        try:
            self.assertTrue(self.client.wait_for_result(rospy.Duration(40)), 'no result in 40 s')
            self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        finally:
            sub.unregister()
            remove('box')
        x, y, _ = self.pose()
        self.assertLess(math.hypot(x - 3.4, y - 0.8), XY_TOL + 0.03)
        self.assertGreater(closest[0], 0.15 + 0.15)  # disc radius + robot radius
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')
        rospy.loginfo('passed the obstacle at %.3f m from its centre', closest[0])

    def test_5b_a_removed_obstacle_is_cleared_by_the_laser_at_once(self):
        # A disc stands on the goal: the goal is blocked by its laser hits and the base waits.
        # When the disc is removed, the laser's beams pass through the hit cells and free them
        # (raytrace clearing): the robot drives within a fraction of hit_lifetime, not after it.
        lifetime = rospy.get_param('/move_base/hit_lifetime')
        self.assertGreater(lifetime, 1.0)
        self.place(0.5, 0.8, 0.0)
        add = rospy.ServiceProxy('/sim_base/add_obstacle', AddObstacle)
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)
        req = AddObstacleRequest()
        req.id = 'gate'
        req.radius = 0.15
        req.pose.x, req.pose.y = 1.45, 0.8  # its near side at x = 1.30, the goal
        res = add(req)
        self.assertTrue(res.success, res.message)
        moving = []
        sub = rospy.Subscriber('/cmd_vel', Twist,
                               lambda m: moving.append(time.time()) if abs(m.linear.x) > 1e-6 or abs(m.angular.z) > 1e-6 else None)
        try:
            rospy.sleep(1.0)  # scans of it
            self.client.send_goal(goal_at(1.3, 0.8, 0.0))
            rospy.sleep(2.0)
            self.assertEqual(self.client.get_state(), GoalStatus.ACTIVE, self.client.get_goal_status_text())
            x0 = self.pose()[0]
            self.assertLess(abs(x0 - 0.5), 0.05, 'the robot drove at a blocked goal')
            del moving[:]
            t_removed = time.time()
            remove('gate')
            self.assertTrue(self.client.wait_for_result(rospy.Duration(15)), 'no result in 15 s')
            self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        finally:
            sub.unregister()
            remove('gate')
        self.assertTrue(moving, 'no motion command after the removal')
        delay = moving[0] - t_removed
        rospy.loginfo('first motion command %.2f s after the obstacle was removed (hit_lifetime %.1f s)', delay, lifetime)
        self.assertLess(delay, min(1.5, 0.5 * lifetime))
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')

    def test_6_global_planner_replans_when_the_map_changes(self):
        # (1.98, 1.7) is inside lse_arena's middle wall, but free in the 3 m x 2 m box.
        make_plan = rospy.ServiceProxy('/global_planner/make_plan', GetPlan)
        self.assertEqual(len(make_plan(stamped(0.5, 0.5, 0.0), stamped(1.98, 1.7, 0.0), 0.0).plan.poses), 0)
        self.place(1.0, 1.0, 0.0)
        n_plans = len(self.plans)
        rospy.wait_for_service('/change_map', timeout=10)
        change = rospy.ServiceProxy('/change_map', LoadMap)
        box = rospkg.RosPack().get_path('harmonic_nav') + '/test/ros/data/box.yaml'
        self.assertEqual(change(box).result, 0)
        deadline = time.time() + 10
        while time.time() < deadline and len(self.plans) == n_plans:
            rospy.sleep(0.1)
        self.assertGreater(len(self.plans), n_plans, 'no ~plan after the map change')
        poses = []
        while time.time() < deadline and not poses:
            poses = make_plan(stamped(0.5, 0.5, 0.0), stamped(1.98, 1.7, 0.0), 0.0).plan.poses
            rospy.sleep(0.1)
        self.assertGreater(len(poses), 0, 'make_plan still on the old map')
        pts = [(p.pose.position.x, p.pose.position.y) for p in poses]
        length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))
        # An empty room: the 8-connected path is at most the octile distance (1.083 x straight).
        self.assertLess(length, 1.09 * math.hypot(1.48, 1.2) + 0.1)


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'navigation', NavigationTest, sys.argv)
