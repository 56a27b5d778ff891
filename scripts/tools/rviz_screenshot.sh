#!/usr/bin/env bash
# A screenshot of rviz during launch/demo.launch, on a virtual display (Xvfb), as a new user sees
# the shipped rviz config:
#
#   scripts/tools/rviz_screenshot.sh OUT.png [SECONDS] [demo.launch arguments]
#   e.g. scripts/tools/rviz_screenshot.sh /tmp/willow.png 20 map:=$PWD/maps/willow_full/willow-full-0.05.yaml x:=12 y:=10.5
#
# SECONDS (default 15): how long after roslaunch starts the picture is taken. HN_SHOT_GOAL=X,Y
# sends that goal on /move_base_simple/goal 5 s after the start. HN_SHOT_LAUNCH=team.launch
# shoots another launch file of the package (default demo.launch). Runs in a network namespace of
# its own where the machine allows it, with a ROS master of its own (port HN_SHOT_PORT, 11611),
# and stops everything it started on exit. Needs the catkin build (scripts/test or scripts/demo).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib/common.sh"

if [[ $# -lt 1 || "$1" == -h || "$1" == --help ]]; then
  sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
  [[ $# -lt 1 ]] && exit 2 || exit 0
fi
out="$(realpath -m "$1")"; shift
secs=15
if [[ $# -gt 0 && "$1" =~ ^[0-9]+$ ]]; then secs="$1"; shift; fi
(( secs >= 3 && secs <= 300 )) || hn_die "SECONDS must be from 3 to 300 (got $secs)"
for t in xvfb-run import rviz; do
  command -v "$t" >/dev/null || hn_die "$t is not installed: scripts/lib/deps.txt lists it (scripts/demo installs what is missing)"
done
mkdir -p "$(dirname "$out")"

if [[ "${HN_SHOT_INNER:-}" != 1 ]]; then
  export HN_SHOT_INNER=1
  exec_cmd=(xvfb-run -a -s "-screen 0 1460x960x24" "$BASH" "${BASH_SOURCE[0]}" "$out" "$secs" "$@")
  hn_isolated "${exec_cmd[@]}"
  exit $?
fi

hn_ros_env
port="${HN_SHOT_PORT:-11611}"
export ROS_MASTER_URI="http://localhost:$port"
export ROS_HOME="$HN_BUILD/ros_home"
mkdir -p "$ROS_HOME"
log="${out%.png}.launch.log"
roslaunch -p "$port" harmonic_nav "${HN_SHOT_LAUNCH:-demo.launch}" "$@" >"$log" 2>&1 &
launch_pid=$!
stop_all() { hn_stop_launch "$launch_pid" 15; }
trap stop_all EXIT

for (( t = 0; t < secs; ++t )); do
  kill -0 "$launch_pid" 2>/dev/null || { echo "error: roslaunch ended early; its log: $log" >&2; tail -n 15 "$log" >&2; exit 1; }
  if [[ -n "${HN_SHOT_GOAL:-}" && $t == 5 ]]; then
    IFS=, read -r gx gy <<<"$HN_SHOT_GOAL"
    timeout 10 rostopic pub -1 /move_base_simple/goal geometry_msgs/PoseStamped \
      "{header: {frame_id: map}, pose: {position: {x: $gx, y: $gy}, orientation: {w: 1.0}}}" >/dev/null 2>&1 ||
      echo "warning: the goal could not be sent" >&2
  fi
  sleep 1
done
import -window root "$out"
hn_log "wrote $out (launch log: $log)"
