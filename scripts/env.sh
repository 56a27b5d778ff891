# The built package's environment in your own shell, after scripts/test or scripts/demo has built
# it once:
#   source scripts/env.sh
#   rosrun harmonic_nav local_planner          # roslaunch, rostest, rviz, the CLI ... work directly
# It sources the catkin devel space, puts the package on ROS_PACKAGE_PATH, gives rostest and
# rospy Debian's python3, and sets ROS_HOSTNAME=localhost unless ROS_HOSTNAME or ROS_IP is set
# (for a robot on several machines set one of them, and ROS_MASTER_URI, before sourcing).
# It builds nothing: scripts/run PROGRAM builds what is out of date first.
if [ -z "${BASH_VERSION:-}" ]; then
  echo "scripts/env.sh: source it from bash" >&2
  return 1 2>/dev/null || exit 1
fi
_hn_env_main() {
  local here
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
  # shellcheck source=lib/common.sh
  source "$here/lib/common.sh" || return 1
  if [[ ! -f "$HN_DEVEL/setup.bash" ]]; then
    echo "scripts/env.sh: no ROS build in $HN_BUILD/ros yet: run scripts/test or scripts/demo once" >&2
    return 1
  fi
  # hn_ros_env exits on failure through hn_die; run its checks first so a sourcing shell survives.
  hn_ros_env
}
_hn_env_main
unset -f _hn_env_main
