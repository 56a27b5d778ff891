#!/usr/bin/python3
"""rostest: sim_base is killed and respawned; the planners go on and reach new goals."""
import math
import os
import sys
import time
import xmlrpc.client

import rosgraph
import rosnode
import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import SimBaseCase, goal_at  # noqa: E402

START = (0.5, 0.5)   # launch/demo.launch: where a (re)started sim_base puts the robot


class SimRestartTest(SimBaseCase):
    @classmethod
    def setUpClass(cls):
        cls.closest_to_start = float('inf')
        cls.start('sim_restart_test')
        rospy.sleep(1.0)

    @classmethod
    def on_truth(cls, msg):
        SimBaseCase.on_truth.__func__(cls, msg)
        p = msg.pose.pose.position
        cls.closest_to_start = min(cls.closest_to_start, math.hypot(p.x - START[0], p.y - START[1]))

    def restart_sim(self):
        """Kills sim_base, waits for roslaunch to respawn it and for its first messages."""
        pid_before = self.sim_pid()
        self.assertIsNotNone(pid_before)
        type(self).closest_to_start = float('inf')
        self.assertEqual(rosnode.kill_nodes(['/sim_base'])[0], ['/sim_base'])
        t0 = time.time()
        pid = None
        while time.time() - t0 < 20:
            pid = self.sim_pid()
            if pid is not None and pid != pid_before:
                break
            rospy.sleep(0.1)
        self.assertNotEqual(pid, pid_before, 'sim_base was not respawned')
        # Back at its start: the first ground truth of the new process.
        while time.time() - t0 < 25 and type(self).closest_to_start > 1e-6:
            rospy.sleep(0.05)
        self.assertLess(type(self).closest_to_start, 1e-6, 'the respawned base did not start at START')
        rospy.loginfo('sim_base restarted (pid %s -> %s) in %.1f s', pid_before, pid, time.time() - t0)
        rospy.sleep(1.0)  # its map, tf and scans reach the planners

    def sim_pid(self):
        try:
            api = rosgraph.Master(rospy.get_name()).lookupNode('/sim_base')
            code, _, pid = xmlrpc.client.ServerProxy(api).getPid(rospy.get_name())
            return pid if code == 1 else None
        except Exception:  # noqa: BLE001 -- down between kill and respawn
            return None

    def test_1_restart_while_standing_then_a_new_goal(self):
        self.reach(1.5, 0.6, 0.0)
        self.restart_sim()
        # The odometry restarted at identity and the robot stands at START again; the planners
        # take the jump and plan from there.
        self.reach(3.4, 0.6, 0.0)

    def test_2_restart_while_driving_then_a_new_goal(self):
        self.client.send_goal(goal_at(3.4, 2.5, math.pi / 2))
        rospy.sleep(3.0)
        x, y, _ = self.pose()
        self.assertGreater(math.hypot(x - START[0], y - START[1]), 0.3, 'not on its way')
        self.restart_sim()
        # The goal that ran while the base vanished ends one way or the other, bounded.
        finished = self.client.wait_for_result(rospy.Duration(30))
        rospy.loginfo('the goal during the restart: finished %s, state %d (%s)', finished,
                      self.client.get_state(), self.client.get_goal_status_text())
        if not finished:
            self.client.cancel_goal()
            self.client.wait_for_result(rospy.Duration(5))
        self.reach(1.5, 2.4, 0.0)


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'sim_restart', SimRestartTest, sys.argv)
