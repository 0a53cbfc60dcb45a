# pvbatch on N ranks with one .vtu file: ParaView's reader leaves every cell on rank 0. Hybrid
# Volume's default Redistribute ("When Unbalanced") moves the cells once with
# vtkRedistributeDataSetFilter: every rank then renders cells (the most on a rank at most 1.25x
# the mean; measured 1.00 on 2 ranks), the second frame keeps the result (no redistribution
# time), and the picture equals the one rendered with Redistribute "Never" (all cells on rank
# 0) within 1/255 (FXAA off: ParaView applies it per rank before compositing).
# Usage: mpiexec -n N pvbatch TestRedistribute.py PLUGIN EXAMPLE_DIR MESH.vtu OUTDIR
import os
import sys

plugin, example_dir, mesh, outdir = sys.argv[1:5]
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403
from paraview.vtk.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def image(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(int)


os.makedirs(outdir, exist_ok=True)
common = ["--plugin", plugin, "--input", mesh, "--size", "96", "80", "--samples", "128",
          "--camera", "mid-zoom"]
view, display, src = R.main(common + ["--screenshot", os.path.join(outdir, "default.png")])
view.StillRender()  # a second frame
stats = R.last_frame_statistics()
ranks = stats["ranks"]
red = stats["redistribution"]
cells = [r["cells"]["total"] for r in stats["per_rank"]]
print("redistribution: %s; cells per rank %s" % (red, cells))
check(ranks > 1, "a parallel run (%d ranks)" % ranks)
check(red["mode"] == "when unbalanced", "the default is When Unbalanced (%s)" % red["mode"])
check(red["redistributed"] and red["imbalance_before"] >= ranks - 1e-9,
      "the single file (all cells on rank 0, imbalance %.2f) is redistributed" % red["imbalance_before"])
check(not red["this_frame"] and red["seconds"] == 0, "the second frame keeps the result")
mean = sum(cells) / float(len(cells))
check(min(cells) > 0 and max(cells) <= 1.25 * mean, "every rank renders cells, balanced (%s)" % cells)

display.HybridRedistribute = "Never"
SaveScreenshot(os.path.join(outdir, "never.png"), view, ImageResolution=[96, 80])
stats = R.last_frame_statistics()
cells = [r["cells"]["total"] for r in stats["per_rank"]]
check(not stats["redistribution"]["redistributed"] and cells[1:] == [0] * (ranks - 1),
      "Never leaves every cell on rank 0 (%s)" % cells)
diff = abs(image(os.path.join(outdir, "default.png")) - image(os.path.join(outdir, "never.png")))
lit = (image(os.path.join(outdir, "never.png")) != image(os.path.join(outdir, "never.png"))[0]).any(axis=1).mean()
print("max channel difference %d/255, lit fraction %.3f" % (diff.max(), lit))
check(diff.max() <= 1 and lit > 0.1, "the same picture either way")
print("TestRedistribute: " + ("ok" if not failures else "FAILED: %s" % failures))
