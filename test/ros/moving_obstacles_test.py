#!/usr/bin/python3
"""rostest: seeded random moving obstacles on lse_arena, a fixed round trip per seed, no collision."""
import math
import os
import sys
import time

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import SimBaseCase, goal_at  # noqa: E402

# The first seed is the launch file's (obstacle_seed:=2, the obstacles sim_base placed at its
# start: the case whose obstacle used to park beside the robot for ever, docs/ros.md); before
# each later one sim_base scatters them anew around the robot's pose.
SEEDS = [2, 1, 3, 4]
# A fixed series of goals, one per seed, back and forth along the south of lse_arena (the open
# part below the middle wall; about 3 m each).
GOALS = [(3.4, 0.6, 0.0), (0.5, 0.5, math.pi), (3.4, 0.6, 0.0), (0.5, 0.5, math.pi)]
ROBOT_RADIUS, OBSTACLE_RADIUS = 0.15, 0.1  # launch/sim_base.yaml, launch/sim.launch
# A goal may have to wait while an obstacle crosses it. Before the local planner's laser clearing
# (beams free the hit cells they pass through) it waited for the hits to expire: seed 2's goal
# took 39-41 s in some runs and the 4 goals 54-78 s; with clearing 9.4-9.8 s and 43-48 s
# (docs/ros.md). The limit keeps the margin for a loaded CI machine.
GOAL_TIMEOUT = 50.0


class MovingObstaclesTest(SimBaseCase):
    @classmethod
    def setUpClass(cls):
        cls.obstacles = []       # (x, y) centres of the last marker message
        cls.closest = float('inf')  # robot-to-obstacle surface distance [m]
        cls.start('moving_obstacles_test')
        rospy.Subscriber('/sim_base/obstacles', MarkerArray, cls.on_obstacles)
        rospy.wait_for_service('/sim_base/reset_random_obstacles', timeout=20)
        rospy.sleep(1.0)  # the planners have the map

    @classmethod
    def on_truth(cls, msg):
        SimBaseCase.on_truth.__func__(cls, msg)
        p = msg.pose.pose.position
        for ox, oy in cls.obstacles:
            cls.closest = min(cls.closest, math.hypot(p.x - ox, p.y - oy) - ROBOT_RADIUS - OBSTACLE_RADIUS)

    @classmethod
    def on_obstacles(cls, msg):
        cls.obstacles = [(m.pose.position.x, m.pose.position.y) for m in msg.markers
                         if m.action == m.ADD and m.ns == 'obstacles']

    def test_goals_among_moving_obstacles(self):
        reset = rospy.ServiceProxy('/sim_base/reset_random_obstacles', Trigger)
        t_all = time.time()
        rows = []
        for k, seed in enumerate(SEEDS):
            if k > 0:
                rospy.set_param('/sim_base/random_obstacles/seed', seed)
                res = reset()
                self.assertTrue(res.success, res.message)
                rospy.sleep(0.3)  # the new markers
            x, y, yaw = GOALS[k]
            type(self).closest = float('inf')
            g = goal_at(x, y, yaw)
            t0 = time.time()
            self.client.send_goal(g)
            finished = False
            while not finished and time.time() - t0 < GOAL_TIMEOUT:
                finished = self.client.wait_for_result(rospy.Duration(2.0))
                p = self.truth.pose.pose.position
                rospy.loginfo('  %.0f s: robot (%.2f, %.2f), obstacles %s', time.time() - t0, p.x, p.y,
                              ' '.join('(%.2f, %.2f)' % o for o in self.obstacles))
            if not finished:
                self.client.cancel_goal()
                self.client.wait_for_result(rospy.Duration(5))
            state, text = self.client.get_state(), self.client.get_goal_status_text()
            rows.append((seed, x, y, state, time.time() - t0, type(self).closest, text))
            rospy.loginfo('seed %d goal (%.1f, %.1f): state %d in %.1f s, closest obstacle %.3f m %s', *rows[-1])
            self.assertTrue(finished, 'seed %d: no result for (%.1f, %.1f) in %.0f s' % (seed, x, y, GOAL_TIMEOUT))
            self.assertEqual(state, GoalStatus.SUCCEEDED, 'seed %d goal (%.1f, %.1f): %s' % (seed, x, y, text))
            self.assertFalse(self.collision_seen, 'seed %d goal (%.1f, %.1f): sim_base reported a collision'
                             % (seed, x, y))
            self.assertGreater(type(self).closest, 0.0, 'seed %d: the robot overlapped an obstacle' % seed)
        rospy.loginfo('%d goals among moving obstacles in %.1f s', len(rows), time.time() - t_all)


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'moving_obstacles', MovingObstaclesTest, sys.argv)
