"""The user guide's quality picture: one scene rendered with Hybrid Volume at 16 and 64
samples per ray and with the exact integration, side by side (docs/images/guide-quality.png).

    pvbatch scripts/guide_quality_images.py [OUT.png]   (under Xvfb: scripts/with-display.sh)

Enzo-like mesh (200000 cells), the example's mid-zoom camera, 360x300 each, and a narrow
opacity peak (a thin shell around one density value), which is where few samples show: rays
step over the shell and leave bands.
Prints each frame's summary line and the largest pixel difference from the exact picture.
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "Examples", "pvbatch"))
import render_hybrid_volume as R  # noqa: E402
from paraview.simple import SaveScreenshot  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
import gui_screenshot_helper as gsh  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "docs", "images", "guide-quality.png")
W, H = 360, 300
view, display, src = R.main(["--cells", "200000", "--camera", "mid-zoom", "--size", "%dx%d" % (W, H)])
lo, hi = src.PointData["density"].GetRange(0)
peak = lo + 0.35 * (hi - lo)
R.GetOpacityTransferFunction("density").Points = [
    lo, 0.0, 0.5, 0.0, peak - 0.03 * (hi - lo), 0.0, 0.5, 0.0, peak, 1.0, 0.5, 0.0,
    peak + 0.03 * (hi - lo), 0.0, 0.5, 0.0, hi, 0.0, 0.5, 0.0]
panels = []
for name, integration, samples in (("16", "Sampled", 16), ("64", "Sampled", 64), ("exact", "Exact", 512)):
    display.HybridIntegration = integration
    display.HybridSamplesPerRay = samples
    view.StillRender()
    print("%-6s %s" % (name, R.last_frame_statistics(summary=True)))
    path = out + ".%s.png" % name
    SaveScreenshot(path, view, ImageResolution=[W, H], TransparentBackground=0)
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    pixels = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3]
    panels.append(pixels.reshape(H, W, 3)[::-1])  # top row first
    os.remove(path)
import numpy  # noqa: E402

# More samples, not shown: how close the sampled mode gets.
for samples in (512, 2048):
    display.HybridIntegration = "Sampled"
    display.HybridSamplesPerRay = samples
    view.StillRender()
    print("%-6d %s" % (samples, R.last_frame_statistics(summary=True)))
    path = out + ".%d.png" % samples
    SaveScreenshot(path, view, ImageResolution=[W, H], TransparentBackground=0)
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    p = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].reshape(H, W, 3)[::-1]
    print("%d samples: largest difference from exact %d/255" % (samples, numpy.abs(p.astype(int) - panels[2]).max()))
    os.remove(path)
for name, p in zip(("16", "64"), panels[:2]):
    print("%s samples: largest difference from exact %d/255" % (name, numpy.abs(p.astype(int) - panels[2]).max()))
gap = numpy.full((H, 4, 3), 255, numpy.uint8)
gsh.write_png(numpy.hstack([panels[0], gap, panels[1], gap, panels[2]]), out)
print("wrote", out)
