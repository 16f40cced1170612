#!/usr/bin/env bash
# The ParaView GUI loads the kinvis plugin and runs a filter (tests/paraview/gui_check.py), under
# Xvfb, twice: loaded at start-up through PV_PLUGIN_PATH, and loaded after start-up by the call the
# Plugin Manager dialog makes. Exit 0 when the GUI wrote the expected particle count both times.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for load in startup manager; do
  : > "$out"
  if [ "$load" = startup ]; then plugins="$root/paraview/plugins"; else plugins=""; fi
  KINVIS_GUI_CHECK_OUT="$out" KINVIS_GUI_CHECK_LOAD="$load" PV_PLUGIN_PATH="$plugins" \
    xvfb-run -a -n 901 "$root/scripts/kinvis-paraview" paraview --script="$root/tests/paraview/gui_check.py" --exit
  count=$(cat "$out")
  [ "$count" = 300 ] || { echo "gui check ($load): expected 300 particles, got '${count}'" >&2; exit 1; }
  echo "gui check ($load): the GUI loaded the plugin and made $count particles"
done
