# Sourced by the scripts: paths of the out-of-source builds and an environment where catkin and ROS
# use Debian's /usr/bin/python3 (a pyenv python3 earlier on PATH lacks ROS's modules).
PMFBC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PMFBC_BUILD="${PMFBC_BUILD:-$PMFBC_ROOT/build}"
PMFBC_WS="$PMFBC_BUILD/ws"
PMFBC_CORE_BUILD="$PMFBC_BUILD/core"
mkdir -p "$PMFBC_BUILD"  # every script logs into it, on a fresh clone too
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
export PYTHONNOUSERSITE=1
# Every master and node the scripts start (roscore, roslaunch, rostest's own master) binds to
# loopback: ROS 1 has no authentication (docs/network.md). ROS_HOSTNAME would take precedence.
export ROS_IP=127.0.0.1
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://127.0.0.1:11311}"
unset ROS_HOSTNAME
unset PYTHONPATH PYENV_VERSION
PMFBC_JOBS="${PMFBC_JOBS:-$(nproc)}"

# The catkin workspace build/ws. Its src/pmfbc_motion is a directory of links to the top-level
# entries of the source tree (not one link to the tree, which would contain build/ and so itself:
# rosrun's `find -L` would loop). Builds the catkin targets given as arguments (default: all).
pmfbc_catkin_build() {
  local pkg="$PMFBC_WS/src/pmfbc_motion" entry
  if [ -L "$pkg" ]; then rm "$pkg"; fi
  mkdir -p "$pkg"
  touch "$PMFBC_BUILD/CATKIN_IGNORE"
  find "$pkg" -mindepth 1 -maxdepth 1 -type l -delete
  for entry in "$PMFBC_ROOT"/* "$PMFBC_ROOT"/.clang-format "$PMFBC_ROOT"/.clang-tidy; do
    [ -e "$entry" ] || continue
    [ "$entry" = "$PMFBC_BUILD" ] && continue
    ln -s "$entry" "$pkg/$(basename "$entry")"
  done
  (cd "$PMFBC_WS" && catkin_make -j"$PMFBC_JOBS" \
      -DCMAKE_BUILD_TYPE=Release \
      -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
      -Dpmfbc_motion_WERROR="${PMFBC_WERROR:-ON}" "$@")
}
