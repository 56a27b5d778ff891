#!/usr/bin/python3
"""Not a test: the probe of docs/ros.md "Measured". With demo.launch running, e.g.
     ROS_MASTER_URI=http://localhost:11611 scripts/run roslaunch -p 11611 harmonic_nav demo.launch rviz:=false obstacles:=3 &
     ROS_MASTER_URI=http://localhost:11611 scripts/run python3 scripts/tools/local_planner_latency.py
sends four goals across lse_arena through move_base, prints each result, then the local
planner's laser-to-cmd latency figures from its "harmonic window" diagnostics."""
import math, sys, time
import actionlib, rospy
from diagnostic_msgs.msg import DiagnosticArray
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
rospy.init_node('demo_latency')
last = {}
def on_diag(m):
    for st in m.status:
        if st.name.endswith('harmonic window'):
            last.update({kv.key: kv.value for kv in st.values})
rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag)
c = actionlib.SimpleActionClient('move_base', MoveBaseAction)
c.wait_for_server(rospy.Duration(30))
rospy.sleep(2.0)
for x, y, yaw in [(0.5, 2.5, 0.0), (3.4, 2.5, math.pi / 2), (3.4, 0.6, 0.0), (0.5, 0.5, math.pi)]:
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = 'map'
    g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
    g.target_pose.pose.orientation.z, g.target_pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    t0 = time.time()
    c.send_goal(g)
    c.wait_for_result(rospy.Duration(60))
    print('goal (%.1f, %.1f): state %d "%s" %.1f s' % (x, y, c.get_state(), c.get_goal_status_text(), time.time() - t0))
    rospy.sleep(1.0)
for k in ('laser-to-cmd latency median [ms]', 'laser-to-cmd latency max [ms]', 'laser-to-cmd samples', 'laser-hit cells'):
    print('%s: %s' % (k, last.get(k)))
