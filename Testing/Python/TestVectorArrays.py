# pvbatch: the "Hybrid Volume" representation colored by a 3-component array renders what the
# lookup table's vector mode says (the coloring combo box's Magnitude, X, Z), as ParaView's
# Volume representation does. Reference: the same mesh with the magnitude (resp. the
# component) precomputed by a Calculator as a 1-component array, colored with the same colour
# map and opacity function over the same range, must give the same picture. Tolerance 1/255
# (max channel difference): the renderer sees bit-identical float scalars and the same tables
# (the magnitude is computed in double in both), so the pictures are expected to be equal
# (measured 0); the 1/255 is the project's slack for rounding in the final blend. Also: each
# picture shows the volume, and Magnitude, X and Z give different pictures (the mode and the
# component reach the renderer). Point data, and cell data for the magnitude.
# Usage: [mpiexec -n N] pvbatch TestVectorArrays.py PLUGIN EXAMPLE_DIR OUTDIR
import os
import sys

plugin, example_dir, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

TOLERANCE = 1
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


R.load_plugin(plugin)
W, H = 160, 140
src = R.EnzolikeMesh(NumberOfCells=20000)  # noqa: F405 (the plugin's source)
# Components of different ranges and shapes, so that Magnitude, X and Z differ.
vel = Calculator(Input=src, ResultArrayName="vel",
                 Function="density*iHat + (1-density)*jHat + density*coordsY*kHat")
mag = Calculator(Input=vel, ResultArrayName="velmag", Function="mag(vel)")
vx = Calculator(Input=mag, ResultArrayName="velx", Function="vel_X")
vz = Calculator(Input=vx, ResultArrayName="velz", Function="vel_Z")
cells = PointDatatoCellData(Input=vz, PassPointData=1)
cmag = Calculator(Input=cells, AttributeType="Cell Data", ResultArrayName="cvelmag", Function="mag(vel)")
cmag.UpdatePipeline()

view = CreateView("RenderView")
view.ViewSize = [W, H]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.32, 0.34, 0.43]
view.UseFXAA = 0
display = Show(cmag, view)
display.SetRepresentationType("Hybrid Volume")
display.HybridSamplesPerRay = 200
R.apply_camera(view, cmag.GetDataInformation().GetBounds(), "mid-zoom")
background = [round(c * 255) for c in view.Background]
shots = [0]


def render(assoc, name, mode, lo, hi):
    """Colors by (assoc, name[, mode]) with the example's colour map and medium opacity over
    [lo, hi]; returns the screenshot's RGB pixels."""
    ColorBy(display, (assoc, name, mode) if mode else (assoc, name))
    lut = GetColorTransferFunction(name)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RGBPoints = [v for f, r, g, b in R.COLORS for v in (lo + f * (hi - lo), r, g, b)]
    lut.ScalarRangeInitialized = 1
    pwf = GetOpacityTransferFunction(name)
    pwf.Points = [lo, 0.0, 0.5, 0.0, lo + 0.1 * (hi - lo), 0.0, 0.5, 0.0, hi, 0.3, 0.5, 0.0]
    pwf.ScalarRangeInitialized = 1
    shots[0] += 1
    path = os.path.join(out, "vector-%02d-%s-%s.png" % (shots[0], name, mode or "scalar"))
    view.StillRender()
    SaveScreenshot(path, view, ImageResolution=[W, H], TransparentBackground=0)
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(int)[:, :3]


def lit(img):
    return (abs(img - background).max(axis=1) > 8).mean()


def maxdiff(a, b):
    return int(abs(a - b).max())


pictures = {}
point_vel = cmag.PointData["vel"]
cases = [("Magnitude", -1, "velmag"), ("X", 0, "velx"), ("Z", 2, "velz")]
for mode, component, reference in cases:
    lo, hi = point_vel.GetRange(component)
    img = render("POINTS", "vel", mode, lo, hi)
    ref = render("POINTS", reference, None, lo, hi)
    pictures[mode] = img
    check(lit(img) > 0.05, "vel %s shows the volume (%.1f%% of pixels lit)" % (mode, 100 * lit(img)))
    d = maxdiff(img, ref)
    check(d <= TOLERANCE, "vel %s equals the precomputed %s (max %d/255, tolerance %d)"
          % (mode, reference, d, TOLERANCE))
d = maxdiff(pictures["Magnitude"], pictures["Z"])
check(d > 20, "Magnitude and Z give different pictures (max %d/255)" % d)
d = maxdiff(pictures["X"], pictures["Z"])
check(d > 20, "X and Z give different pictures: the component reaches the renderer (max %d/255)" % d)

cell_vel = cmag.CellData["vel"]
lo, hi = cell_vel.GetRange(-1)
img = render("CELLS", "vel", "Magnitude", lo, hi)
ref = render("CELLS", "cvelmag", None, lo, hi)
check(lit(img) > 0.05, "cell vel Magnitude shows the volume (%.1f%% of pixels lit)" % (100 * lit(img)))
d = maxdiff(img, ref)
check(d <= TOLERANCE, "cell vel Magnitude equals the precomputed cvelmag (max %d/255, tolerance %d)"
      % (d, TOLERANCE))

if failures:
    print("TestVectorArrays: %d failure(s)" % len(failures))
    sys.exit(1)
print("TestVectorArrays: ok")
