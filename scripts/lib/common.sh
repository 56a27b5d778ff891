# Shared by scripts/test, scripts/demo and scripts/run. Source it; it defines functions only.
#
# Layout of the build folder (git ignores build/):
#   build/core     plain CMake build of the core, CLI, unit tests and benchmarks (no ROS)
#   build/install  the core installed there with its CMake package config
#   build/ros      the catkin package (core + ROS layer + nodes); its devel space is devel/ (below)
#   build/fuzz     clang + libFuzzer build of the parser fuzz targets
#   build/results  test results (JUnit XML) of the last scripts/test run

HN_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
HN_BUILD="${HN_BUILD:-$HN_ROOT/build}"
# catkin, rostest and rospy need Debian's interpreter, whatever python3 comes first on PATH.
HN_PYTHON=/usr/bin/python3
HN_JOBS="${HN_JOBS:-$(nproc 2>/dev/null || echo 2)}"
# The catkin devel space (setup.bash, the nodes in lib/harmonic_nav). Not below build/: rosrun
# skips every executable under PACKAGE/build/, so it could not run the nodes from there. With
# HN_BUILD=build/NAME the devel space is devel_NAME.
case "$HN_BUILD/" in
  "$HN_ROOT/build/"*)
    _rel="${HN_BUILD#"$HN_ROOT"/build}"; _rel="${_rel#/}"; _rel="${_rel%/}"
    HN_DEVEL="${HN_DEVEL:-$HN_ROOT/devel${_rel:+_${_rel//\//_}}}"
    unset _rel ;;
  *) HN_DEVEL="${HN_DEVEL:-$HN_BUILD/ros/devel}" ;;
esac

hn_log() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }
hn_die() { printf 'error: %s\n' "$*" >&2; exit 1; }

# Install the Debian packages of scripts/lib/deps.txt that are missing (as root, or with sudo):
# its parts [core] [tests] [ros], or the parts named in HN_DEPS (HN_SKIP_ROS=1: core and tests).
hn_ensure_deps() {
  local parts="${HN_DEPS:-core tests ros}"
  [[ -n "${HN_SKIP_ROS:-}" && -z "${HN_DEPS:-}" ]] && parts="core tests"
  local wanted missing=() pkg status
  mapfile -t wanted < <(awk -v parts=" $parts " '
    /^[[:space:]]*(#|$)/ { next }
    /^\[[a-z]+\]$/ { part = substr($0, 2, length($0) - 2); next }
    index(parts, " " part " ") { print $1 }' "$HN_ROOT/scripts/lib/deps.txt")
  for pkg in "${wanted[@]}"; do
    status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
    [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
  done
  [[ ${#missing[@]} -eq 0 ]] && return 0
  hn_log "installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  local sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || hn_die "need root or sudo to install: ${missing[*]}"
    sudo=(sudo)
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q ||
    hn_die "apt-get update failed"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    "${missing[@]}" || hn_die "apt-get install failed for: ${missing[*]}"
}

# Configure a CMake build folder once (again only when the cache is missing).
hn_configure() {
  local dir="$1"; shift
  if [[ ! -f "$dir/CMakeCache.txt" ]]; then
    hn_log "configuring $dir"
    cmake -S "$HN_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >"$dir.configure.log" 2>&1 || {
      cat "$dir.configure.log" >&2
      rm -f "$dir/CMakeCache.txt"
      hn_die "cmake configure of $dir failed (log: $dir.configure.log)"
    }
  fi
}

# Build a configured folder. With HN_QUIET=1 the compiler output goes to DIR.build.log and is
# shown only when the build fails.
hn_build() {
  local dir="$1"; shift
  if [[ -n "${HN_QUIET:-}" ]]; then
    cmake --build "$dir" -j "$HN_JOBS" "$@" >"$dir.build.log" 2>&1 ||
      { cat "$dir.build.log" >&2; hn_die "build of $dir failed (log: $dir.build.log)"; }
  else
    hn_log "building $(basename "$dir")"
    cmake --build "$dir" -j "$HN_JOBS" "$@" || hn_die "build of $dir failed"
  fi
}

# The core without ROS: library, CLI, tools, unit tests, benchmarks; installed to build/install.
hn_build_core() {
  mkdir -p "$HN_BUILD"
  hn_configure "$HN_BUILD/core" -DHARMONIC_NAV_WITH_ROS=OFF \
    -DCMAKE_INSTALL_PREFIX="$HN_BUILD/install"
  hn_build "$HN_BUILD/core"
  cmake --install "$HN_BUILD/core" >"$HN_BUILD/core.install.log" 2>&1 ||
    { cat "$HN_BUILD/core.install.log" >&2; hn_die "install of the core failed"; }
}

# The catkin package (core + ROS layer + nodes) with its devel space.
hn_build_ros() {
  mkdir -p "$HN_BUILD"
  # A build folder configured for another devel space (older layouts) is configured again.
  if [[ -f "$HN_BUILD/ros/CMakeCache.txt" ]] &&
     ! grep -qxF "CATKIN_DEVEL_PREFIX:PATH=$HN_DEVEL" "$HN_BUILD/ros/CMakeCache.txt"; then
    rm -f "$HN_BUILD/ros/CMakeCache.txt"
  fi
  hn_configure "$HN_BUILD/ros" -DHARMONIC_NAV_WITH_ROS=ON -DHARMONIC_NAV_BUILD_TESTS=OFF \
    -DHARMONIC_NAV_BUILD_BENCHMARKS=OFF -DPYTHON_EXECUTABLE="$HN_PYTHON" \
    -DCATKIN_DEVEL_PREFIX="$HN_DEVEL" -DCATKIN_ENABLE_TESTING=ON
  hn_build "$HN_BUILD/ros"
}

# The core unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (gcc, -O1; any report
# fails the test, UBSan included: -fno-sanitize-recover).
hn_build_asan() {
  mkdir -p "$HN_BUILD"
  local f="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  hn_configure "$HN_BUILD/asan" -DHARMONIC_NAV_WITH_ROS=OFF -DHARMONIC_NAV_BUILD_BENCHMARKS=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" \
    "-DCMAKE_CXX_FLAGS=$f" "-DCMAKE_C_FLAGS=$f" "-DCMAKE_EXE_LINKER_FLAGS=$f" "-DCMAKE_SHARED_LINKER_FLAGS=$f"
  hn_build "$HN_BUILD/asan"
}

# The threaded test (the local planner's solver thread against its control loop) under
# ThreadSanitizer: only that target and the core library.
hn_build_tsan() {
  mkdir -p "$HN_BUILD"
  local f="-fsanitize=thread -fno-omit-frame-pointer"
  hn_configure "$HN_BUILD/tsan" -DHARMONIC_NAV_WITH_ROS=OFF -DHARMONIC_NAV_BUILD_BENCHMARKS=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS=$f" "-DCMAKE_C_FLAGS=$f" \
    "-DCMAKE_EXE_LINKER_FLAGS=$f" "-DCMAKE_SHARED_LINKER_FLAGS=$f"
  hn_build "$HN_BUILD/tsan" --target test_local_window_threads
}

# libFuzzer targets, built with clang and sanitizers.
hn_build_fuzz() {
  mkdir -p "$HN_BUILD"
  hn_configure "$HN_BUILD/fuzz" -DHARMONIC_NAV_WITH_ROS=OFF -DHARMONIC_NAV_BUILD_TESTS=OFF \
    -DHARMONIC_NAV_BUILD_BENCHMARKS=OFF -DHARMONIC_NAV_BUILD_FUZZERS=ON \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer" \
    "-DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer" \
    "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" \
    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
  hn_build "$HN_BUILD/fuzz"
}

# ROS 1 advertises a host name that every peer must resolve; where the machine's own name does
# not (containers, chroots, sandboxed CI), nothing connects. So the loopback identity, unless the
# user chose one: a robot on several machines sets ROS_HOSTNAME (or ROS_IP) to a name or address
# the others reach, and ROS_MASTER_URI to the master's.
hn_ros_network() {
  if [[ -z "${ROS_HOSTNAME:-}" && -z "${ROS_IP:-}" ]]; then export ROS_HOSTNAME=localhost; fi
}

# Whether hn_isolated can give a command a network namespace of its own (root and unshare).
hn_can_isolate() {
  [[ -z "${HN_NO_NETNS:-}" ]] || return 1
  [[ $(id -u) -eq 0 ]] && command -v unshare >/dev/null && command -v ip >/dev/null &&
    unshare --net --uts true 2>/dev/null
}

# The host name inside hn_isolated: the reserved .invalid domain never resolves (RFC 6761).
HN_ISOLATED_HOSTNAME=harmonic-nav-test.invalid

# Runs a program (not a shell function) in a network namespace of its own with only loopback up
# and a host name that resolves nowhere: nothing of ROS (which has no authentication) is
# reachable from outside, no port clashes with a roscore of the user's, and nothing depends on
# the machine's own name. Where that cannot be had (not root, no unshare), it runs the program as
# it is, with a notice. HN_NO_NETNS=1 turns it off.
hn_isolated() {
  if hn_can_isolate; then
    unshare --net --uts -- "$BASH" -c 'ip link set lo up && hostname "$0" && exec "$@"' \
      "$HN_ISOLATED_HOSTNAME" "$@"
  else
    hn_log "notice: no private network namespace (needs root and unshare): ROS nodes listen on all interfaces as usual"
    "$@"
  fi
}

# Enter the built ROS environment (devel space on top of /opt-less Debian ROS).
hn_ros_env() {
  [[ -f "$HN_DEVEL/setup.bash" ]] || hn_die "no ROS build yet (scripts/test builds it)"
  hn_ros_network
  # setup.bash reads unset variables; relax nounset while sourcing it (and keep the caller's).
  local had_nounset=0
  [[ $- == *u* ]] && had_nounset=1
  set +u
  # shellcheck disable=SC1091
  source "$HN_DEVEL/setup.bash"
  [[ $had_nounset == 1 ]] && set -u
  export ROS_PACKAGE_PATH="$HN_ROOT${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
  export ROS_PYTHON_VERSION=3
  # Scripts that say "#!/usr/bin/env python3" must get Debian's interpreter too.
  mkdir -p "$HN_BUILD/bin"
  ln -sf "$HN_PYTHON" "$HN_BUILD/bin/python3"
  ln -sf "$HN_PYTHON" "$HN_BUILD/bin/python"
  export PATH="$HN_BUILD/bin:$PATH"
  export PATH="$HN_DEVEL/lib/harmonic_nav:$HN_BUILD/core:$PATH"
}

# Stop a background roslaunch: SIGINT (roslaunch then stops its nodes), up to SECONDS [20] for it
# to end, then SIGKILL; reaps the shell's children.   Usage: hn_stop_launch PID [SECONDS]
hn_stop_launch() {
  local pid="$1" tries=$(( ${2:-20} * 2 ))
  if kill -0 "$pid" 2>/dev/null; then
    kill -INT "$pid" 2>/dev/null
    for _ in $(seq 1 "$tries"); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait 2>/dev/null || true
}
