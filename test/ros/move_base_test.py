#!/usr/bin/python3
"""rostest: the move_base action interface (with the trivial straight-line follower)."""
import math
import os
import sys
import time

import dynamic_reconfigure.client
import rospy
import rostest
from actionlib_msgs.msg import GoalID, GoalStatus, GoalStatusArray
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseActionResult
from nav_msgs.msg import Odometry

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import SimBaseCase, goal_at  # noqa: E402

XY_TOL, YAW_TOL = 0.05, 0.05



class MoveBaseTest(SimBaseCase):
    @classmethod
    def setUpClass(cls):
        cls.start('move_base_test', server_timeout=20)
        cls.simple = rospy.Publisher('/move_base_simple/goal', PoseStamped, queue_size=1, latch=True)
        rospy.sleep(0.5)

    def place(self, x, y, yaw):
        SimBaseCase.place(self, x, y, yaw, settle=0.2)

    def assert_at(self, x, y, yaw):
        px, py, pa = self.pose()
        self.assertLess(math.hypot(px - x, py - y), XY_TOL + 0.02, 'at (%.3f, %.3f)' % (px, py))
        err = math.atan2(math.sin(pa - yaw), math.cos(pa - yaw))
        self.assertLess(abs(err), YAW_TOL + 0.03, 'heading %.3f' % pa)

    def test_1_reaches_a_goal_with_feedback(self):
        self.place(0.5, 0.5, 0.0)
        feedback = []
        diags = []
        sub = rospy.Subscriber('/diagnostics', DiagnosticArray, diags.append)
        self.client.send_goal(goal_at(2.3, 1.4, math.pi / 2), feedback_cb=feedback.append)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(25)))
        rospy.sleep(0.3)
        sub.unregister()
        # The control loop's timing on /diagnostics (controller_frequency 20 Hz).
        loops = [st for d in diags for st in d.status if st.name.endswith('control loop')]
        self.assertGreaterEqual(len(loops), 3)
        values = {kv.key: kv.value for kv in loops[-1].values}
        self.assertIn('succeeded', loops[-1].message)
        self.assertAlmostEqual(float(values['rate achieved [Hz]']), 20.0, delta=2.0)
        self.assertLess(float(values['period jitter (stddev) [ms]']), 20.0)
        rospy.loginfo('control loop: %s', loops[-1].message)
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        self.assert_at(2.3, 1.4, math.pi / 2)
        self.assertGreater(len(feedback), 10)
        self.assertEqual(feedback[-1].base_position.header.frame_id, 'map')
        # Feedback is the pose: the last one is near the goal.
        last = feedback[-1].base_position.pose.position
        self.assertLess(math.hypot(last.x - 2.3, last.y - 1.4), 0.1)
        self.assertEqual(self.collisions, 0)

    def test_2_cancel_stops_the_robot(self):
        self.place(0.5, 1.0, 0.0)
        self.assert_cancel_stops(goal_at(2.5, 1.0, 0.0), drive_s=1.5, min_x=0.6, max_x=2.0)

    def test_3_goal_in_another_frame_is_transformed(self):
        self.place(1.0, 0.6, math.pi / 2)
        rospy.sleep(0.3)
        # 0.8 m ahead of the robot, turned right by 90 degrees: in map (1.0, 1.4), heading 0.
        self.client.send_goal(goal_at(0.8, 0.0, -math.pi / 2, frame='base_link'))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20)))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        self.assert_at(1.0, 1.4, 0.0)
        # A frame nobody publishes is refused with a reason.
        self.client.send_goal(goal_at(0.0, 0.0, 0.0, frame='nowhere'))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertIn('transform', self.client.get_goal_status_text())

    def test_4_collision_aborts_the_goal(self):
        # The trivial follower drives straight at a goal behind the east wall.
        self.place(2.0, 1.0, 0.0)
        self.client.send_goal(goal_at(3.5, 1.0, 0.0))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(15)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertIn('collision', self.client.get_goal_status_text())
        self.assertLessEqual(self.pose()[0] + 0.15, 2.95 + 1e-9)
        self.place(1.0, 1.0, 0.0)  # clears the collision
        rospy.sleep(0.3)

    def test_5_invalid_quaternion_is_refused(self):
        g = goal_at(1.0, 1.0, 0.0)
        g.target_pose.pose.orientation.w = 0.0
        self.client.send_goal(g)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertIn('quaternion', self.client.get_goal_status_text())

    def test_6_move_base_simple_goal(self):
        self.place(1.0, 1.0, 0.0)
        p = PoseStamped()
        p.header.frame_id = 'map'
        p.pose.position.x, p.pose.position.y = 0.6, 0.5
        p.pose.orientation.z, p.pose.orientation.w = 1.0, 0.0  # heading pi
        self.simple.publish(p)
        deadline = rospy.Time.now() + rospy.Duration(20)
        while rospy.Time.now() < deadline:
            x, y, a = self.pose()
            if math.hypot(x - 0.6, y - 0.5) < XY_TOL + 0.02 and abs(abs(a) - math.pi) < YAW_TOL + 0.03 \
                    and self.truth.twist.twist.angular.z == 0.0:
                break
            rospy.sleep(0.1)
        self.assert_at(0.6, 0.5, math.pi)

    def test_6b_simple_goal_shows_in_the_action_and_cancels_by_its_id(self):
        # A /move_base_simple/goal starts in-process as an action goal of its own id
        # (simple_goal_N): it shows in /move_base/status and /move_base/cancel stops it by that id.
        self.place(0.5, 0.5, 0.0)
        statuses, results = [], []
        s1 = rospy.Subscriber('/move_base/status', GoalStatusArray, statuses.append)
        s2 = rospy.Subscriber('/move_base/result', MoveBaseActionResult, results.append)
        cancel = rospy.Publisher('/move_base/cancel', GoalID, queue_size=1, latch=True)
        p = PoseStamped()
        p.header.frame_id = 'map'
        p.pose.position.x, p.pose.position.y = 3.0, 2.4
        p.pose.orientation.w = 1.0
        self.simple.publish(p)
        active = None
        deadline = time.time() + 10
        while time.time() < deadline and active is None:
            for arr in list(statuses):
                for st in arr.status_list:
                    if st.goal_id.id.startswith('simple_goal_') and st.status == GoalStatus.ACTIVE:
                        active = st.goal_id.id
            time.sleep(0.05)
        self.assertIsNotNone(active, 'no ACTIVE simple_goal_N in /move_base/status')
        cancel.publish(GoalID(id=active))
        deadline = time.time() + 10
        while time.time() < deadline and not [r for r in results if r.status.goal_id.id == active]:
            time.sleep(0.05)
        s1.unregister()
        s2.unregister()
        done = [r for r in results if r.status.goal_id.id == active]
        self.assertTrue(done, 'no result for %s after its cancel' % active)
        self.assertEqual(done[-1].status.status, GoalStatus.PREEMPTED, done[-1].status.text)

    def test_7_dynamic_reconfigure_changes_the_speed(self):
        client = dynamic_reconfigure.client.Client('move_base', timeout=10)
        config = client.get_configuration(timeout=10)
        # The server starts from the parameters the node read (move_base.test), not from the
        # cfg file's defaults (0.3 m/s, 0.1 m).
        self.assertAlmostEqual(config['max_vel_x'], 0.4, places=9)
        self.assertAlmostEqual(config['xy_goal_tolerance'], 0.05, places=9)
        self.assertAlmostEqual(config['max_vel_theta'], 1.0, places=9)  # StraightLineOptions' default
        client.update_configuration({'max_vel_x': 0.1})
        self.place(0.5, 1.0, 0.0)
        speeds = []
        sub = rospy.Subscriber('/sim_base/ground_truth', Odometry, lambda m: speeds.append(m.twist.twist.linear.x))
        self.client.send_goal(goal_at(1.3, 1.0, 0.0))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20)))
        sub.unregister()
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED)
        self.assertGreater(max(speeds), 0.09)
        self.assertLessEqual(max(speeds), 0.1 + 1e-9)
        client.update_configuration({'max_vel_x': 0.4})


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'move_base', MoveBaseTest, sys.argv)
