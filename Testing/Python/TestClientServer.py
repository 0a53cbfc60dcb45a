# pvpython client of a 2-rank pvserver (see run-client-server-test.sh): loads the plugin on
# both sides, renders the pvbatch test's mid-zoom scene with the Hybrid Volume
# representation and checks that the statistics come from both server ranks.
# Usage: pvpython TestClientServer.py PORT PLUGIN EXAMPLE_DIR OUTDIR
import json
import os
import sys

port, plugin, example_dir, out = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
from paraview.simple import *  # noqa: E402,F401,F403

Connect("localhost", port)
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402

png = os.path.join(out, "client-server.png")
R.main(["--plugin", plugin, "--cells", "60000", "--size", "240", "200", "--samples", "256",
        "--threads", "1", "--camera", "mid-zoom", "--screenshot", png,
        "--stats", os.path.join(out, "client-server.json")])
stats = json.load(open(os.path.join(out, "client-server.json")))["hybrid"]
ok = stats is not None and stats["ranks"] == 2 and len(stats["per_rank"]) == 2
print("server statistics: ranks %s, load imbalance %s" % (stats and stats["ranks"], stats and stats["load_imbalance"]))
Disconnect()
sys.exit(0 if ok and os.path.isfile(png) else 1)
