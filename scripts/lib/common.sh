# Shared by scripts/test, scripts/demo and scripts/run. Source it; it defines functions only.
#
# Layout of the build folder (git ignores build/):
#   build/core     plain CMake build of the core, CLI, unit tests and benchmarks (no ROS)
#   build/install  the core installed there with its CMake package config
#   build/ros      the catkin package (core + ROS layer + nodes), devel space in build/ros/devel
#   build/fuzz     clang + libFuzzer build of the parser fuzz targets
#   build/results  test results (JUnit XML) of the last scripts/test run

HN_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
HN_BUILD="${HN_BUILD:-$HN_ROOT/build}"
# catkin, rostest and rospy need Debian's interpreter, whatever python3 comes first on PATH.
HN_PYTHON=/usr/bin/python3
HN_JOBS="${HN_JOBS:-$(nproc 2>/dev/null || echo 2)}"

hn_log() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }
hn_die() { printf 'error: %s\n' "$*" >&2; exit 1; }

# Install the Debian packages of scripts/lib/deps.txt that are missing (as root, or with sudo).
hn_ensure_deps() {
  local wanted missing=() pkg status
  mapfile -t wanted < <(grep -vE '^\s*(#|$)' "$HN_ROOT/scripts/lib/deps.txt")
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
  hn_configure "$HN_BUILD/ros" -DHARMONIC_NAV_WITH_ROS=ON -DHARMONIC_NAV_BUILD_TESTS=OFF \
    -DHARMONIC_NAV_BUILD_BENCHMARKS=OFF -DPYTHON_EXECUTABLE="$HN_PYTHON" \
    -DCATKIN_DEVEL_PREFIX="$HN_BUILD/ros/devel" -DCATKIN_ENABLE_TESTING=ON
  hn_build "$HN_BUILD/ros"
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

# Enter the built ROS environment (devel space on top of /opt-less Debian ROS).
hn_ros_env() {
  [[ -f "$HN_BUILD/ros/devel/setup.bash" ]] || hn_die "no ROS build yet (scripts/test builds it)"
  # setup.bash reads unset variables; relax nounset while sourcing it.
  set +u
  # shellcheck disable=SC1091
  source "$HN_BUILD/ros/devel/setup.bash"
  set -u
  export ROS_PACKAGE_PATH="$HN_ROOT${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
  export ROS_PYTHON_VERSION=3
  # Scripts that say "#!/usr/bin/env python3" must get Debian's interpreter too.
  mkdir -p "$HN_BUILD/bin"
  ln -sf "$HN_PYTHON" "$HN_BUILD/bin/python3"
  ln -sf "$HN_PYTHON" "$HN_BUILD/bin/python"
  export PATH="$HN_BUILD/bin:$PATH"
  export PATH="$HN_BUILD/ros/devel/lib/harmonic_nav:$HN_BUILD/core:$PATH"
}
