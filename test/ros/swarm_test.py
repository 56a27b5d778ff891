#!/usr/bin/python3
"""rostest: the ROS swarm (swarm_sim + 8 swarm_robot nodes) reaches the goal without collisions."""
import json
import threading
import unittest

import rospy
import rostest
from std_msgs.msg import String


class SwarmTest(unittest.TestCase):
    def test_every_robot_reaches_the_goal_without_collisions(self):
        rospy.init_node('swarm_test')
        done = threading.Event()
        last = {}

        def on_status(msg):
            last.clear()
            last.update(json.loads(msg.data))
            if last.get('done'):
                done.set()

        rospy.Subscriber('/swarm_sim/status', String, on_status)
        self.assertTrue(done.wait(220.0), 'no final status within 220 s (last: %s)' % last)
        self.assertEqual(last['robots'], 8, last)
        self.assertEqual(last['collisions'], 0, last)
        self.assertEqual(last['reached'], 8, last)
        self.assertEqual(last['status'], 'reached', last)


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'swarm_test', SwarmTest)
