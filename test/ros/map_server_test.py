#!/usr/bin/python3
"""rostest: harmonic_nav's map_server against an independent reading of the map files."""
import os
import sys
import unittest

import numpy as np
import rospy
import rostest
from nav_msgs.msg import MapMetaData, OccupancyGrid
from nav_msgs.srv import GetMap, LoadMap, LoadMapResponse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pgm  # noqa: E402


class MapServerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('map_server_test')
        cls.arena_pgm = rospy.get_param('~arena_pgm')
        cls.box_yaml = rospy.get_param('~box_yaml')
        cls.maps = []
        rospy.Subscriber('/map', OccupancyGrid, cls.maps.append)

    def check_arena(self, msg):
        img = pgm.read_pgm(self.arena_pgm)
        want = pgm.trinary(img)
        self.assertEqual((msg.info.width, msg.info.height), (img.shape[1], img.shape[0]))
        self.assertEqual((msg.info.width, msg.info.height), (80, 60))
        self.assertAlmostEqual(msg.info.resolution, 0.05, places=6)
        self.assertEqual((msg.info.origin.position.x, msg.info.origin.position.y), (0.0, 0.0))
        self.assertEqual(msg.info.origin.orientation.w, 1.0)
        self.assertEqual(msg.header.frame_id, 'map')
        data = np.array(msg.data, dtype=np.int8)
        # Cell counts by value, against the oracle and (hand-checked) against the image's
        # 345 black pixels and 4455 light ones (255 and one 239 pixel, p = 0.063 < 0.196).
        for value in (0, 100, -1):
            self.assertEqual(int(np.sum(data == value)), int(np.sum(want == value)), 'value %d' % value)
        self.assertEqual(int(np.sum(data == 100)), 345)
        self.assertEqual(int(np.sum(data == 0)), 4455)
        self.assertEqual(int(np.sum(data == -1)), 0)
        # And cell by cell, row 0 at the bottom.
        self.assertTrue(np.array_equal(data, want))

    def latest_map(self, width, seconds=10):
        """The newest message on /map once it has `width` (the service answers before the
        republished map arrives over the topic connection)."""
        deadline = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < deadline:
            if self.maps and self.maps[-1].info.width == width:
                return self.maps[-1]
            rospy.sleep(0.05)
        self.fail('no map of width %d on /map' % width)

    def test_1_latched_map_matches_the_image(self):
        msg = rospy.wait_for_message('/map', OccupancyGrid, timeout=20)
        self.check_arena(msg)

    def test_2_metadata_and_static_map(self):
        meta = rospy.wait_for_message('/map_metadata', MapMetaData, timeout=20)
        self.assertEqual((meta.width, meta.height), (80, 60))
        self.assertAlmostEqual(meta.resolution, 0.05, places=6)
        rospy.wait_for_service('/static_map', timeout=20)
        res = rospy.ServiceProxy('/static_map', GetMap)()
        self.check_arena(res.map)

    def test_3_change_map_swaps_and_republishes(self):
        rospy.wait_for_service('/change_map', timeout=20)
        change = rospy.ServiceProxy('/change_map', LoadMap)
        res = change(self.box_yaml)
        self.assertEqual(res.result, LoadMapResponse.RESULT_SUCCESS)
        self.assertEqual((res.map.info.width, res.map.info.height), (60, 40))
        # The latched topic now carries the new map.
        latest = self.latest_map(60)
        self.assertEqual((latest.info.width, latest.info.height), (60, 40))
        want = pgm.trinary(pgm.read_pgm(os.path.join(os.path.dirname(self.box_yaml), 'box.pgm')))
        self.assertTrue(np.array_equal(np.array(latest.data, dtype=np.int8), want))
        # A missing file is reported and the current map kept.
        res = change('/nonexistent/map.yaml')
        self.assertEqual(res.result, LoadMapResponse.RESULT_MAP_DOES_NOT_EXIST)
        self.assertEqual(rospy.ServiceProxy('/static_map', GetMap)().map.info.width, 60)
        # file:// URLs work too; swap back.
        res = change('file://' + os.path.join(os.path.dirname(self.arena_pgm), 'lse_arena.yaml'))
        self.assertEqual(res.result, LoadMapResponse.RESULT_SUCCESS)
        self.check_arena(self.latest_map(80))

    def test_4_yaml_filename_and_frame_id_parameters(self):
        msg = rospy.wait_for_message('/by_param/map', OccupancyGrid, timeout=20)
        self.assertEqual((msg.info.width, msg.info.height), (60, 40))
        self.assertEqual(msg.header.frame_id, 'world')
        data = np.array(msg.data, dtype=np.int8)
        self.assertEqual(int(np.sum(data == 100)), 2 * 60 + 2 * 38)  # the wall ring


if __name__ == '__main__':
    rostest.rosrun('harmonic_nav', 'map_server', MapServerTest, sys.argv)
