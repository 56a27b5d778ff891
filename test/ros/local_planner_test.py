#!/usr/bin/python3
"""rostest: the harmonic local planner's steering (approach, task commands), dynamic_reconfigure,
goals in other frames, gradient arrows and the laser-to-cmd latency (launch/demo.launch)."""
import math
import os
import sys
import time

import dynamic_reconfigure.client
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from move_base_msgs.msg import MoveBaseActionResult
from std_msgs.msg import String
from visualization_msgs.msg import Marker, MarkerArray
from harmonic_nav.srv import AddObstacle, AddObstacleRequest, RemoveObstacle

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_helpers import SimBaseCase, goal_at, yaw_of  # noqa: E402

XY_TOL = 0.1  # launch/local_planner.yaml


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))



def travel_heading(track, back=0.3):
    """Direction of travel over the last `back` metres of a list of (x, y)."""
    acc, i = 0.0, len(track) - 1
    while i > 0 and acc < back:
        acc += math.hypot(track[i][0] - track[i - 1][0], track[i][1] - track[i - 1][1])
        i -= 1
    return math.atan2(track[-1][1] - track[i][1], track[-1][0] - track[i][0])


class LocalPlannerTest(SimBaseCase):
    @classmethod
    def setUpClass(cls):
        cls.track = None  # (x, y) of ground truth while recording
        cls.max_speed = 0.0
        cls.diags = []
        cls.windows = []
        cls.gradients = []
        cls.results = []
        cls.task_status = []
        cls.start('local_planner_test')
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diag)
        rospy.Subscriber('/move_base/window', Marker, cls.windows.append)
        rospy.Subscriber('/move_base/gradient', MarkerArray, cls.gradients.append)
        rospy.Subscriber('/move_base/result', MoveBaseActionResult, cls.results.append)
        rospy.Subscriber('/move_base/task_status', String, cls.task_status.append)
        cls.task_pub = rospy.Publisher('/move_base/task_command', String, queue_size=1)
        cls.reconf = dynamic_reconfigure.client.Client('/move_base', timeout=20)
        rospy.sleep(1.0)  # the planners have the map

    @classmethod
    def on_truth(cls, msg):
        SimBaseCase.on_truth.__func__(cls, msg)
        if cls.track is not None:
            p = msg.pose.pose.position
            if not cls.track or math.hypot(p.x - cls.track[-1][0], p.y - cls.track[-1][1]) > 1e-4:
                cls.track.append((p.x, p.y))
            cls.max_speed = max(cls.max_speed, abs(msg.twist.twist.linear.x))

    @classmethod
    def on_diag(cls, msg):
        cls.diags.extend(st for st in msg.status if st.name.endswith('harmonic window'))

    def place(self, x, y, yaw):
        SimBaseCase.place(self, x, y, yaw, settle=0.5)

    def drive(self, goal, timeout=40):
        """Sends a goal, records the true track; returns (state, text, track, seconds)."""
        type(self).track = []
        type(self).max_speed = 0.0
        t0 = time.time()
        self.client.send_goal(goal)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)), 'no result in %d s' % timeout)
        track, type(self).track = type(self).track, None
        return self.client.get_state(), self.client.get_goal_status_text(), track, time.time() - t0

    def last_diag(self):
        return {kv.key: kv.value for kv in self.diags[-1].values} if self.diags else {}

    def test_1_approach_heading(self):
        # lse_arena's south room: from (0.5, 0.6) to (2.5, 0.75) arriving travelling south-east.
        want = -math.pi / 4
        errors = {}
        for approach in (False, True):
            self.reconf.update_configuration({'approach': approach})
            self.place(0.5, 0.6, 0.0)
            state, text, track, secs = self.drive(goal_at(2.5, 0.75, want))
            self.assertEqual(state, GoalStatus.SUCCEEDED, text)
            x, y, _ = self.pose()
            self.assertLess(math.hypot(x - 2.5, y - 0.75), XY_TOL + 0.03)
            self.assertGreater(len(track), 20)
            errors[approach] = math.degrees(wrap(travel_heading(track) - want))
            rospy.loginfo('approach %s: travelling %.1f deg off the required heading on arrival (%.1f s, %d poses)',
                          approach, errors[approach], secs, len(track))
            if approach:
                self.assertEqual(self.last_diag().get('approach'), 'true')
        self.reconf.update_configuration({'approach': False})
        print('heading error on arrival: without approach %.1f deg, with approach %.1f deg'
              % (errors[False], errors[True]))
        self.assertLess(abs(errors[True]), 15.0, errors)
        self.assertGreater(abs(errors[False]), abs(errors[True]) + 15.0, errors)
        self.assertFalse(self.collision_seen, 'sim_base reported a collision')

    def test_2_task_command(self):
        self.place(0.5, 0.6, 0.0)
        del self.task_status[:]
        del self.results[:]
        # A bad command: rejected, the token named, no goal started.
        self.task_pub.publish(String(data='goto 1.0,2.0 NNE'))
        deadline = time.time() + 5
        while time.time() < deadline and not self.task_status:
            rospy.sleep(0.05)
        self.assertTrue(self.task_status, 'no ~task_status')
        self.assertIn('rejected', self.task_status[-1].data)
        self.assertIn("token 3 'NNE'", self.task_status[-1].data)
        # goto with a speed and no heading: reached on position, speed capped at 0.25 m/s.
        type(self).track = []
        type(self).max_speed = 0.0
        self.task_pub.publish(String(data='goto 3.0,2.5 0.25m/s'))
        deadline = time.time() + 60
        done = []
        while time.time() < deadline and not done:
            done = [r for r in self.results if r.status.goal_id.id.startswith('task_command')]
            rospy.sleep(0.1)
        type(self).track = None
        self.assertTrue(done, 'no result for the task command: %s' % [s.data for s in self.task_status])
        self.assertIn('accepted', self.task_status[-1].data)
        self.assertEqual(done[-1].status.status, GoalStatus.SUCCEEDED, done[-1].status.text)
        x, y, _ = self.pose()
        self.assertLess(math.hypot(x - 3.0, y - 2.5), XY_TOL + 0.03, 'at (%.3f, %.3f)' % (x, y))
        self.assertLessEqual(self.max_speed, 0.25 + 0.01)
        self.assertGreater(self.max_speed, 0.2)
        rospy.loginfo('task command reached (%.2f, %.2f), top speed %.3f m/s', x, y, self.max_speed)
        self.assertFalse(self.collision_seen)

    def test_3_reconfigure(self):
        # A lowered max_vel_x caps the speed; a larger window shows in ~window and /diagnostics.
        self.reconf.update_configuration({'max_vel_x': 0.15, 'window_size': 3.0})
        try:
            self.place(0.5, 0.6, 0.0)
            del self.windows[:]
            del self.diags[:]
            state, text, track, secs = self.drive(goal_at(2.5, 0.6, 0.0))
            self.assertEqual(state, GoalStatus.SUCCEEDED, text)
            self.assertLessEqual(self.max_speed, 0.15 + 0.01)
            self.assertGreater(secs, 2.0 / 0.15 * 0.9)
            self.assertTrue(self.windows, 'no ~window')
            xs = [p.x for p in self.windows[-1].points]
            self.assertAlmostEqual(max(xs) - min(xs), 3.0, places=6)
            d = self.last_diag()
            self.assertEqual(d.get('window cells'), '60 x 60')
            self.assertAlmostEqual(float(d.get('max_vel_x [m/s]')), 0.15)
            rospy.loginfo('max_vel_x 0.15: top speed %.3f m/s, %.1f s; window %s', self.max_speed, secs,
                          d.get('window cells'))
        finally:
            self.reconf.update_configuration({'max_vel_x': 0.4, 'window_size': 2.0})

    def test_4_goals_in_other_frames(self):
        self.place(0.5, 0.75, 0.0)
        state, text, _, _ = self.drive(goal_at(1.2, 0.3, math.pi / 2, frame='base_link'))
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        x, y, a = self.pose()
        self.assertLess(math.hypot(x - 1.7, y - 1.05), XY_TOL + 0.03, 'at (%.3f, %.3f)' % (x, y))
        self.assertLess(abs(wrap(a - math.pi / 2)), 0.1 + 0.05)
        # odom: sim_base's odom frame starts at the initial pose; look it up instead of assuming.
        import tf2_ros
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        t = buf.lookup_transform('map', 'odom', rospy.Time(0), rospy.Duration(5)).transform
        oyaw = yaw_of(t.rotation)
        # The map point (2.8, 0.6) in odom coordinates.
        dx, dy = 2.8 - t.translation.x, 0.6 - t.translation.y
        ox, oy = math.cos(oyaw) * dx + math.sin(oyaw) * dy, -math.sin(oyaw) * dx + math.cos(oyaw) * dy
        state, text, _, _ = self.drive(goal_at(ox, oy, -oyaw, frame='odom'))
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        x, y, a = self.pose()
        self.assertLess(math.hypot(x - 2.8, y - 0.6), XY_TOL + 0.03, 'at (%.3f, %.3f)' % (x, y))
        self.assertLess(abs(wrap(a)), 0.1 + 0.05)
        self.assertFalse(self.collision_seen)

    def test_5_gradient_arrows_and_latency(self):
        self.place(0.5, 0.8, 0.0)
        del self.gradients[:]
        del self.diags[:]
        add = rospy.ServiceProxy('/sim_base/add_obstacle', AddObstacle)
        remove = rospy.ServiceProxy('/sim_base/remove_obstacle', RemoveObstacle)
        self.client.send_goal(goal_at(3.4, 0.8, 0.0))
        rospy.sleep(1.5)
        req = AddObstacleRequest()
        req.id = 'box'
        req.radius = 0.15
        req.pose.x, req.pose.y = 2.2, 0.8
        self.assertTrue(add(req).success)
        try:
            self.assertTrue(self.client.wait_for_result(rospy.Duration(40)))
            self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        finally:
            remove('box')
        # ~gradient: arrows from cells of the window, each pointing downhill: toward the goal
        # side overall (the goal is east).
        self.assertTrue(self.gradients, 'no ~gradient')
        arrows = [m for m in self.gradients[-1].markers if m.type == Marker.ARROW and m.action == Marker.ADD]
        self.assertGreater(len(arrows), 20)
        east = sum(1 for m in arrows if m.points[1].x > m.points[0].x)
        self.assertGreater(east, len(arrows) / 2)
        d = self.last_diag()
        n = int(d['laser-to-cmd samples'])
        med, mx = float(d['laser-to-cmd latency median [ms]']), float(d['laser-to-cmd latency max [ms]'])
        print('laser-to-cmd latency: median %.1f ms, max %.1f ms over %d samples' % (med, mx, n))
        rospy.loginfo('laser-to-cmd latency: median %.1f ms, max %.1f ms over %d samples', med, mx, n)
        self.assertGreater(n, 0)
        self.assertGreater(med, 0.0)
        self.assertLess(med, 250.0)
        self.assertFalse(self.collision_seen)

    def test_6_newton_law_and_a_task_bias(self):
        # steering_law newton by dynamic_reconfigure; a task command with LEFT (a bias mode,
        # reached on position).
        self.reconf.update_configuration({'steering_law': 'newton'})
        try:
            self.place(0.5, 0.5, 0.0)
            del self.diags[:]
            state, text, _, _ = self.drive(goal_at(0.4, 2.4, math.pi / 2))
            self.assertEqual(state, GoalStatus.SUCCEEDED, text)
            self.assertEqual(self.last_diag().get('steering law'), 'newton')
        finally:
            self.reconf.update_configuration({'steering_law': 'steepest'})
        del self.results[:]
        del self.diags[:]
        self.task_pub.publish(String(data='goto 2.5,2.6 left'))
        deadline = time.time() + 40
        done = []
        while time.time() < deadline and not done:
            done = [r for r in self.results if r.status.goal_id.id.startswith('task_command')]
            rospy.sleep(0.1)
        self.assertTrue(done, 'no result for the task command')
        self.assertEqual(done[-1].status.status, GoalStatus.SUCCEEDED, done[-1].status.text)
        x, y, _ = self.pose()
        self.assertLess(math.hypot(x - 2.5, y - 2.6), XY_TOL + 0.03, 'at (%.3f, %.3f)' % (x, y))
        biased = [st for st in self.diags if {kv.key: kv.value for kv in st.values}.get('bias') == 'LEFT']
        self.assertTrue(biased, 'no diagnostics with bias LEFT during the task goal')
        self.assertFalse(self.collision_seen)


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'local_planner', LocalPlannerTest, sys.argv)
