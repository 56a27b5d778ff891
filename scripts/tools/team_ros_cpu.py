#!/usr/bin/env python3
"""The ROS robot team's CPU per robot and control-loop rate (docs/team.md, "ROS figures").

For each team size Q it launches team.launch (rviz off, real time: real_time_factor 1, so the
nominal control rate is 1 / dt = 10 Hz) with a master of its own, waits WARMUP seconds, then
measures over WINDOW wall seconds: each node's CPU (utime + stime of its pid, asked over its
XML-RPC getPid) and the control steps the world made (from /team_world/status). Prints one
table row per Q: the median, min and max team_robot CPU in % of a core, team_world's, and the
steps per wall second.

  scripts/run python3 scripts/tools/team_ros_cpu.py [--robots 2,4,8] [--window 20] [--warmup 5]
      [--map maps/turtlebot3_world/map.yaml]
Run it through hn_isolated (scripts/run does) so that its masters are private.
"""
import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import time
import xmlrpc.client

CLK = os.sysconf('SC_CLK_TCK')


def cpu_seconds(pid):
    with open('/proc/%d/stat' % pid) as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLK


def node_pid(master, name):
    code, _, uri = master.lookupNode('/team_ros_cpu', name)
    if code != 1:
        return None
    return xmlrpc.client.ServerProxy(uri).getPid('/team_ros_cpu')[2]


def status(env):
    out = subprocess.run(['rostopic', 'echo', '-n', '1', '-p', '/team_world/status/data'],
                         env=env, capture_output=True, text=True, timeout=20).stdout
    lines = [l for l in out.splitlines() if '{' in l]
    return json.loads(lines[-1][lines[-1].index('{'):]) if lines else {}


def measure(q, args, port):
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    launch = subprocess.Popen(
        ['roslaunch', '-p', str(port), 'harmonic_nav', 'team.launch', 'robots:=%d' % q,
         'map:=' + os.path.abspath(args.map), 'small:=2', 'big:=1', 'seed:=1', 'rviz:=false',
         'real_time_factor:=1', 'time_limit:=%d' % (args.warmup + args.window + 60)],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        master = xmlrpc.client.ServerProxy(env['ROS_MASTER_URI'])
        names = ['/team_world'] + ['/robot_%d/team_robot' % i for i in range(q)]
        pids = {}
        deadline = time.time() + 60
        while len(pids) < len(names) and time.time() < deadline:
            for n in names:
                try:
                    pid = node_pid(master, n)
                except OSError:
                    pid = None
                if pid:
                    pids[n] = pid
            time.sleep(0.5)
        if len(pids) < len(names):
            raise RuntimeError('Q=%d: nodes not up: %s' % (q, sorted(set(names) - set(pids))))
        time.sleep(args.warmup)
        s0, w0 = status(env), time.time()
        c0 = {n: cpu_seconds(p) for n, p in pids.items()}
        time.sleep(args.window)
        c1 = {n: cpu_seconds(p) for n, p in pids.items()}
        s1, w1 = status(env), time.time()
        wall = w1 - w0
        robots = [100.0 * (c1[n] - c0[n]) / wall for n in names[1:]]
        world = 100.0 * (c1['/team_world'] - c0['/team_world']) / wall
        rate = (s1.get('steps', 0) - s0.get('steps', 0)) / wall
        return robots, world, rate, s1
    finally:
        os.killpg(launch.pid, signal.SIGINT)
        try:
            launch.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGKILL)
            launch.wait()


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--robots', default='2,4,8')
    p.add_argument('--window', type=float, default=20.0)
    p.add_argument('--warmup', type=float, default=5.0)
    p.add_argument('--map', default='maps/turtlebot3_world/map.yaml')
    args = p.parse_args()
    try:
        sizes = [int(x) for x in args.robots.split(',')]
    except ValueError:
        print('team_ros_cpu: --robots must be a comma list of integers (got %r)' % args.robots,
              file=sys.stderr)
        return 2
    if any(q < 1 or q > 16 for q in sizes) or args.window <= 0 or args.warmup < 0:
        print('team_ros_cpu: --robots in 1..16, --window > 0, --warmup >= 0', file=sys.stderr)
        return 2
    print('| Q | team_robot CPU [% of a core], median (min-max) | team_world CPU [%] '
          '| control steps per wall s (nominal 10) |')
    print('|---|---|---|---|')
    for k, q in enumerate(sizes):
        robots, world, rate, _ = measure(q, args, 23000 + os.getpid() % 1000 * 10 + k)
        print('| %d | %.1f (%.1f-%.1f) | %.1f | %.2f |' % (
            q, statistics.median(robots), min(robots), max(robots), world, rate), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
