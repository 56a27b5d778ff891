#!/usr/bin/env bash
# The live part of scripts/demo (run through hn_isolated): roslaunch demo.launch, a bounded wait
# for its master, then demo_sim.py under a watchdog. Fails fast with the cause: when roslaunch
# exits, a node dies or the master is not up within HN_DEMO_START_S seconds, it stops everything,
# prints the launch log's first error lines and its path, and exits 1.
#   Usage: demo_live.sh RVIZ(true|false) PORT OUT_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
rviz="$1" port="$2" out="$3"
start_limit="${HN_DEMO_START_S:-20}"
goal_limit=60                          # [s] per goal (demo_sim.py --timeout)
run_limit=$(( 60 + 3 * (goal_limit + 10) + 30 ))  # demo_sim.py: readiness + 3 goals + table

hn_ros_env
export ROS_MASTER_URI="http://localhost:$port"
export ROS_HOME="$HN_BUILD/ros_home"
mkdir -p "$ROS_HOME" "$out"
log="$out/demo_launch.log"

hn_log "roslaunch harmonic_nav demo.launch rviz:=$rviz (master on port $port, log: $log)"
roslaunch -p "$port" harmonic_nav demo.launch rviz:="$rviz" >"$log" 2>&1 &
launch_pid=$!
sim_pid=""

stop_all() {
  [[ -n "$sim_pid" ]] && kill -TERM "$sim_pid" 2>/dev/null
  hn_stop_launch "$launch_pid" 20
}
trap stop_all EXIT

launch_failed() {
  echo "error: $1" >&2
  echo "launch log: $log" >&2
  local lines
  lines=$(grep -m 12 -iE 'error|exception|fatal|died|unable|cannot|failed|traceback|invalid' "$log" || true)
  [[ -n "$lines" ]] || lines=$(tail -n 12 "$log")
  [[ -n "$lines" ]] || lines="(the launch log is empty: roslaunch wrote nothing before it ended)"
  printf '  | %s\n' "${lines//$'\n'/$'\n'  | }" >&2
  exit 1
}

master_up() {
  "$HN_PYTHON" - "$ROS_MASTER_URI" <<'PY' >/dev/null 2>&1
import socket, sys, xmlrpc.client
socket.setdefaulttimeout(2)
sys.exit(0 if xmlrpc.client.ServerProxy(sys.argv[1]).getPid("/demo")[0] == 1 else 1)
PY
}

t0=$SECONDS
until master_up; do
  kill -0 "$launch_pid" 2>/dev/null || launch_failed "roslaunch exited before its master came up"
  (( SECONDS - t0 < start_limit )) || launch_failed "no ROS master at $ROS_MASTER_URI after ${start_limit} s"
  sleep 0.3
done

timeout -k 5 "$run_limit" "$HN_PYTHON" "$HN_ROOT/scripts/lib/demo_sim.py" --out "$out/demo_sim.png" \
  --timeout "$goal_limit" &
sim_pid=$!
while kill -0 "$sim_pid" 2>/dev/null; do
  if ! kill -0 "$launch_pid" 2>/dev/null; then
    launch_failed "roslaunch exited while the demo ran"
  fi
  died=$(grep -m 1 'process has died' "$log" || true)
  [[ -z "$died" ]] || launch_failed "a node of demo.launch died: ${died}"
  sleep 0.5
done
rc=0
wait "$sim_pid" || rc=$?
sim_pid=""
[[ $rc -eq 124 || $rc -eq 137 ]] && echo "error: demo_sim.py ran past ${run_limit} s and was stopped" >&2
exit "$rc"
