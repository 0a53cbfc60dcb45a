#!/usr/bin/env bash
# Client-server: `mpiexec -n 2 pvserver` on localhost and `pvpython` connected to it render
# the pvbatch test's mid-zoom scene; the picture must equal the serial baseline within 3/255
# and the statistics (read through the server) must cover both server ranks.
# Usage: run-client-server-test.sh MPIEXEC PVSERVER PVPYTHON CLIENT.py PLUGIN EXAMPLE_DIR DIFF BASELINE OUTDIR
set -u
mpiexec="$1" pvserver="$2" pvpython="$3" client="$4" plugin="$5" example="$6" diff="$7" baseline="$8" out="$9"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 LP_NUM_THREADS=0
mkdir -p "$out"
rm -f "$out/client-server.png" "$out/client-server.json"
server_log="$out/pvserver.log"
for attempt in 1 2 3; do
  port=$((20000 + RANDOM % 30000))
  timeout -k 10 400 "$mpiexec" -n 2 --oversubscribe "$pvserver" --server-port="$port" > "$server_log" 2>&1 &
  server=$!
  for _ in $(seq 1 120); do
    grep -q "Accepting connection" "$server_log" && break
    kill -0 "$server" 2> /dev/null || break
    sleep 0.5
  done
  if grep -q "Accepting connection" "$server_log"; then
    break
  fi
  kill "$server" 2> /dev/null
  wait "$server" 2> /dev/null
  echo "pvserver did not start on port $port (attempt $attempt):" >&2
  cat "$server_log" >&2
  server=""
done
if [ -z "$server" ]; then
  exit 1
fi
# The client must not look like an MPI rank to the server's mpiexec.
env -u OMPI_COMM_WORLD_SIZE -u PMIX_RANK timeout -k 10 300 "$pvpython" "$client" "$port" "$plugin" "$example" "$out"
rc=$?
sleep 1
kill "$server" 2> /dev/null
wait "$server" 2> /dev/null
if [ $rc -ne 0 ]; then
  echo "client failed (exit $rc); server log:" >&2
  cat "$server_log" >&2
  exit 1
fi
"$diff" "$baseline" "$out/client-server.png" 3 || exit 1
echo "client-server: ok"
