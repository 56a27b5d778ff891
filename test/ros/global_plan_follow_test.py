#!/usr/bin/python3
"""rostest: the local planner follows the global plan, and a blocked plan is replanned globally.

1. No obstacle: from (0.4, 0.5) into the north-east room (3.4, 2.0) - through the opening north
   of the west stub and the gate north of the middle wall - every robot pose (ground truth,
   after the first plan for the goal came) lies within FOLLOW_BOUND of the global plan in force
   at that time (the newest global_planner/plan received before it), and the diagnostics say the
   window follows `global_planner/plan`.
2. From (3.0, 0.5) to (0.4, 2.4), a disc drives south into that opening (moving at 0.25 m/s,
   then stopped on the plan where it passes y = 1.6, beside the stub's end): the global
   planner's obstacle layer sees it (cells at 99 around it in /global_planner/costmap), the
   global plan changes to one that keeps the robot's radius off the
   disc, the robot keeps within FOLLOW_BOUND of the plans after it and reaches the goal, and
   sim_base reports no collision.
3. move_base's clear_costmaps clears global_planner's obstacle layer too: a disc seen from
   (2.4, 0.8), the robot moved out of its sight, the call clears it in /global_planner/costmap
   within 1.5 s (its hit_lifetime, 3 s, would take longer).
"""
import math
import os
import sys
import time

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import OccupancyGrid, Path
from std_srvs.srv import Empty
from visualization_msgs.msg import MarkerArray
from harmonic_nav.srv import AddObstacle, AddObstacleRequest, RemoveObstacle

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import SimBaseCase, goal_at  # noqa: E402

FOLLOW_BOUND = 0.3  # [m] robot pose to the global plan's polyline
ROBOT_RADIUS = 0.15  # launch/sim_base.yaml
DISC = 0.15          # [m] the obstacle's radius


def seg_dist(px, py, ax, ay, bx, by):
    dx, dy = bx - ax, by - ay
    L = dx * dx + dy * dy
    t = 0.0 if L == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / L))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


def dist_to_path(x, y, pts):
    if len(pts) == 1:
        return math.hypot(x - pts[0][0], y - pts[0][1])
    return min(seg_dist(x, y, a[0], a[1], b[0], b[1]) for a, b in zip(pts, pts[1:]))


class GlobalPlanFollowTest(SimBaseCase):
    @classmethod
    def setUpClass(cls):
        cls.plans = []      # (wall time received, [(x, y)])
        cls.poses = []      # (wall time, x, y)
        cls.sources = []
        cls.obstacles = []
        cls.costmaps = []
        cls.start('global_plan_follow_test')
        rospy.Subscriber('/global_planner/plan', Path, cls.on_plan)
        rospy.Subscriber('/global_planner/costmap', OccupancyGrid, cls.costmaps.append)
        rospy.Subscriber('/sim_base/obstacles', MarkerArray, cls.on_obstacles)
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diag)
        rospy.wait_for_service('/sim_base/add_obstacle', timeout=20)
        rospy.sleep(1.0)

    @classmethod
    def on_truth(cls, msg):
        SimBaseCase.on_truth.__func__(cls, msg)
        p = msg.pose.pose.position
        cls.poses.append((time.time(), p.x, p.y))

    @classmethod
    def on_plan(cls, msg):
        cls.plans.append((time.time(), [(p.pose.position.x, p.pose.position.y) for p in msg.poses]))

    @classmethod
    def on_obstacles(cls, msg):
        cls.obstacles = [(m.pose.position.x, m.pose.position.y) for m in msg.markers
                         if m.action == m.ADD and m.ns == 'obstacles']

    @classmethod
    def on_diag(cls, msg):
        for st in msg.status:
            if st.name.endswith('harmonic window'):
                cls.sources.append({kv.key: kv.value for kv in st.values}.get('global path source'))

    def place(self, x, y, yaw):
        SimBaseCase.place(self, x, y, yaw, settle=0.5)

    def deviation(self, t0, t1, plans_from):
        """The largest distance of a robot pose in [t0, t1] from the plan in force then (the
        newest received since plans_from)."""
        worst, at = 0.0, None
        for t, x, y in self.poses:
            if t < t0 or t > t1:
                continue
            plan = None
            for tp, pts in self.plans:
                if plans_from <= tp <= t and pts:
                    plan = pts
            if plan is None:
                continue
            d = dist_to_path(x, y, plan)
            if d > worst:
                worst, at = d, (round(x, 2), round(y, 2))
        return worst, at

    def go(self, x, y, yaw, limit):
        """Sends the goal; waits for the result. Returns (t_sent, t_first_plan)."""
        n = len(self.plans)
        t_sent = time.time()
        self.client.send_goal(goal_at(x, y, yaw))
        deadline = time.time() + 5
        while time.time() < deadline and len(self.plans) == n:
            rospy.sleep(0.02)
        self.assertGreater(len(self.plans), n, 'no global_planner/plan for the goal')
        t_plan = self.plans[n][0]
        return t_sent, t_plan

    def test_1_follows_the_global_plan(self):
        self.place(0.4, 0.5, 0.0)
        del self.sources[:]
        _, t_plan = self.go(3.4, 2.0, 0.0, 45)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(45)), 'no result in 45 s')
        t_end = time.time()
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED,
                         self.client.get_goal_status_text())
        worst, at = self.deviation(t_plan, t_end, t_plan)
        plans = [p for t, p in self.plans if t >= t_plan]
        rospy.loginfo('no obstacle: %d global plans, the robot at most %.3f m from the plan '
                      '(at %s)', len(plans), worst, at)
        self.assertLess(worst, FOLLOW_BOUND, 'the robot left the global plan at %s' % (at,))
        srcs = [s for s in self.sources if s]
        self.assertTrue(srcs and srcs.count('global_planner/plan') >= 0.8 * len(srcs), srcs)
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')

    def test_2_blocked_plan_replanned_and_followed(self):
        add = rospy.ServiceProxy('/sim_base/add_obstacle', AddObstacle)
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)
        self.place(3.0, 0.5, math.pi)
        goal = (0.4, 2.4)
        _, t_plan = self.go(goal[0], goal[1], math.pi / 2, 45)
        first = self.plans[-1][1]
        # The disc drives south into the opening, onto the first plan where it passes y = 1.6
        # (beside the stub's end), and stops there.
        on = min(first, key=lambda p: abs(p[1] - 1.6))
        req = AddObstacleRequest()
        req.id = 'blocker'
        req.radius = DISC
        req.pose.x, req.pose.y = on[0], on[1] + 0.5
        req.velocity.linear.y = -0.25
        res = add(req)
        self.assertTrue(res.success, res.message)
        try:
            deadline = time.time() + 6
            stop = None
            while time.time() < deadline:
                near = [o for o in self.obstacles if abs(o[0] - on[0]) < 0.05]
                if near and near[0][1] <= on[1] + 0.03:
                    stop = near[0]
                    break
                rospy.sleep(0.01)
            self.assertIsNotNone(stop, 'the disc did not reach the opening: %s' % self.obstacles)
            req.pose.x, req.pose.y = stop
            req.velocity.linear.y = 0.0
            res = add(req)  # the same id: replaced, now standing still
            self.assertTrue(res.success, res.message)
            t_stop = time.time()
            self.assertLess(min(math.hypot(x - stop[0], y - stop[1]) for x, y in first),
                            DISC + ROBOT_RADIUS, 'the first plan did not cross the disc')
            self.assertTrue(self.client.wait_for_result(rospy.Duration(45)), 'no result in 45 s')
            t_end = time.time()
            text = self.client.get_goal_status_text()
            self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, text)
        finally:
            remove('blocker')
        x, y, _ = self.pose()
        self.assertLess(math.hypot(x - goal[0], y - goal[1]), 0.15)
        # A new plan after the disc stopped, one that keeps the robot off it.
        after = [(t, p) for t, p in self.plans if t >= t_stop and p]
        clear = [min(math.hypot(px - stop[0], py - stop[1]) for px, py in p) for _, p in after]
        rospy.loginfo('blocked: %d plans after the disc stopped at (%.2f, %.2f), their closest '
                      'approach to it %s m', len(after), stop[0], stop[1],
                      [round(c, 3) for c in clear])
        self.assertTrue(after, 'no global plan after the disc stopped')
        replans = [t for t, p in self.plans if t_plan < t and p]
        self.assertTrue(replans, 'the global plan never changed')
        # The first plan made after the disc stood still in the way avoids it.
        self.assertGreaterEqual(clear[0], DISC + ROBOT_RADIUS - 0.03,
                                'the new plan crosses the disc')
        worst, at = self.deviation(after[0][0] + 0.5, t_end, after[0][0])
        rospy.loginfo('blocked: the robot at most %.3f m from the new plans (at %s)', worst, at)
        self.assertLess(worst, FOLLOW_BOUND, 'the robot left the new plan at %s' % (at,))
        # The global planner's obstacle layer showed the disc.
        seen = 0
        for g in self.costmaps:
            i0, r = g.info, g.info.resolution
            n = 0
            for j in range(g.info.height):
                cy = i0.origin.position.y + (j + 0.5) * r
                if abs(cy - stop[1]) > DISC + 0.2:
                    continue
                for i in range(g.info.width):
                    cx = i0.origin.position.x + (i + 0.5) * r
                    if math.hypot(cx - stop[0], cy - stop[1]) <= DISC + 0.1 and \
                            g.data[j * g.info.width + i] == 99:
                        n += 1
            seen = max(seen, n)
        self.assertGreater(seen, 10, 'the disc never showed in /global_planner/costmap')
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')

    def disc_cells(self, g, x, y):
        """Cells at 99 within DISC + 0.1 m of (x, y) in a costmap."""
        i0, r, n = g.info, g.info.resolution, 0
        for j in range(i0.height):
            for i in range(i0.width):
                cx = i0.origin.position.x + (i + 0.5) * r
                cy = i0.origin.position.y + (j + 0.5) * r
                if math.hypot(cx - x, cy - y) <= DISC + 0.1 and g.data[j * i0.width + i] == 99:
                    n += 1
        return n

    def test_3_clear_costmaps_clears_the_global_planners_layer_too(self):
        add = rospy.ServiceProxy('/sim_base/add_obstacle', AddObstacle)
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)
        clear = rospy.ServiceProxy('/move_base/clear_costmaps', Empty)
        self.place(2.4, 0.8, 0.0)
        req = AddObstacleRequest()
        req.id = 'seen'
        req.radius = DISC
        req.pose.x, req.pose.y = 3.0, 0.8
        self.assertTrue(add(req).success)
        try:
            deadline = time.time() + 5
            while time.time() < deadline and not (
                    self.costmaps and self.disc_cells(self.costmaps[-1], 3.0, 0.8) > 10):
                rospy.sleep(0.1)
            self.assertGreater(self.disc_cells(self.costmaps[-1], 3.0, 0.8), 10,
                               'the disc is not in /global_planner/costmap')
            # Out of the laser's sight (the north-east room), its hits would stay for
            # hit_lifetime (3 s); move_base's clear_costmaps clears them in both planners.
            self.place(3.0, 2.3, 0.0)
            n = len(self.costmaps)
            t0 = time.time()
            clear()
            deadline = t0 + 1.5
            while time.time() < deadline and not any(
                    self.disc_cells(g, 3.0, 0.8) <= 2 for g in self.costmaps[n:]):
                rospy.sleep(0.05)
            took = time.time() - t0
        finally:
            remove('seen')
        self.assertTrue(any(self.disc_cells(g, 3.0, 0.8) <= 2 for g in self.costmaps[n:]),
                        'clear_costmaps left the hits in /global_planner/costmap')
        rospy.loginfo('clear_costmaps: global_planner\'s layer cleared within %.2f s', took)


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'global_plan_follow', GlobalPlanFollowTest)
