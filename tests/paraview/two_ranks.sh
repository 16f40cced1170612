#!/usr/bin/env bash
# Runs a pvbatch script of tests/paraview on two ranks under Xvfb: `two_ranks.sh SCRIPT [ARGS]`
# (CTest paraview.two_ranks and paraview.two_ranks_image).
# Debian's ParaView 5.11 pvbatch now and then deadlocks in its own image compositing on two ranks:
# rank 0 waits in IceT's MPI_Comm_dup while rank 1 waits for the render request, or a rank waits
# in a gather of the session's information (about one run in five on this 2-core machine; a run
# takes 5 s). A run that is still going after 60 s is stopped and run again, saying so, up to
# three times; so is a run whose X server was not there when pvbatch asked for it ("bad X server
# connection": Xvfb not yet accepting, seen once in 18 clean-clone CI runs). A run that finishes
# with wrong numbers fails at once.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for try in 1 2 3; do
  start=$SECONDS
  timeout --kill-after=5 60 xvfb-run -a -n 951 "$root/scripts/kinvis-paraview" mpiexec -x DISPLAY -n 2 \
    pvbatch "$@" 2>&1 | tee "$log"
  code=${PIPESTATUS[0]}
  if [ "$code" -ne 0 ] && grep -q "bad X server connection" "$log"; then
    echo "$(basename "$1"): no X server for pvbatch (try $try of 3), run again" >&2
    continue
  fi
  [ $((SECONDS - start)) -lt 59 ] && exit "$code"
  echo "$(basename "$1"): pvbatch hung (try $try of 3: ParaView's two-rank deadlock), stopped" >&2
  pkill -f "pvbatch $1" 2>/dev/null
done
exit 1
