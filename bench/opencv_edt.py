#!/usr/bin/python3
"""Reference timing for bench_edt: OpenCV's exact Euclidean distance transform, one thread.

usage: /usr/bin/python3 bench/opencv_edt.py IMAGE.pgm RUNS [OUT.f32]

IMAGE is a binary 8-bit image, 0 on obstacle cells and 255 elsewhere (cv2.distanceTransform
measures the distance to the nearest zero pixel). Runs cv2.distanceTransform(img, cv2.DIST_L2,
cv2.DIST_MASK_PRECISE) RUNS times with cv2.setNumThreads(1) and prints one JSON line with the
median and minimum wall time and the median thread CPU time in milliseconds (after one
warm-up call). With OUT, the last result (float32, pixels in
cells, rows top first) is written there as raw bytes for a cross-check.
"""
import json
import statistics
import sys
import time

import cv2


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    img = cv2.imread(argv[1], cv2.IMREAD_GRAYSCALE)
    if img is None:
        sys.stderr.write("opencv_edt.py: cannot read %s\n" % argv[1])
        return 1
    runs = max(1, int(argv[2]))
    cv2.setNumThreads(1)
    times, cpu = [], []
    dist = cv2.distanceTransform(img, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)  # warm-up
    for _ in range(runs):
        t0, c0 = time.perf_counter(), time.thread_time()
        dist = cv2.distanceTransform(img, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
        c1, t1 = time.thread_time(), time.perf_counter()
        times.append((t1 - t0) * 1e3)
        cpu.append((c1 - c0) * 1e3)
    if len(argv) > 3:
        dist.astype("float32").tofile(argv[3])
    print(json.dumps({"median_ms": statistics.median(times), "min_ms": min(times),
                      "cpu_median_ms": statistics.median(cpu), "runs": runs,
                      "width": int(img.shape[1]), "height": int(img.shape[0]),
                      "opencv": cv2.__version__}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
