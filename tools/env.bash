# Enter the built robcutt environment in a bash shell:
#     source tools/env.bash
# It activates .venv/ (the ROS 2 Jazzy wheels live there, and the venv is itself an
# ament prefix), then sources the colcon overlay install/setup.bash. Afterwards the
# node executables, `python -m pytest` and, on a stock Jazzy install, `ros2 run` work.
# Discovery is limited to this machine unless ROS_AUTOMATIC_DISCOVERY_RANGE is set.
_robcutt_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -f "$_robcutt_root/install/setup.bash" ]; then
    echo "robcutt: not built yet; run 'make build' in $_robcutt_root first" >&2
    return 1 2>/dev/null || exit 1
fi
source "$_robcutt_root/.venv/bin/activate"
case ":${AMENT_PREFIX_PATH:-}:" in
    *":$VIRTUAL_ENV:"*) ;;
    *) export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;;
esac
case ":${CMAKE_PREFIX_PATH:-}:" in
    *":$VIRTUAL_ENV:"*) ;;
    *) export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}" ;;
esac
source "$_robcutt_root/install/setup.bash"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
unset _robcutt_root

# `ros2 run` for a machine without ros2cli: resolves <prefix>/lib/<pkg>/<exe> through
# the ament index, as `ros2 run` does.  Usage: robcutt_run robcutt_bringup simulate --help
robcutt_run() {
    local pkg="$1" exe="$2"
    shift 2 || { echo "usage: robcutt_run PACKAGE EXECUTABLE [ARGS...]" >&2; return 2; }
    local prefix
    prefix="$(python -c 'import sys; from ament_index_python.packages import get_package_prefix as g; print(g(sys.argv[1]))' "$pkg")" || return 1
    "$prefix/lib/$pkg/$exe" "$@"
}
