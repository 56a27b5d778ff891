#!/usr/bin/python3
"""Starts rviz with rviz/harmonic_nav.rviz, its view framed on the map it is given or following
the robot, so that the view finds the robot on a map of any size.

    rviz_framed.py --map MAP.yaml [--view map|follow] [--config FILE.rviz] [rviz arguments]

--view map (the default): a top-down view centred on the map, scaled so that the whole map fits
the window. --view follow: the view's target frame is base_link (the robot stays in the middle),
at the config's scale. The map's size comes from its map_server YAML (resolution, origin) and
its image's header (PGM or PNG). The framed copy of the config is written to a temporary file
that is removed when rviz exits. roslaunch's own arguments (__name:=, __log:=) are passed on.
"""
import argparse
import os
import struct
import subprocess
import sys
import tempfile

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_CONFIG = os.path.join(HERE, "..", "..", "rviz", "harmonic_nav.rviz")


def fail(msg):
    print("rviz_framed: " + msg, file=sys.stderr)
    sys.exit(2)


def image_size(path):
    """(width, height) in pixels of a PGM (P2/P5) or PNG image, from its header."""
    with open(path, "rb") as f:
        head = f.read(4096)
    if head.startswith(b"\x89PNG\r\n\x1a\n"):
        return struct.unpack(">II", head[16:24])
    if head[:2] in (b"P2", b"P5"):
        fields, i = [], 2
        while len(fields) < 2 and i < len(head):
            if head[i:i + 1] == b"#":  # a comment runs to the end of its line
                while i < len(head) and head[i:i + 1] not in (b"\n", b"\r"):
                    i += 1
            elif head[i:i + 1].isspace():
                i += 1
            else:
                j = i
                while j < len(head) and not head[j:j + 1].isspace():
                    j += 1
                fields.append(int(head[i:j]))
                i = j
        if len(fields) == 2:
            return fields[0], fields[1]
    raise ValueError("not a PGM or PNG image (the map_server formats rviz_framed reads)")


def map_extent(map_yaml):
    """(x_min, y_min, width_m, height_m) of a map_server map."""
    try:
        with open(map_yaml) as f:
            meta = yaml.safe_load(f)
    except OSError as e:
        fail("cannot read --map %s: %s" % (map_yaml, e.strerror))
    for key in ("image", "resolution", "origin"):
        if not isinstance(meta, dict) or key not in meta:
            fail("%s: no key '%s' (a map_server YAML has image, resolution and origin)" % (map_yaml, key))
    image = meta["image"]
    if not os.path.isabs(image):
        image = os.path.join(os.path.dirname(os.path.abspath(map_yaml)), image)
    try:
        w, h = image_size(image)
    except (OSError, ValueError) as e:
        fail("%s: image %s: %s" % (map_yaml, image, e))
    res = float(meta["resolution"])
    ox, oy = float(meta["origin"][0]), float(meta["origin"][1])
    return ox, oy, w * res, h * res


def framed_config(config, view, extent):
    with open(config) as f:
        cfg = yaml.safe_load(f)
    current = cfg["Visualization Manager"]["Views"]["Current"]
    win = cfg.get("Window Geometry", {})
    # The 3D panel is the window less the displays panel (about 0.3 of the width) and the bars.
    panel_w = 0.68 * float(win.get("Width", 1400))
    panel_h = float(win.get("Height", 900)) - 120.0
    if view == "follow":
        current["Target Frame"] = "base_link"
        current["X"] = 0.0
        current["Y"] = 0.0
    else:
        ox, oy, w, h = extent
        current["Target Frame"] = "map"
        current["X"] = ox + w / 2.0
        current["Y"] = oy + h / 2.0
        current["Scale"] = round(0.95 * min(panel_w / w, panel_h / h), 3)  # [pixels per metre]
    return cfg


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", required=True, help="the map_server YAML the demo serves")
    ap.add_argument("--view", default="map", choices=["map", "follow"])
    ap.add_argument("--config", default=DEFAULT_CONFIG)
    args, rest = ap.parse_known_args()
    extent = map_extent(args.map)
    if extent[2] <= 0 or extent[3] <= 0:
        fail("%s: the map has no cells" % args.map)
    cfg = framed_config(args.config, args.view, extent)
    fd, path = tempfile.mkstemp(prefix="harmonic_nav_", suffix=".rviz")
    try:
        with os.fdopen(fd, "w") as f:
            yaml.safe_dump(cfg, f, default_flow_style=False, sort_keys=False)
        return subprocess.call(["rviz", "-d", path] + rest)
    except FileNotFoundError:
        fail("rviz is not installed (scripts/lib/deps.txt lists it; scripts/demo installs it)")
    finally:
        os.unlink(path)


if __name__ == "__main__":
    sys.exit(main())
