#!/usr/bin/python3
"""The simulated demo's client: sends a fixed series of goals to move_base (the harmonic local
planner of launch/demo.launch), waits for each result, and prints a table and a last line
"N passed, N failed" (a goal passes when it is reached with no collision). Writes a picture of
the run (map, obstacles, the robot's true trajectory, goals) to the PNG named by --out.
Before that last line it prints the measurements of the run: per node the CPU time over the
goals (/proc/<pid>/stat utime + stime, as % of one core), the local planner's control loop per
goal (rate, period jitter, longest period, from its `<node>: control loop` diagnostics) and the
laser-to-cmd latency (from `<node>: harmonic window`; "n/a" where the node does not report it).

Run by scripts/demo inside the built ROS environment, with demo.launch already started.
"""
import argparse
import math
import os
import struct
import sys
import time
import zlib

import xmlrpc.client

import actionlib
import rosgraph
import rosnode
import rospy
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseWithCovarianceStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Odometry
from std_msgs.msg import Bool

from harmonic_nav.srv import AddObstacle, AddObstacleRequest, RemoveObstacle

# Goals on maps/lse_arena (4 m x 3 m): (name, x, y, yaw, obstacle placed on the way or None).
GOALS = [
    ("behind the west wall", 0.5, 2.5, 0.0, None),
    ("far corner, facing north", 3.4, 2.5, math.pi / 2, None),
    ("back south-east, obstacle appears", 3.4, 0.6, 0.0, (1.4, 1.6, 0.15)),
]
STATE = {GoalStatus.SUCCEEDED: "reached", GoalStatus.ABORTED: "aborted", GoalStatus.PREEMPTED: "preempted"}


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


LATENCY_KEYS = ("laser-to-cmd latency median [ms]", "laser-to-cmd latency max [ms]", "laser-to-cmd samples")


def node_pid(name):
    """The pid of a ROS node (its getPid over XML-RPC), or None."""
    try:
        api = rosgraph.Master(rospy.get_name()).lookupNode(name)
        code, _, pid = xmlrpc.client.ServerProxy(api).getPid(rospy.get_name())
        return pid if code == 1 else None
    except Exception:  # noqa: BLE001 -- node gone or not a ROS node
        return None


def cpu_seconds(pid):
    """utime + stime of a process [s] (/proc/<pid>/stat, fields 14 and 15), or None."""
    try:
        with open("/proc/%d/stat" % pid) as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None


class CpuMeter:
    """CPU time of every ROS node of this master (but this client) between start() and stop()."""

    def start(self):
        self.t0 = time.time()
        self.nodes = {}
        for name in sorted(rosnode.get_node_names()):
            if name == rospy.get_name() or name.startswith("/rosout"):
                continue
            pid = node_pid(name)
            c = cpu_seconds(pid) if pid else None
            if c is not None:
                self.nodes[name] = (pid, c)

    def stop(self):
        wall = time.time() - self.t0
        rows = []
        for name, (pid, c0) in self.nodes.items():
            c1 = cpu_seconds(pid)
            if c1 is not None:
                rows.append((name, pid, c1 - c0, wall, 100.0 * (c1 - c0) / wall))
        return rows


class Demo:
    def __init__(self):
        self.truth = None
        self.loop_status = None    # the last "<node>: control loop" status
        self.window_status = None  # the last "<node>: harmonic window" status
        self.track = []
        self.collisions = 0
        self.map = None
        rospy.Subscriber("/sim_base/ground_truth", Odometry, self.on_truth)
        rospy.Subscriber("/collision", Bool, self.on_collision)
        rospy.Subscriber("/map", OccupancyGrid, self.on_map)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics)
        self.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)

    def on_truth(self, msg):
        self.truth = msg
        p = msg.pose.pose.position
        if not self.track or math.hypot(p.x - self.track[-1][0], p.y - self.track[-1][1]) > 0.01:
            self.track.append((p.x, p.y))

    def on_diagnostics(self, msg):
        for st in msg.status:
            if st.name == "/move_base: control loop":
                self.loop_status = st
            elif st.name == "/move_base: harmonic window":
                self.window_status = st

    def on_collision(self, msg):
        self.collisions += int(msg.data)

    def on_map(self, msg):
        self.map = msg
        info = msg.info
        self.occupied = [
            (info.origin.position.x + (i % info.width + 0.5) * info.resolution,
             info.origin.position.y + (i // info.width + 0.5) * info.resolution)
            for i, v in enumerate(msg.data) if v >= 65]

    def clearance(self, x, y):
        return min(math.hypot(x - ox, y - oy) for ox, oy in self.occupied) if self.occupied else float("inf")

    def wait_ready(self, timeout):
        t0 = time.time()
        if not self.client.wait_for_server(rospy.Duration(timeout)):
            raise RuntimeError("no move_base action server after %.0f s" % timeout)
        while (self.truth is None or self.map is None) and time.time() - t0 < timeout:
            rospy.sleep(0.1)
        if self.truth is None or self.map is None:
            raise RuntimeError("no /sim_base/ground_truth or /map after %.0f s" % timeout)

    def run_goal(self, name, x, y, yaw, obstacle, timeout):
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
        goal.target_pose.pose.orientation.z = math.sin(yaw / 2)
        goal.target_pose.pose.orientation.w = math.cos(yaw / 2)
        collisions0, start = self.collisions, len(self.track)
        t0 = time.time()
        min_clear = float("inf")
        self.client.send_goal(goal)
        placed = False
        while not self.client.wait_for_result(rospy.Duration(0.1)):
            p = self.truth.pose.pose.position
            min_clear = min(min_clear, self.clearance(p.x, p.y))
            if obstacle and not placed and time.time() - t0 > 1.5:
                # Discovery: a disc appears on the robot's way while it drives.
                add = rospy.ServiceProxy("/sim_base/add_obstacle", AddObstacle)
                req = AddObstacleRequest()
                req.id = "demo_box"
                req.radius = obstacle[2]
                req.pose.x, req.pose.y = obstacle[0], obstacle[1]
                placed = add(req).success
            if time.time() - t0 > timeout:
                self.client.cancel_goal()
                self.client.wait_for_result(rospy.Duration(5))
                break
        elapsed = time.time() - t0
        rospy.sleep(0.3)  # the control loop's last diagnostics of this goal
        loop = {kv.key: kv.value for kv in self.loop_status.values} if self.loop_status else {}
        state = self.client.get_state()
        q = self.truth.pose.pose
        seg = self.track[start:]
        length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(seg, seg[1:]))
        return {
            "goal": name, "x": x, "y": y, "yaw": yaw,
            "result": STATE.get(state, "state %d" % state) if elapsed <= timeout else "timed out",
            "text": self.client.get_goal_status_text(),
            "time": elapsed, "length": length, "clearance": min_clear,
            "xy_error": math.hypot(q.position.x - x, q.position.y - y),
            "heading_error": math.degrees(wrap(yaw_of(q.orientation) - yaw)),
            "collisions": self.collisions - collisions0,
            "obstacle": obstacle if placed else None,
            "loop": loop,
        }


def write_png(path, width, height, rgb):
    raw = b"".join(b"\x00" + bytes(rgb[y * width * 3:(y + 1) * width * 3]) for y in range(height))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def picture(demo, rows, path, scale=8):
    info = demo.map.info
    w, h = info.width * scale, info.height * scale
    rgb = bytearray(w * h * 3)
    for i, v in enumerate(demo.map.data):
        g = 205 if v < 0 else int(254 - 2.54 * min(v, 100))
        cx, cy = i % info.width, info.height - 1 - i // info.width
        for dy in range(scale):
            o = ((cy * scale + dy) * w + cx * scale) * 3
            rgb[o:o + 3 * scale] = bytes((g, g, g)) * scale

    def dot(x, y, r, c):
        px = (x - info.origin.position.x) / info.resolution * scale
        py = h - (y - info.origin.position.y) / info.resolution * scale
        for dy in range(-r, r + 1):
            for dx in range(-r, r + 1):
                X, Y = int(px) + dx, int(py) + dy
                if dx * dx + dy * dy <= r * r and 0 <= X < w and 0 <= Y < h:
                    rgb[(Y * w + X) * 3:(Y * w + X) * 3 + 3] = bytes(c)

    for row in rows:
        if row["obstacle"]:
            ox, oy, orad = row["obstacle"]
            dot(ox, oy, int(orad / info.resolution * scale), (230, 140, 40))
    for x, y in demo.track:
        dot(x, y, 2, (20, 60, 230))
    for row in rows:
        dot(row["x"], row["y"], 6, (220, 30, 30))
        for k in range(1, 18):  # the required heading
            dot(row["x"] + 0.01 * k * math.cos(row["yaw"]), row["y"] + 0.01 * k * math.sin(row["yaw"]), 1, (0, 0, 0))
    write_png(path, w, h, rgb)


def num(text, digits):
    """A diagnostics value with `digits` decimals, or "n/a" when absent or not a number."""
    try:
        return "%.*f" % (digits, float(text))
    except (TypeError, ValueError):
        return "n/a"


def load_average():
    try:
        return " ".join(open("/proc/loadavg").read().split()[:3])
    except OSError:
        return "n/a"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/demo_sim.png")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds allowed per goal")
    args = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node("harmonic_nav_demo", anonymous=True)
    demo = Demo()
    demo.wait_ready(60.0)
    cpu = CpuMeter()
    cpu.start()
    rows = [demo.run_goal(*g, timeout=args.timeout) for g in GOALS]
    cpu_rows = cpu.stop()
    window = {kv.key: kv.value for kv in demo.window_status.values} if demo.window_status else {}
    rospy.ServiceProxy("/sim_base/remove_obstacle", RemoveObstacle)("")
    print()
    print("| goal | result | time [s] | path [m] | min clearance [m] | xy error [m] | heading error [deg] | collisions |")
    print("|---|---|---|---|---|---|---|---|")
    passed = 0
    for r in rows:
        ok = r["result"] == "reached" and r["collisions"] == 0
        passed += ok
        print("| %s (%.1f, %.1f, %.0f deg) | %s | %.1f | %.2f | %.3f | %.3f | %+.1f | %d |" % (
            r["goal"], r["x"], r["y"], math.degrees(r["yaw"]), r["result"] + ("" if ok else " (%s)" % r["text"]),
            r["time"], r["length"], r["clearance"], r["xy_error"], r["heading_error"], r["collisions"]))
    print("\nCPU over the goals (/proc/<pid>/stat utime + stime; load average %s):" % load_average())
    print("| node | pid | CPU [s] | wall [s] | % of a core |")
    print("|---|---|---|---|---|")
    for name, pid, c, wall, pct in cpu_rows:
        print("| %s | %d | %.2f | %.1f | %.1f |" % (name, pid, c, wall, pct))
    print("\nLocal planner control loop (move_base diagnostics, per goal):")
    print("| goal | cycles | rate [Hz] | period jitter (stddev) [ms] | period min/max [ms] | work mean/max [ms] |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        lp = r["loop"]
        print("| %s | %s | %s | %s | %s / %s | %s / %s |" % (
            r["goal"], lp.get("cycles", "n/a"), num(lp.get("rate achieved [Hz]"), 3),
            num(lp.get("period jitter (stddev) [ms]"), 2), num(lp.get("period min [ms]"), 1),
            num(lp.get("period max [ms]"), 1), num(lp.get("work mean [ms]"), 2), num(lp.get("work max [ms]"), 2)))
    print("\nLaser-to-cmd latency (move_base: harmonic window): median %s ms, max %s ms, %s samples" % (
        num(window.get(LATENCY_KEYS[0]), 1), num(window.get(LATENCY_KEYS[1]), 1), window.get(LATENCY_KEYS[2], "n/a")))
    picture(demo, rows, args.out)
    print("\npicture  %s" % args.out)
    print("%d passed, %d failed" % (passed, len(rows) - passed))
    return 0 if passed == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
