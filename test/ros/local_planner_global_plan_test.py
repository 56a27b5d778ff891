#!/usr/bin/python3
"""rostest: local_planner with use_global_plan follows global_planner/plan to the goal."""
import math
import os
import sys
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseWithCovarianceStamped
from move_base_msgs.msg import MoveBaseAction
from nav_msgs.msg import Odometry, Path
from std_msgs.msg import Bool

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import goal_at, place_robot, yaw_of  # noqa: E402


class GlobalPlanTest(unittest.TestCase):
    def test_follows_the_global_planner_plan(self):
        rospy.init_node('local_planner_global_plan_test')
        truth, sources, plans, collision = [None], [], [], [False]
        rospy.Subscriber('/sim_base/ground_truth', Odometry, lambda m: truth.__setitem__(0, m))
        rospy.Subscriber('/collision', Bool, lambda m: collision.__setitem__(0, collision[0] or m.data))
        rospy.Subscriber('/global_planner/plan', Path, plans.append)

        def on_diag(msg):
            for st in msg.status:
                if st.name.endswith('harmonic window'):
                    sources.append({kv.key: kv.value for kv in st.values}.get('global path source'))
        rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag)
        pose_pub = rospy.Publisher('/initialpose', PoseWithCovarianceStamped, queue_size=1, latch=True)
        client = actionlib.SimpleActionClient('move_base', MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30)))
        rospy.wait_for_message('/sim_base/ground_truth', Odometry, timeout=20)
        rospy.sleep(1.0)

        def pose():
            p = truth[0].pose.pose
            return p.position.x, p.position.y, yaw_of(p.orientation)
        self.assertTrue(place_robot(pose_pub, pose, 0.5, 0.5, 0.0, settle=0.5))
        g = goal_at(0.4, 2.4, math.pi / 2)
        client.send_goal(g)
        self.assertTrue(client.wait_for_result(rospy.Duration(45)))
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        x, y, _ = pose()
        self.assertLess(math.hypot(x - 0.4, y - 2.4), 0.13)
        self.assertTrue(plans and plans[-1].poses, 'no global_planner/plan')
        self.assertIn('global_planner/plan', sources, sources)
        self.assertFalse(collision[0])
        rospy.loginfo('path sources seen: %s', sorted(set(s for s in sources if s)))


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'local_planner_global_plan', GlobalPlanTest, sys.argv)
