#!/usr/bin/python3
"""rostest: the ROS robot team (team_world + one team_robot node per robot) returns every target
without a collision. Private parameters: robots, targets (expected counts), kill_robot (kill that
robot's team_robot node once the simulated time passes kill_at seconds; -1: none), max_time_s
(the simulated time the team must complete within),
expect_dropped (some ShareInfo must have been dropped), check_markers (the rviz markers show
sectors, targets, robots, mode text, the goal and a bond), wait (wall seconds for the final
status)."""
import json
import threading
import unittest

import rosnode
import rospy
import rostest
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray


class TeamTest(unittest.TestCase):
    def test_team_returns_every_target_without_collisions(self):
        rospy.init_node('team_test')
        robots = rospy.get_param('~robots', 3)
        targets = rospy.get_param('~targets', 3)
        kill_robot = rospy.get_param('~kill_robot', -1)
        kill_at = rospy.get_param('~kill_at', 20.0)
        expect_dropped = rospy.get_param('~expect_dropped', False)
        wait = rospy.get_param('~wait', 100.0)
        max_time = rospy.get_param('~max_time_s', 400.0)
        check_markers = rospy.get_param('~check_markers', False)
        done = threading.Event()
        last = {}
        killed = []

        def on_status(msg):
            last.clear()
            last.update(json.loads(msg.data))
            if kill_robot >= 0 and not killed and last.get('time_s', 0.0) >= kill_at:
                name = '/robot_%d/team_robot' % kill_robot
                killed.append(name)
                threading.Thread(target=rosnode.kill_nodes, args=([name],)).start()
            if last.get('done'):
                done.set()

        seen = {'ns': set(), 'bond_points': 0, 'modes': set()}

        def on_markers(msg):
            for m in msg.markers:
                seen['ns'].add(m.ns)
                if m.ns == 'bonds':
                    seen['bond_points'] = max(seen['bond_points'], len(m.points))
                if m.ns == 'modes':
                    seen['modes'].add(m.text.split(' ', 1)[-1])

        rospy.Subscriber('/team_world/markers', MarkerArray, on_markers)
        rospy.Subscriber('/team_world/status', String, on_status)
        self.assertTrue(done.wait(wait), 'no final status within %g s (last: %s)' % (wait, last))
        self.assertEqual(last['robots'], robots, last)
        self.assertEqual(last['targets_total'], targets, last)
        self.assertEqual(last['targets_returned'], targets, last)
        self.assertEqual(last['collisions'], 0, last)
        self.assertTrue(last['completed'], last)
        self.assertEqual(last['status'], 'completed', last)
        self.assertLessEqual(last['time_s'], max_time, last)
        if kill_robot >= 0:
            self.assertTrue(killed, last)
            self.assertEqual(last['robots_failed'], 1, last)
        else:
            self.assertEqual(last['robots_failed'], 0, last)
        if expect_dropped:
            self.assertGreater(last['shares_dropped'], 0, last)
        if check_markers:
            for ns in ('sectors', 'targets', 'robots', 'modes', 'goal', 'bonds'):
                self.assertIn(ns, seen['ns'], seen)
            self.assertEqual(seen['bond_points'], 2, 'a bond was drawn: %s' % seen)
            self.assertIn('TransportBObject', seen['modes'], seen)
        rospy.loginfo('team_test: %s', json.dumps(last))


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'team_test', TeamTest)
