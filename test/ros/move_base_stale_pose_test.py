#!/usr/bin/python3
"""rostest: move_base stops the base on a stale robot pose and aborts the goal after pose_timeout."""
import os
import sys
import threading

import rosnode
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Twist

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import SimBaseCase, goal_at  # noqa: E402

TRANSFORM_TOLERANCE, POSE_TIMEOUT = 0.5, 2.0  # as in move_base_stale_pose.test



class StalePoseTest(SimBaseCase):
    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.cmds = []  # (wall time, nonzero)
        cls.start('move_base_stale_pose_test', server_timeout=20)
        rospy.Subscriber('/cmd_vel', Twist, cls.on_cmd)
        rospy.sleep(0.5)

    @classmethod
    def on_cmd(cls, msg):
        nonzero = any(abs(v) > 1e-9 for v in (msg.linear.x, msg.linear.y, msg.angular.z))
        with cls.lock:
            cls.cmds.append((rospy.get_time(), nonzero))

    def test_1_killed_base_stops_and_aborts(self):
        # A goal 2 m away at 0.2 m/s: still driving when the base dies 2 s in.
        self.client.send_goal(goal_at(2.5, 1.5, 0.0))
        rospy.sleep(2.0)
        with self.lock:
            self.assertTrue(any(nz for _, nz in self.cmds), 'the robot never drove')
        self.assertEqual(self.client.get_state(), GoalStatus.ACTIVE)
        _, failed = rosnode.kill_nodes(['/sim_base'])
        self.assertEqual(failed, [], 'could not kill /sim_base')
        t_kill = rospy.get_time()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(POSE_TIMEOUT + 4.0)), 'the goal did not end')
        t_end = rospy.get_time()
        text = self.client.get_goal_status_text()
        rospy.loginfo('after the kill: %s in %.2f s: %s', GoalStatus.to_string(self.client.get_state())
                      if hasattr(GoalStatus, 'to_string') else self.client.get_state(), t_end - t_kill, text)
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED, text)
        self.assertIn('robot pose unavailable', text)
        self.assertIn('map -> base_link', text)
        self.assertIn(' s old', text)
        # Bounded: the last pose goes stale transform_tolerance after the kill, the goal ends
        # pose_timeout after the last good pose (+ cycles and the kill's own latency).
        self.assertLess(t_end - t_kill, POSE_TIMEOUT + 1.0)
        self.assertGreater(t_end - t_kill, POSE_TIMEOUT - TRANSFORM_TOLERANCE - 0.2)
        rospy.sleep(2.0)  # and nothing moves it afterwards
        with self.lock:
            after = [(t - t_kill, nz) for t, nz in self.cmds if t > t_kill]
        zeros = [t for t, nz in after if not nz]
        self.assertTrue(zeros, 'no zero cmd_vel after the kill')
        first_stop = zeros[0]
        rospy.loginfo('first zero cmd_vel %.2f s after the kill; %d commands after it, %d non-zero',
                      first_stop, len([1 for t, _ in after if t >= first_stop]),
                      len([1 for t, nz in after if t >= first_stop and nz]))
        self.assertLess(first_stop, TRANSFORM_TOLERANCE + 0.3)
        self.assertEqual([t for t, nz in after if t >= first_stop and nz], [],
                         'non-zero cmd_vel after the base was stopped')

    def test_2_goal_without_a_pose_is_aborted(self):
        t0 = rospy.get_time()
        with self.lock:
            n = len(self.cmds)
        self.client.send_goal(goal_at(1.0, 1.0, 0.0))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(POSE_TIMEOUT + 4.0)))
        text = self.client.get_goal_status_text()
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED, text)
        self.assertIn('map -> base_link', text)
        self.assertLess(rospy.get_time() - t0, POSE_TIMEOUT + 1.0)
        with self.lock:
            self.assertEqual([1 for _, nz in self.cmds[n:] if nz], [])


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'move_base_stale_pose', StalePoseTest, sys.argv)
