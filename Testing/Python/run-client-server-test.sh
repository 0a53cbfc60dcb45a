#!/usr/bin/env bash
# Client-server: `mpiexec -n RANKS pvserver` on localhost and `pvpython` connected to it render
# the pvbatch test's mid-zoom scene; the picture must equal the serial baseline within 3/255
# and the statistics (read through the server) must cover every server rank.
# PLUGIN_PATH says where PV_PLUGIN_PATH (the plugin's directory) is set before the client's
# LoadPlugin calls: none (default), server (exported to every pvserver rank with
# `mpiexec -x`, as the README says) or both (also the client, like a GUI started with it).
# Usage: run-client-server-test.sh MPIEXEC PVSERVER PVPYTHON CLIENT.py PLUGIN EXAMPLE_DIR DIFF BASELINE OUTDIR
#          [RANKS [PLUGIN_PATH]]
set -u
mpiexec="$1" pvserver="$2" pvpython="$3" client="$4" plugin="$5" example="$6" diff="$7" baseline="$8" out="$9"
ranks="${10:-2}" plugin_path="${11:-none}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 LP_NUM_THREADS=0
unset PV_PLUGIN_PATH
case "$plugin_path" in
  none | server | both) ;;
  *)
    echo "unknown PLUGIN_PATH mode: $plugin_path" >&2
    exit 2
    ;;
esac
mkdir -p "$out"
rm -f "$out/client-server.png" "$out/client-server.json"
server_log="$out/pvserver.log"
for attempt in 1 2 3; do
  port=$((20000 + RANDOM % 30000))
  if [ "$plugin_path" = none ]; then
    timeout -k 10 400 "$mpiexec" -n "$ranks" --oversubscribe "$pvserver" --server-port="$port" > "$server_log" 2>&1 &
  else
    PV_PLUGIN_PATH="$(dirname "$plugin")" timeout -k 10 400 "$mpiexec" -n "$ranks" --oversubscribe \
      -x PV_PLUGIN_PATH "$pvserver" --server-port="$port" > "$server_log" 2>&1 &
  fi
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
client_env=()
if [ "$plugin_path" = both ]; then
  client_env=("PV_PLUGIN_PATH=$(dirname "$plugin")")
fi
# The client must not look like an MPI rank to the server's mpiexec.
env -u OMPI_COMM_WORLD_SIZE -u PMIX_RANK "${client_env[@]}" timeout -k 10 300 \
  "$pvpython" "$client" "$port" "$plugin" "$example" "$out" "$ranks" "$plugin_path"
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
