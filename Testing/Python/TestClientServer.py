# pvpython client of an N-rank pvserver (see run-client-server-test.sh): loads the plugin on
# both sides as the README's example does (render_hybrid_volume.main(), which calls
# LoadPlugin(..., remote=True)), renders the pvbatch test's mid-zoom scene with the Hybrid
# Volume representation and checks that the statistics come from every server rank.
# PLUGIN_PATH (none, server, both) says where PV_PLUGIN_PATH has already loaded the plugin at
# start-up; this is checked first, then the example must load it only where it is missing
# (ParaView 5.11 reports a second remote load of the same file as a failure). With "both" the
# scene is rendered twice in the session (the second main() finds the plugin everywhere); with
# PV_PLUGIN_PATH the plugin is also loaded once more with load_plugin(ns=globals()).
# Usage: pvpython TestClientServer.py PORT PLUGIN EXAMPLE_DIR OUTDIR [RANKS [PLUGIN_PATH]]
import json
import os
import sys

port, plugin, example_dir, out = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
ranks = int(sys.argv[5]) if len(sys.argv) > 5 else 2
plugin_path = sys.argv[6] if len(sys.argv) > 6 else "none"
from paraview.simple import *  # noqa: E402,F401,F403
from paraview import servermanager  # noqa: E402

Connect("localhost", port)
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402

manager = servermanager.vtkSMProxyManager.GetProxyManager().GetPluginManager()


def loaded(info):
    return any(info.GetPluginName(i) == "HybridVolume" and info.GetPluginLoaded(i)
               for i in range(info.GetNumberOfPlugins()))


def loaded_here():
    return loaded(manager.GetLocalInformation())


def loaded_on_server():
    return loaded(manager.GetRemoteInformation(servermanager.ActiveConnection.Session))


failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


check(loaded_on_server() == (plugin_path in ("server", "both")),
      "server has the plugin from PV_PLUGIN_PATH before the client loads it: %s" % loaded_on_server())
check(loaded_here() == (plugin_path == "both"),
      "client has the plugin from PV_PLUGIN_PATH before it loads it: %s" % loaded_here())

png = os.path.join(out, "client-server.png")
argv = ["--plugin", plugin, "--cells", "60000", "--size", "240", "200", "--samples", "256",
        "--threads", "1", "--camera", "mid-zoom", "--screenshot", png, "--stats", os.path.join(out, "client-server.json")]
for run in range(2 if plugin_path == "both" else 1):
    R.main(argv)
check(loaded_here() and loaded_on_server(), "the plugin is loaded on both sides")
if plugin_path != "none":
    # Loading again (the plugin is everywhere now) must not fail either.
    R.load_plugin(plugin, ns=globals())
    check("EnzolikeMesh" in globals(), "load_plugin(ns=globals()) gives the caller EnzolikeMesh")
stats = json.load(open(os.path.join(out, "client-server.json")))["hybrid"]
check(stats is not None and stats["ranks"] == ranks and len(stats["per_rank"]) == ranks,
      "statistics from %d server ranks: ranks %s, load imbalance %s"
      % (ranks, stats and stats["ranks"], stats and stats["load_imbalance"]))
check(os.path.isfile(png), "wrote " + png)
# Tools > Timer Log: every server rank's log holds the frame's phases.
from paraview.modules.vtkRemotingCore import vtkPVSession, vtkPVTimerInformation  # noqa: E402
timers = vtkPVTimerInformation()
timers.SetLogThreshold(0)
servermanager.ActiveConnection.Session.GatherInformation(vtkPVSession.RENDER_SERVER, timers, 0)
logs = [timers.GetLog(i) or "" for i in range(timers.GetNumberOfLogs())]
with_phases = sum("Hybrid Volume: sample_small_cells" in log for log in logs)
check(len(logs) == ranks and with_phases == ranks,
      "the server's timer logs (%d) have the frame's phases on %d rank(s)" % (len(logs), with_phases))
summary = R.last_frame_statistics(summary=True)
check("%d ranks" % ranks in summary or (ranks == 1 and "1 rank" in summary),
      "the summary line from the server: %s" % summary)
Disconnect()
sys.exit(1 if failures else 0)
