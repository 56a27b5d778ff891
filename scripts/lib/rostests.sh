#!/usr/bin/env bash
# Runs every test/ros/*.test with rostest (each with a master of its own), results under
# RESULTS_DIR/rostest. scripts/test runs it through hn_isolated: in a network namespace of its
# own whose host name resolves nowhere, so the rostests pass only where nothing depends on the
# machine's name.   Usage: rostests.sh RESULTS_DIR
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
RESULTS="$1"
ROSTEST_LIMIT="${HN_ROSTEST_LIMIT:-600}"  # [s] per .test file, on top of the tests' own limits

hn_ros_env
export ROS_HOME="$HN_BUILD/ros_home"
mkdir -p "$ROS_HOME" "$RESULTS"
host=$(hostname)
if getent hosts "$host" >/dev/null 2>&1; then
  echo "   host name '$host' resolves (ROS_HOSTNAME=${ROS_HOSTNAME:-} ROS_IP=${ROS_IP:-})"
else
  echo "   host name '$host' resolves nowhere; ROS_HOSTNAME=${ROS_HOSTNAME:-} ROS_IP=${ROS_IP:-}"
fi

junit_fail() {  # file suite message
  local msg="${3//&/&amp;}"
  msg="${msg//</&lt;}"
  printf '<?xml version="1.0" encoding="UTF-8"?>\n<testsuite name="%s" tests="1" failures="1">\n  <testcase classname="%s" name="run"><failure message="failed">%s</failure></testcase>\n</testsuite>\n' \
    "$2" "$2" "$msg" >"$1"
}

status=0
for t in "$HN_ROOT"/test/ros/*.test; do
  [[ -e "$t" ]] || continue
  name=$(basename "$t" .test)
  hn_log "rostest $name"
  log="$RESULTS/rostest_$name.log"
  rc=0
  timeout -k 10 "$ROSTEST_LIMIT" rostest --results-filename "rostest_$name.xml" \
    --results-base-dir "$RESULTS/rostest" harmonic_nav "$name.test" >"$log" 2>&1 || rc=$?
  if [[ $rc -ne 0 ]]; then
    status=1
    tail -n 40 "$log" >&2
    why="rostest exited $rc (log: $log)"
    [[ $rc -eq 124 || $rc -eq 137 ]] && why="rostest ran past ${ROSTEST_LIMIT} s and was stopped (log: $log)"
    echo "   $name: $why" >&2
    # A rostest that died before writing results must still count as a failure.
    compgen -G "$RESULTS/rostest/*/rostest_$name.xml" >/dev/null ||
      junit_fail "$RESULTS/rostest_$name.xml" "rostest/$name" "$why"
  fi
done
exit $status
