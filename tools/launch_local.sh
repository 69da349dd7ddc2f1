#!/usr/bin/env bash
# Starts N processes of a distributed command on this machine, the way torchrun does: each gets
# RANK, WORLD_SIZE, LOCAL_RANK, MASTER_ADDR=127.0.0.1 and a free MASTER_PORT. Rank 0 writes the
# run directory; the others log warnings and errors only. If any rank fails, the others are
# stopped and the first failing exit code is returned.
#
# usage: tools/launch_local.sh N COMMAND [ARGS...]
#   e.g. tools/launch_local.sh 2 build/tools/rpr train --config configs/quick.yaml --out runs/ddp
# Threads: each process uses `threads` from the config (0: all cores); on one machine set
# --set threads=$(( $(nproc) / N )) so the processes do not oversubscribe the cores.
set -euo pipefail

if [ $# -lt 2 ] || ! [[ "$1" =~ ^[0-9]+$ ]] || [ "$1" -lt 1 ]; then
  echo "usage: $0 N COMMAND [ARGS...]   (N >= 1 processes)" >&2
  exit 2
fi
world=$1
shift

free_port() {
  if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
  else
    echo $(( 20000 + RANDOM % 20000 ))
  fi
}
port=${MASTER_PORT:-$(free_port)}

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
}
trap 'cleanup; exit 130' INT TERM

for (( rank = 0; rank < world; ++rank )); do
  RANK=$rank WORLD_SIZE=$world LOCAL_RANK=$rank MASTER_ADDR=127.0.0.1 MASTER_PORT=$port "$@" &
  pids+=($!)
done

status=0
remaining=$world
while [ "$remaining" -gt 0 ]; do
  set +e
  done_pid=
  wait -n -p done_pid "${pids[@]}"
  code=$?
  set -e
  remaining=$(( remaining - 1 ))
  for i in "${!pids[@]}"; do [ "${pids[$i]}" = "$done_pid" ] && unset 'pids[i]'; done
  if [ "$code" -ne 0 ] && [ "$status" -eq 0 ]; then
    status=$code
    echo "launch_local: a rank (pid $done_pid) exited with code $code; stopping the others" >&2
    cleanup
  fi
done
exit "$status"
