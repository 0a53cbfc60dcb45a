# pvbatch: progress and abort of a long Hybrid Volume render, as ParaView sees them.
#   - During view.StillRender() the representation (the proxy's VTK object, which vtkSIProxy
#     registered with the session's vtkPVProgressHandler) reports the render's progress: its
#     ProgressEvent observed from Python rises from 0 to 1, and the progress handler fires
#     ProgressEvents with the text "Hybrid Volume render" and percentages in between, in
#     order (what the GUI's progress bar shows).
#   - ParaView itself installs no AbortCheckEvent observer on the view's render window (it
#     never asks a render to abort); one added from Python that sets AbortRender stops the
#     frame: the statistics say aborted, with far fewer samples; in parallel it is on the root
#     rank's window only, and every rank stops (each took fewer samples than in a whole frame).
#   - The next render is whole again: the same samples on every rank as before.
# Usage: [mpiexec -n N] pvbatch TestProgress.py PLUGIN EXAMPLE_DIR RANKS
import sys
import time

plugin, example_dir, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402
from paraview import servermanager  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


# A small picture, quick to set up; the frame is long because of the samples per ray.
view, display, src = R.main(["--plugin", plugin, "--cells", "20000", "--size", "160", "128",
                             "--samples", "64", "--threads", "1", "--mode", "object-order",
                             "--camera", "mid-zoom"])
display.HybridSamplesPerRay = 150000
view.StillRender()  # the property change re-executes the representation (progress 0, 1) first

# The representation of the display: the composite representation's active one, Hybrid Volume.
repr_object = display.GetClientSideObject().GetActiveRepresentation()
repr_progress = []
repr_object.AddObserver("ProgressEvent", lambda o, e: repr_progress.append(o.GetProgress()))

handler = servermanager.ActiveConnection.Session.GetProgressHandler()
handler.SetProgressInterval(0.01)  # pvbatch reports at most once a second by default
handled = []
handler.AddObserver("ProgressEvent",
                    lambda h, e: handled.append((h.GetLastProgressText() or "", h.GetLastProgress())))

# 1. A whole frame.
view.StillRender()
whole = R.last_frame_statistics()
print("whole frame: %.3f s, %d samples" % (whole["total_seconds"], whole["samples"]))
print("representation progress: %s" % ["%.3f" % p for p in repr_progress])
ours = [p for t, p in handled if t == "Hybrid Volume render"]
print("progress handler: %s" % handled)
check(not whole.get("aborted", True), "the whole frame is not aborted")
check(len(repr_progress) >= 10 and repr_progress[0] == 0.0 and repr_progress[-1] == 1.0,
      "the representation's ProgressEvent goes from 0 to 1 (%d events)" % len(repr_progress))
check(repr_progress == sorted(repr_progress), "and never back")
check(len([p for p in ours if 0 < p < 100]) >= 3,
      "the progress handler reports 'Hybrid Volume render' at >= 3 percentages between 0 and 100 (%s)" % ours)
check(ours == sorted(ours), "in order")

# 2. ParaView asks no abort; an observer from Python does.
window = view.GetRenderWindow()
check(not window.HasObserver("AbortCheckEvent"),
      "ParaView installs no AbortCheckEvent observer on the view's render window")
armed = [False]
asked = [0]


def abort_check(win, event):
    if armed[0] and repr_progress and repr_progress[-1] > 0:
        win.SetAbortRender(1)
        asked[0] += 1


window.AddObserver("AbortCheckEvent", abort_check)
time.sleep(0.3)  # vtkRenderWindow::CheckAbortStatus invokes AbortCheckEvent at most 5 times a second
repr_progress[:] = []
armed[0] = True
view.StillRender()
armed[0] = False
aborted = R.last_frame_statistics()
print("aborted frame: %.3f s, %d samples, per rank %s" % (
    aborted["total_seconds"], aborted["samples"], [r["samples"] for r in aborted["per_rank"]]))
check(asked[0] >= 1, "the observer set AbortRender")
check(aborted.get("aborted") is True, "the statistics say aborted")
check(aborted["samples"] * 2 < whole["samples"],
      "far fewer samples (%d of %d)" % (aborted["samples"], whole["samples"]))
for r in range(ranks):
    mine, all_of_it = aborted["per_rank"][r]["samples"], whole["per_rank"][r]["samples"]
    check(all_of_it == 0 or mine < all_of_it, "rank %d stopped too (%d of %d samples)" % (r, mine, all_of_it))
check(repr_progress and repr_progress[-1] == 1.0, "the aborted frame's progress still ends at 1")
summary = servermanager.misc.HybridVolumeStatistics()
summary.UpdatePropertyInformation()
check(summary.GetPropertyValue("LastFrameSummary").endswith(", aborted"),
      "the one-line summary ends with ', aborted'")

# 3. The next render is whole.
view.StillRender()
again = R.last_frame_statistics()
check(not again.get("aborted", True), "the next frame is not aborted")
check([r["samples"] for r in again["per_rank"]] == [r["samples"] for r in whole["per_rank"]],
      "and every rank took all its samples again")

if failures:
    print("TestProgress: %d failure(s)" % len(failures))
    sys.exit(1)
print("TestProgress: ok")
