# pvbatch: the statistics of a Hybrid Volume frame where a ParaView user finds them.
#   - ParaView's timer log (vtkTimerLog, shown by Tools > Timer Log) holds the frame as the
#     event "Hybrid Volume: frame" with one inserted event per phase of the renderer's JSON
#     ("Hybrid Volume: assess", ...) nested inside it, whose seconds are the JSON's, and the
#     summary line; the text the Timer Log shows (vtkPVTimerInformation) names them;
#   - the last frame's one-line summary is readable from Python through the statistics proxy
#     (misc/HybridVolumeStatistics, LastFrameSummary) and the display (HybridLastFrameSummary)
#     and states the frame's time, tetrahedra, samples, ranks and load imbalance;
#   - the statistics table has the per-rank table only in parallel.
# Usage: [mpiexec -n N] pvbatch TestStatistics.py PLUGIN EXAMPLE_DIR RANKS
import sys

plugin, example_dir, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402
from paraview import servermanager  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403
from paraview.modules.vtkRemotingCore import vtkPVSession, vtkPVTimerInformation  # noqa: E402
from vtkmodules.vtkCommonSystem import vtkTimerLog  # noqa: E402

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


vtkTimerLog.SetMaxEntries(2000)  # ParaView's own events must not push ours out
view, display, src = R.main(["--plugin", plugin, "--cells", "6000", "--size", "64", "64",
                             "--samples", "64"])
vtkTimerLog.ResetLog()
view.StillRender()
stats = R.last_frame_statistics()
check(stats is not None and stats["ranks"] == ranks, "a frame on %d rank(s)" % ranks)

events = [(vtkTimerLog.GetEventString(i), vtkTimerLog.GetEventType(i), vtkTimerLog.GetEventIndent(i),
           vtkTimerLog.GetEventWallTime(i)) for i in range(vtkTimerLog.GetNumberOfEvents())]
START, END, INSERTED = 1, 2, 3  # vtkTimerLogEntry::LogEntryType
starts = [i for i, e in enumerate(events) if e[0] == "Hybrid Volume: frame" and e[1] == START]
check(len(starts) >= 1, "the timer log has the event 'Hybrid Volume: frame' (%d)" % len(starts))
if starts:
    first = starts[-1]  # the last frame: the statistics are its
    indent = events[first][2]
    inner = []
    for e in events[first + 1:]:
        if e[2] <= indent:
            break
        inner.append(e)
    inserted = {e[0]: e[3] for e in inner if e[1] == INSERTED and e[2] == indent + 1}
    for phase, seconds in stats["phases"].items():
        name = "Hybrid Volume: " + phase
        check(name in inserted and abs(inserted[name] - seconds) < 1e-9,
              "'%s' inside the frame event with the JSON's %.6f s (%s)" % (name, seconds, inserted.get(name)))
    summaries = [n for n in inserted if n.startswith("Hybrid Volume: summary: ")]
    check(len(summaries) == 1, "the summary line inside the frame event: %s" % summaries)

# What Tools > Timer Log shows: every process's log as text.
info = vtkPVTimerInformation()
info.SetLogThreshold(0)
servermanager.ActiveConnection.Session.GatherInformation(vtkPVSession.CLIENT_AND_SERVERS, info, 0)
logs = [info.GetLog(i) or "" for i in range(info.GetNumberOfLogs())]
check(any("Hybrid Volume: assess,  " in log and "(inserted time)" in log for log in logs),
      "the Timer Log's text shows 'Hybrid Volume: assess,  ... seconds (inserted time)' (%d logs)" % len(logs))
if ranks > 1:
    with_frame = sum("Hybrid Volume: sample_small_cells" in log for log in logs)
    check(with_frame >= ranks, "every rank's log has its phases (%d of %d logs)" % (with_frame, len(logs)))

# The one-line summary, from Python.
proxy = servermanager.misc.HybridVolumeStatistics()
proxy.UpdatePropertyInformation()
summary = proxy.GetPropertyValue("LastFrameSummary")
print("summary: " + summary)
expected = ["%d tetrahedra" % stats["cells"]["total"], "(%d sampled)" % stats["cells"]["sampled"],
            "%d samples" % stats["samples"], "%d rank" % ranks,
            "load imbalance %.3f" % stats["load_imbalance"], "%.4f s" % stats["total_seconds"]]
missing = [e for e in expected if e not in summary]
check(not missing, "the summary states time, cells, samples, ranks, load imbalance (missing %s)" % missing)
display.UpdatePropertyInformation()
check(display.GetPropertyValue("HybridLastFrameSummary") == summary, "the display's HybridLastFrameSummary is the same")

table = R.last_frame_statistics(table=True)
check(("rank 1" in table) == (ranks > 1) and ("rank 0" in table) == (ranks > 1),
      "the statistics table has the per-rank table %s" % ("in parallel" if ranks > 1 else "only in parallel"))

if failures:
    print("TestStatistics: %d failure(s)" % len(failures))
    sys.exit(1)
print("TestStatistics: ok")
