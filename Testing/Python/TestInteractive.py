# pvbatch: interactive renders of a Hybrid Volume are reduced, on data of any size, and the
# still render after them is full quality.
#   - The data (20000 cells) is far below the view's LOD threshold (20 MB), so ParaView does
#     not use LOD; view.InteractiveRender() (what the GUI calls while the mouse drags) is
#     still interactive: the statistics say "interactive", the interactive samples per ray
#     and an image smaller than the view. Before, only LOD renders were reduced at all, and
#     then only in samples.
#   - The reduction follows the frame time: one no frame can reach gives the coarsest image
#     (Maximum Image Reduction, here 4: 80 x 60 of 320 x 240), a generous one the full view.
#   - view.StillRender() (ParaView's render on mouse release) is full resolution and samples.
#   - The interactive picture is the still one, coarser: saved through an interactive render
#     (the view's UseInteractiveRenderingForScreenshots), against a still screenshot, the
#     mean channel difference is small. Tolerance: mean 1.5/255. Measured 0.22/255 serial and
#     0.68/255 on 2 ranks (stretched by nearest there, and ParaView's own interactive image
#     reduction by 2 in parallel); the still picture with one half of it replaced by the
#     background differs from itself by 2.8/255, the background alone by 5.0/255.
#   - On 2 ranks the ranks agree on the reduction (else the frame fails with an error: they
#     would disagree on the image size or samples), and every rank sampled.
#   - Interactive Image Reduction off: interactive renders are full resolution again.
# Usage: [mpiexec -n N] pvbatch TestInteractive.py PLUGIN EXAMPLE_DIR OUTDIR RANKS
import os
import sys

plugin, example_dir, out, ranks = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
os.makedirs(out, exist_ok=True)
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

TOLERANCE = 1.5
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def read_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(int)


def interactive(view):
    view.SMProxy.InteractiveRender()
    return R.last_frame_statistics()


view, display, src = R.main(["--plugin", plugin, "--cells", "20000", "--size", "320", "240",
                             "--samples", "256", "--camera", "mid-zoom"])
display.HybridInteractiveSamplesPerRay = 64
display.HybridMaximumImageReduction = 4

still = R.last_frame_statistics()
check(not still.get("interactive", True) and still["image"] == [320, 240],
      "a still render: full resolution (%s)" % still["image"])

display.HybridInteractiveFrameTime = 1e-6
st = interactive(view)
print(R.last_frame_statistics(summary=True))
check(st.get("interactive") is True, "view.InteractiveRender() without LOD is interactive")
check(st["samples_per_ray"] == 64, "with the interactive samples per ray (%d)" % st["samples_per_ray"])
check(st["image"] == [80, 60] and st["viewport"] == [320, 240],
      "at the coarsest reduction, 4: 80 x 60 rays over 320 x 240 (%s)" % st["image"])
check(all(r["samples"] > 0 for r in st["per_rank"]), "every rank sampled")
check("interactive" in R.last_frame_statistics(summary=True), "the summary line says interactive")

display.HybridInteractiveFrameTime = 1000
st = interactive(view)
check(st["image"] == [320, 240] and st["image_sample_distance"] == 1,
      "a generous frame time: the full view (%s)" % st["image"])

view.StillRender()
st = R.last_frame_statistics()
check(not st["interactive"] and st["image"] == [320, 240] and st["samples_per_ray"] == 256,
      "the still render after the interaction is full quality (%s, %d samples)" % (
          st["image"], st["samples_per_ray"]))

# The pictures: a still screenshot, and one rendered as an interactive frame.
display.HybridInteractiveFrameTime = 1e-6
still_png = os.path.join(out, "still-%d.png" % ranks)
fast_png = os.path.join(out, "interactive-%d.png" % ranks)
SaveScreenshot(still_png, view, ImageResolution=[320, 240], TransparentBackground=0)
view.UseInteractiveRenderingForScreenshots = 1
SaveScreenshot(fast_png, view, ImageResolution=[320, 240], TransparentBackground=0)
view.UseInteractiveRenderingForScreenshots = 0
st = R.last_frame_statistics()
check(st["interactive"] and st["image"] == [80, 60],
      "the interactive screenshot was an interactive frame (%s)" % st["image"])
a, b = read_png(still_png), read_png(fast_png)
mean = abs(a - b).mean() if a.shape == b.shape else 1e9
print("interactive against still picture: mean %.2f/255, max %d/255" % (mean, abs(a - b).max()))
check(mean <= TOLERANCE, "the interactive picture is the still one, coarser (mean %.2f <= %.1f)" % (
    mean, TOLERANCE))

display.HybridInteractiveImageReduction = 0
st = interactive(view)
check(st["interactive"] and st["image"] == [320, 240] and st["samples_per_ray"] == 64,
      "Interactive Image Reduction off: full resolution, interactive samples (%s)" % st["image"])

if failures:
    print("TestInteractive: %d failure(s)" % len(failures))
    sys.exit(1)
print("TestInteractive: ok")
