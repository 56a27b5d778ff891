#!/usr/bin/python3
"""rostest: harmonic_nav as a move_base drop-in, seen by a client that uses move_base's names only.

The navigation is reached only through move_base's interface (actionlib `move_base`,
`/move_base/make_plan`, `/move_base/clear_costmaps`, `/move_base_simple/goal`,
`/move_base/global_costmap/costmap`, `/move_base/local_costmap/costmap`,
`/move_base/recovery_status`) and the standard `/map`, `/initialpose`; the simulated world
(an obstacle added, the robot's true pose) through the simulator's services and topics.
"""
import math
import os
import sys
import time

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, RecoveryStatus
from nav_msgs.msg import OccupancyGrid
from nav_msgs.srv import GetPlan
from std_srvs.srv import Empty
from harmonic_nav.srv import AddObstacle, AddObstacleRequest, RemoveObstacle

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import SimBaseCase, goal_at, stamped  # noqa: E402

XY_TOL = 0.1  # launch/local_planner.yaml
# A disc closing the only way into lse_arena's north-east room (the 0.6 m gap between the end of
# the middle wall at (2.0, 2.35) and the north wall), and a goal in that room.
GATE = (2.0, 2.65, 0.3)
ROOM_GOAL = (3.4, 1.9)
MOVE_BASE_ORDER = ['conservative_reset', 'rotate_recovery', 'aggressive_reset', 'rotate_recovery']


def cells_near(grid, x, y, r):
    """Indices of the grid's cells whose centre lies within r of (x, y)."""
    info = grid.info
    out = []
    for j in range(info.height):
        for i in range(info.width):
            cx = info.origin.position.x + (i + 0.5) * info.resolution
            cy = info.origin.position.y + (j + 0.5) * info.resolution
            if math.hypot(cx - x, cy - y) <= r:
                out.append(j * info.width + i)
    return out


class MoveBaseDropInTest(SimBaseCase):
    @classmethod
    def setUpClass(cls):
        cls.global_costmaps = []
        cls.local_costmaps = []
        cls.recoveries = []
        cls.start('move_base_dropin_test')
        rospy.Subscriber('/move_base/global_costmap/costmap', OccupancyGrid, cls.global_costmaps.append)
        rospy.Subscriber('/move_base/local_costmap/costmap', OccupancyGrid, cls.local_costmaps.append)
        rospy.Subscriber('/move_base/recovery_status', RecoveryStatus, cls.recoveries.append)
        cls.simple_pub = rospy.Publisher('/move_base_simple/goal', PoseStamped, queue_size=1, latch=True)
        rospy.wait_for_service('/move_base/make_plan', timeout=20)
        rospy.wait_for_service('/move_base/clear_costmaps', timeout=20)
        cls.make_plan = rospy.ServiceProxy('/move_base/make_plan', GetPlan)
        cls.clear = rospy.ServiceProxy('/move_base/clear_costmaps', Empty)
        cls.map = rospy.wait_for_message('/map', OccupancyGrid, timeout=20)
        deadline = time.time() + 20
        while time.time() < deadline and not cls.global_costmaps:
            rospy.sleep(0.1)
        assert cls.global_costmaps, 'no /move_base/global_costmap/costmap'

    def place(self, x, y, yaw):
        SimBaseCase.place(self, x, y, yaw, settle=0.5)

    def test_1_global_costmap_is_the_map_on_costmap_2ds_scale(self):
        g = self.global_costmaps[0]
        self.assertEqual((g.info.width, g.info.height), (self.map.info.width, self.map.info.height))
        self.assertAlmostEqual(g.info.resolution, self.map.info.resolution, places=6)
        self.assertEqual(g.header.frame_id, 'map')
        lethal = {i for i, v in enumerate(g.data) if v == 100}
        occupied = {i for i, v in enumerate(self.map.data) if v >= 65}
        self.assertGreater(len(occupied), 100)
        self.assertEqual(lethal, occupied, 'lethal cells differ from the occupied ones')
        values = set(g.data)
        self.assertTrue(values <= set(range(-1, 101)), values)
        self.assertIn(99, values)  # inscribed
        self.assertTrue(any(1 <= v <= 98 for v in values), 'no graded cost')
        self.assertIn(0, values)

    def test_2_make_plan(self):
        self.place(0.5, 0.5, 0.0)
        plan = self.make_plan(stamped(0.5, 0.5, 0.0), stamped(0.4, 2.4, 0.0), 0.0).plan
        self.assertGreater(len(plan.poses), 10)
        self.assertEqual(plan.header.frame_id, 'map')
        last = plan.poses[-1].pose.position
        self.assertLess(math.hypot(last.x - 0.4, last.y - 2.4), 0.05)
        # Around the west wall (x 0 .. 0.8 at y 1.45): the plan passes east of its end.
        self.assertGreater(max(p.pose.position.x for p in plan.poses), 0.8)
        # An empty start frame: from the robot's pose, as move_base's make_plan.
        empty_start = PoseStamped()
        plan = self.make_plan(empty_start, stamped(1.5, 1.0, 0.0), 0.0).plan
        self.assertGreater(len(plan.poses), 5)
        first = plan.poses[0].pose.position
        self.assertLess(math.hypot(first.x - 0.5, first.y - 0.5), 0.1)
        # A goal in the wall: no plan, and with a tolerance one that ends near it.
        self.assertEqual(len(self.make_plan(stamped(0.5, 0.5, 0.0), stamped(0.4, 1.45, 0.0), 0.0).plan.poses), 0)
        plan = self.make_plan(stamped(0.5, 0.5, 0.0), stamped(0.4, 1.45, 0.0), 0.3).plan
        self.assertGreater(len(plan.poses), 0)
        last = plan.poses[-1].pose.position
        self.assertLess(math.hypot(last.x - 0.4, last.y - 1.45), 0.3 + 1e-6)

    def test_3_goal_is_reached_with_a_local_costmap(self):
        del self.local_costmaps[:]
        self.client.send_goal(goal_at(1.5, 1.0, 0.0))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20)), 'no result in 20 s')
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        x, y, _ = self.pose()
        self.assertLess(math.hypot(x - 1.5, y - 1.0), XY_TOL + 0.05)
        self.assertTrue(self.local_costmaps, 'no /move_base/local_costmap/costmap during the goal')
        lc = self.local_costmaps[-1]
        self.assertAlmostEqual(lc.info.width * lc.info.resolution, 2.0, delta=0.11)  # window_size
        self.assertTrue(set(lc.data) <= set(range(-1, 101)))

    def test_4_cancel_and_preempt(self):
        self.client.send_goal(goal_at(3.5, 0.5, 0.0))
        rospy.sleep(1.5)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        rospy.sleep(0.5)
        a = self.pose()
        rospy.sleep(0.5)
        b = self.pose()
        self.assertLess(math.hypot(a[0] - b[0], a[1] - b[1]), 0.01, 'the base still moves after cancel')
        # A second client's goal preempts the first one's.
        other = actionlib.SimpleActionClient('move_base', MoveBaseAction)
        self.assertTrue(other.wait_for_server(rospy.Duration(5)))
        self.client.send_goal(goal_at(3.5, 1.0, 0.0))
        rospy.sleep(1.0)
        other.send_goal(goal_at(2.5, 0.6, 0.0))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.assertTrue(other.wait_for_result(rospy.Duration(20)), 'no result for the new goal in 20 s')
        self.assertEqual(other.get_state(), GoalStatus.SUCCEEDED, other.get_goal_status_text())
        x, y, _ = self.pose()
        self.assertLess(math.hypot(x - 2.5, y - 0.6), XY_TOL + 0.05)

    def test_5_simple_goal(self):
        yaw = math.atan2(GATE[1] - 2.2, GATE[0] - 1.5)  # facing the gap to the north-east room
        msg = stamped(1.5, 2.2, yaw)
        msg.header.stamp = rospy.Time.now()
        self.simple_pub.publish(msg)
        deadline = time.time() + 25
        while time.time() < deadline:
            x, y, a = self.pose()
            if math.hypot(x - 1.5, y - 2.2) < XY_TOL + 0.02 and abs(math.remainder(a - yaw, 2 * math.pi)) < 0.15:
                break
            rospy.sleep(0.1)
        x, y, _ = self.pose()
        self.assertLess(math.hypot(x - 1.5, y - 2.2), XY_TOL + 0.05, 'not at the /move_base_simple/goal')
        rospy.sleep(1.0)  # the goal ends

    def test_6_clear_costmaps_and_a_walled_off_goal(self):
        add = rospy.ServiceProxy('/sim_base/add_obstacle', AddObstacle)
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)
        static = self.global_costmaps[0]
        near = cells_near(static, GATE[0], GATE[1], GATE[2] + 0.4)
        static_99 = sum(1 for i in near if static.data[i] == 99)
        req = AddObstacleRequest()
        req.id = 'gate'
        req.radius = GATE[2]
        req.pose.x, req.pose.y = GATE[0], GATE[1]
        res = add(req)
        self.assertTrue(res.success, res.message)
        try:
            # The laser's hits on the disc come into the global costmap as inscribed cells.
            deadline = time.time() + 5
            seen = 0
            while time.time() < deadline:
                g = self.global_costmaps[-1]
                seen = sum(1 for i in near if g.data[i] == 99)
                if seen > static_99 + 10:
                    break
                rospy.sleep(0.1)
            self.assertGreater(seen, static_99 + 10, 'the obstacle is not in the global costmap')
            g = self.global_costmaps[-1]
            self.assertEqual({i for i, v in enumerate(g.data) if v == 100},
                             {i for i, v in enumerate(self.map.data) if v >= 65}, 'hits made lethal cells')
            self.assertEqual(len(self.make_plan(PoseStamped(), stamped(ROOM_GOAL[0], ROOM_GOAL[1], 0.0), 0.0).plan.poses),
                             0, 'a plan through the obstacle')
            # clear_costmaps: the costmap published by the call has none of the hits.
            n = len(self.global_costmaps)
            t0 = rospy.Time.now()
            self.clear()
            t1 = rospy.Time.now()
            rospy.sleep(0.3)
            after = [m for m in self.global_costmaps[n:] if t0 <= m.header.stamp <= t1]
            self.assertTrue(after, 'no costmap published by clear_costmaps')
            self.assertEqual(min(sum(1 for i in near if m.data[i] == 99) for m in after), static_99)

            # The room behind the disc: move_base's recoveries in its order, then ABORTED.
            del self.recoveries[:]
            start = time.time()
            self.client.send_goal(goal_at(ROOM_GOAL[0], ROOM_GOAL[1], 0.0))
            self.assertTrue(self.client.wait_for_result(rospy.Duration(40)), 'no result in 40 s')
            took = time.time() - start
            text = self.client.get_goal_status_text()
            rospy.loginfo('walled-off goal: %s after %.1f s: %s', GoalStatus.to_string(self.client.get_state())
                          if hasattr(GoalStatus, 'to_string') else self.client.get_state(), took, text)
            self.assertEqual(self.client.get_state(), GoalStatus.ABORTED, text)
            self.assertIn('Failed to find a valid plan. Even after executing recovery behaviors.', text)
            self.assertIn(', '.join(MOVE_BASE_ORDER), text)
            self.assertEqual([r.recovery_behavior_name for r in self.recoveries], MOVE_BASE_ORDER)
            self.assertEqual([r.current_recovery_number for r in self.recoveries], [0, 1, 2, 3])
            self.assertTrue(all(r.total_number_of_recoveries == 4 for r in self.recoveries))
            # 5 patiences of 1 s, two turns at 1 rad/s, two 0.5 s pauses after clearing: about 19 s.
            self.assertLess(took, 35.0)
            self.assertGreater(took, 5.0)
            x, y, _ = self.pose()
            self.assertLess(math.hypot(x - 1.5, y - 2.2), 0.2, 'the robot drove away during the recoveries')
        finally:
            remove('gate')
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')

    def test_7_goal_reached_after_a_recovery_once_the_obstacle_left(self):
        add = rospy.ServiceProxy('/sim_base/add_obstacle', AddObstacle)
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)
        req = AddObstacleRequest()
        req.id = 'gate'
        req.radius = GATE[2]
        req.pose.x, req.pose.y = GATE[0], GATE[1]
        self.assertTrue(add(req).success)
        try:
            rospy.sleep(1.0)  # scans of it
            del self.recoveries[:]
            self.client.send_goal(goal_at(ROOM_GOAL[0], ROOM_GOAL[1], 0.0))
            deadline = time.time() + 10
            while time.time() < deadline and not self.recoveries:
                rospy.sleep(0.05)
            self.assertTrue(self.recoveries, 'no recovery for the blocked goal')
            self.assertEqual(self.recoveries[0].recovery_behavior_name, 'conservative_reset')
        finally:
            remove('gate')  # the obstacle leaves: the laser clears its hits
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30)), 'no result in 30 s')
        text = self.client.get_goal_status_text()
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, text)
        self.assertIn('goal reached after recovery behaviours: conservative_reset', text)
        x, y, _ = self.pose()
        self.assertLess(math.hypot(x - ROOM_GOAL[0], y - ROOM_GOAL[1]), XY_TOL + 0.05)
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'move_base_dropin_test', MoveBaseDropInTest)
