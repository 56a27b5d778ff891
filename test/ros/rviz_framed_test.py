#!/usr/bin/python3
"""rostest: scripts/ros/rviz_framed.py frames the rviz view on the map that map_server serves.

The oracle is the served nav_msgs/OccupancyGrid (the C++ map loader): rviz_framed.py's extent,
read from the YAML and the image header, must equal the grid's origin and size, the view must be
centred on it, and the whole map must fit the 3D panel at the chosen scale. A bad map path, a
YAML without a key and an image that is neither PGM nor PNG are refused naming the file.
"""
import importlib.util
import os
import subprocess
import sys
import tempfile
import unittest

import rospy
import rostest
from nav_msgs.msg import OccupancyGrid

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "ros", "rviz_framed.py")


def load_script():
    spec = importlib.util.spec_from_file_location("rviz_framed", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


class RvizFramedTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rviz_framed_test")
        cls.rf = load_script()
        cls.config = rospy.get_param("~config")

    def check(self, yaml_path, topic):
        grid = rospy.wait_for_message(topic, OccupancyGrid, timeout=20)
        info = grid.info
        ox, oy, w, h = self.rf.map_extent(yaml_path)
        self.assertAlmostEqual(ox, info.origin.position.x, places=6)
        self.assertAlmostEqual(oy, info.origin.position.y, places=6)
        # MapMetaData.resolution is a float32: 0.05 arrives as 0.0500000007 (9e-7 m over Willow).
        self.assertAlmostEqual(w, info.width * info.resolution, delta=1e-4)
        self.assertAlmostEqual(h, info.height * info.resolution, delta=1e-4)
        cfg = self.rf.framed_config(self.config, "map", (ox, oy, w, h))
        view = cfg["Visualization Manager"]["Views"]["Current"]
        self.assertEqual(view["Target Frame"], "map")
        self.assertAlmostEqual(view["X"], ox + w / 2, places=6)
        self.assertAlmostEqual(view["Y"], oy + h / 2, places=6)
        win = cfg["Window Geometry"]
        # The whole map within the window (the 3D panel is the larger part of it).
        self.assertLessEqual(view["Scale"] * w, float(win["Width"]))
        self.assertLessEqual(view["Scale"] * h, float(win["Height"]))
        self.assertGreater(view["Scale"] * max(w, h), 0.5 * float(win["Height"]), "the map is drawn too small")
        follow = self.rf.framed_config(self.config, "follow", (ox, oy, w, h))["Visualization Manager"]["Views"]["Current"]
        self.assertEqual(follow["Target Frame"], "base_link")
        return view["Scale"]

    def test_1_willow_and_arena(self):
        s_willow = self.check(rospy.get_param("~willow"), "/map")
        s_arena = self.check(rospy.get_param("~arena"), "/arena/map")
        self.assertGreater(s_arena, 10 * s_willow)  # 4 x 3 m against 58 x 47 m

    def test_2_bad_inputs_are_refused_naming_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            cases = {}
            no_key = os.path.join(d, "no_key.yaml")
            with open(no_key, "w") as f:
                f.write("image: x.pgm\nresolution: 0.05\n")
            cases[no_key] = "no key 'origin'"
            bad_img = os.path.join(d, "bad_img.yaml")
            with open(os.path.join(d, "bad.pgm"), "wb") as f:
                f.write(b"GIF89a")
            with open(bad_img, "w") as f:
                f.write("image: bad.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
            cases[bad_img] = "not a PGM or PNG image"
            cases[os.path.join(d, "missing.yaml")] = "cannot read --map"
            for path, want in cases.items():
                r = subprocess.run([sys.executable, SCRIPT, "--map", path], capture_output=True, text=True,
                                   timeout=20)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertIn(want, r.stderr)
                self.assertIn(os.path.basename(path), r.stderr)


if __name__ == "__main__":
    rostest.rosrun("harmonic_nav", "rviz_framed_test", RvizFramedTest)
