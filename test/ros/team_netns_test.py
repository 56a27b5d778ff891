#!/usr/bin/python3
"""rostest: the robot team as on two machines. The test makes a network namespace with a veth
pair and addresses of its own (10.213.N.1 outside, 10.213.N.2 inside), starts a master and
team_world with robots 0 and 1 outside (ROS_HOSTNAME 10.213.N.1) and robot 2's team_robot
inside (its own ROS_IP 10.213.N.2), and the team returns every target without a collision.
Only the namespace's addresses and loopback are used; everything is removed at the end.
Skipped, with a message, where the test is not root, `ip netns` is not available, or it runs
in a network namespace with interfaces besides loopback (it runs in hn_isolated's)."""
import json
import os
import shutil
import signal
import subprocess
import time
import unittest
import uuid
import xmlrpc.client

import rospkg
import rostest

WAIT = 100.0  # [s] for the final status


def run(*cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def can_netns():
    if os.geteuid() != 0 or shutil.which('ip') is None:
        return 'not root or no ip(8)'
    # The veth pair's outer end is made in the current network namespace: only in one with
    # nothing but loopback (hn_isolated's, as scripts/test runs the rostests), never on a
    # network of the host's.
    links = subprocess.run(['ip', '-o', 'link', 'show'], capture_output=True, text=True).stdout
    names = [l.split(':')[1].strip().split('@')[0] for l in links.splitlines() if ':' in l]
    if [n for n in names if n != 'lo']:
        return 'the network namespace has interfaces besides lo (%s): run it through hn_isolated' \
            % ', '.join(n for n in names if n != 'lo')
    name = 'hn_probe_%d' % os.getpid()
    try:
        run('ip', 'netns', 'add', name)
        run('ip', 'netns', 'del', name)
    except (subprocess.CalledProcessError, OSError) as e:
        return 'ip netns does not work here: %s' % getattr(e, 'stderr', e)
    return ''


class TeamNetnsTest(unittest.TestCase):
    def setUp(self):
        why = can_netns()
        if why:
            self.skipTest('team_netns: skipped (%s)' % why)
        n = 1 + os.getpid() % 250
        self.ns = 'hn_team_%d' % os.getpid()
        self.out_if, self.in_if = 'hnta%d' % n, 'hntb%d' % n
        self.out_ip, self.in_ip = '10.213.%d.1' % n, '10.213.%d.2' % n
        self.procs = []
        run('ip', 'netns', 'add', self.ns)
        run('ip', 'link', 'add', self.out_if, 'type', 'veth', 'peer', 'name', self.in_if)
        run('ip', 'link', 'set', self.in_if, 'netns', self.ns)
        run('ip', 'addr', 'add', self.out_ip + '/24', 'dev', self.out_if)
        run('ip', 'link', 'set', self.out_if, 'up')
        inside = ['ip', 'netns', 'exec', self.ns]
        run(*inside, 'ip', 'link', 'set', 'lo', 'up')
        run(*inside, 'ip', 'addr', 'add', self.in_ip + '/24', 'dev', self.in_if)
        run(*inside, 'ip', 'link', 'set', self.in_if, 'up')

    def tearDown(self):
        for p in reversed(getattr(self, 'procs', [])):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
        for p in reversed(getattr(self, 'procs', [])):
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        if hasattr(self, 'ns'):
            subprocess.run(['ip', 'netns', 'del', self.ns], check=False)
            subprocess.run(['ip', 'link', 'del', self.out_if], check=False,
                           stderr=subprocess.DEVNULL)

    def start(self, cmd, env, log):
        p = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                             start_new_session=True)
        self.procs.append(p)
        return p

    def test_team_completes_with_a_robot_in_another_namespace(self):
        port = 20000 + os.getpid() % 20000
        master = 'http://%s:%d' % (self.out_ip, port)
        home = os.environ.get('ROS_HOME', os.path.expanduser('~/.ros'))
        log = open(os.path.join(home, 'team_netns_%d.log' % os.getpid()), 'w')
        out_env = dict(os.environ, ROS_MASTER_URI=master, ROS_HOSTNAME=self.out_ip)
        out_env.pop('ROS_IP', None)
        in_env = dict(os.environ, ROS_MASTER_URI=master, ROS_IP=self.in_ip)
        in_env.pop('ROS_HOSTNAME', None)
        pkg = rospkg.RosPack().get_path('harmonic_nav')
        mapfile = os.path.join(pkg, 'maps', 'turtlebot3_world', 'map.yaml')
        self.start(['rosmaster', '--core', '-p', str(port)], out_env, log)
        proxy = xmlrpc.client.ServerProxy(master)
        for _ in range(100):
            try:
                proxy.getSystemState('/team_netns_test')
                break
            except OSError:
                time.sleep(0.1)
        # One run id for both roslaunch processes (else each declares its own and one fails).
        proxy.setParam('/team_netns_test', '/run_id', str(uuid.uuid1()))
        common = ['robots:=3', 'map:=' + mapfile, 'seed:=1']
        self.start(['ip', 'netns', 'exec', self.ns, 'roslaunch', 'harmonic_nav',
                    'team_robots.launch', 'index:=2'] + common, in_env, log)
        self.start(['roslaunch', 'harmonic_nav', 'team.launch', 'last_robot:=1', 'small:=2',
                    'big:=1', 'real_time_factor:=0', 'rviz:=false'] + common, out_env, log)
        status = {}
        inside_uri = ''
        deadline = time.time() + WAIT
        echo = ['rostopic', 'echo', '-n', '1', '-p', '/team_world/status/data']
        while time.time() < deadline:
            code, _, uri = proxy.lookupNode('/team_netns_test', '/robot_2/team_robot')
            if code == 1:
                inside_uri = uri
            try:
                text = subprocess.run(echo, env=out_env, capture_output=True, text=True,
                                      timeout=10).stdout
            except subprocess.TimeoutExpired:
                continue
            lines = [l for l in text.splitlines() if '{' in l]
            if lines:
                status = json.loads(lines[-1][lines[-1].index('{'):])
                if status.get('done'):
                    break
            time.sleep(1.0)
        self.assertIn(self.in_ip, inside_uri, 'robot_2 does not run at the inside address')
        self.assertTrue(status.get('done'), 'no final status within %g s: %s' % (WAIT, status))
        self.assertEqual(status['targets_returned'], 3, status)
        self.assertEqual(status['collisions'], 0, status)
        self.assertEqual(status['robots_failed'], 0, status)
        self.assertTrue(status['completed'], status)


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'team_netns_test', TeamNetnsTest)
