#!/usr/bin/env bash
# The ParaView GUI loads the kinvis plugin at start-up and runs a filter (tests/paraview/gui_check.py),
# under Xvfb. Exit 0 when the GUI wrote the expected particle count.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp)
trap 'rm -f "$out"' EXIT
export KINVIS_GUI_CHECK_OUT="$out" PV_PLUGIN_PATH="$root/paraview/plugins"
xvfb-run -a "$root/scripts/kinvis-paraview" paraview --script="$root/tests/paraview/gui_check.py" --exit
count=$(cat "$out")
[ "$count" = 300 ] || { echo "gui check: expected 300 particles, got '${count}'" >&2; exit 1; }
echo "gui check: the GUI loaded the plugin and made $count particles"
