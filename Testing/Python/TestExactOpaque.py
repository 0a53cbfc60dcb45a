# pvbatch: the representation's Integration property (Python HybridIntegration) set to Exact,
# with opaque geometry inside the volume. Scene: a block [-1, 1]^2 x [-0.5, 0.5] of constant
# scalar (opacity A per unit distance U, colour C), an opaque red sphere (Surface
# representation, radius 0.4, flat: ambient 1, diffuse 0) at its centre, a perspective camera
# off the axes, black background. Checks:
#   - Exact at 16 samples per ray reaches the renderer (statistics say "exact") and matches the
#     closed form pixel by pixel: Beer-Lambert over the distance from where the pixel's ray
#     enters the block to the sphere (analytic ray-sphere intersection) or to where it leaves
#     the block, premultiplied colour over the sphere's red or the background. Tolerance 2/255
#     (8-bit screenshot rounding, 0.5, and the 128 x 128 sphere's facets, within 1.5e-4 of
#     the true sphere: 0.05/255; measured 0.99/255 over it, 0.51/255 beside it). Left out:
#     the pixels whose 3 x 3 neighbourhood straddles the sphere's silhouette, where the
#     faceted and the true sphere cover the pixel centre differently.
#   - Sampled at 4000 samples per ray gives the exact picture within 2/255 (its length error
#     is within a step at each end, about 3e-4 in distance, 0.1/255; the rest is rounding;
#     measured 1/255), and the closed form too.
#   - Sampled at 16 samples per ray does not (measured 25/255 off: the test can tell the modes
#     apart, and it is what an Integration property that does not reach the mapper draws).
# Usage: pvbatch TestExactOpaque.py PLUGIN EXAMPLE_DIR OUTDIR
import math
import os
import sys

plugin, example_dir, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.vtkCommonCore import vtkFloatArray  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData  # noqa: E402
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
import numpy as np  # noqa: E402

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


W, H = 120, 100
LO, HI = np.array([-1.0, -1.0, -0.5]), np.array([1.0, 1.0, 0.5])
RADIUS = 0.4
A, U = 0.6, 0.5
COLOUR = np.array([0.2, 0.4, 1.0])
EYE, FOCAL, UP, ANGLE = np.array([0.5, 0.4, 2.6]), np.array([0.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), 30.0

# The block as tetrahedra (5^3 voxels split), scalar "s" = 0.5 everywhere.
img = vtkImageData()
img.SetDimensions(6, 6, 6)
img.SetOrigin(*LO)
img.SetSpacing(*((HI - LO) / 5))
s = vtkFloatArray()
s.SetName("s")
for _ in range(6 ** 3):
    s.InsertNextValue(0.5)
img.GetPointData().SetScalars(s)
tri = vtkDataSetTriangleFilter()
tri.SetInputData(img)
tri.Update()
mesh_file = os.path.join(out, "block.vtu")
w = vtkXMLUnstructuredGridWriter()
w.SetFileName(mesh_file)
w.SetInputData(tri.GetOutput())
assert w.Write() == 1

R.load_plugin(plugin)
block = XMLUnstructuredGridReader(FileName=[mesh_file])
sphere = Sphere(Radius=RADIUS, ThetaResolution=128, PhiResolution=128)
view = CreateView("RenderView")
view.ViewSize = [W, H]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0, 0, 0]
view.UseFXAA = 0

sd = Show(sphere, view)
sd.SetRepresentationType("Surface")
sd.ColorArrayName = ["POINTS", ""]  # solid colour
sd.AmbientColor = [1, 0, 0]
sd.DiffuseColor = [1, 0, 0]
sd.Ambient = 1.0
sd.Diffuse = 0.0
sd.Specular = 0.0

display = Show(block, view)
display.SetRepresentationType("Hybrid Volume")
ColorBy(display, ("POINTS", "s"))
lut = GetColorTransferFunction("s")
lut.AutomaticRescaleRangeMode = "Never"
lut.RGBPoints = [0.0] + list(COLOUR) + [1.0] + list(COLOUR)
pwf = GetOpacityTransferFunction("s")
pwf.Points = [0.0, A, 0.5, 0.0, 1.0, A, 0.5, 0.0]
display.ScalarOpacityUnitDistance = U
display.HybridNumberOfThreads = 1

view.CameraPosition = list(EYE)
view.CameraFocalPoint = list(FOCAL)
view.CameraViewUp = list(UP)
view.CameraViewAngle = ANGLE
view.CameraParallelProjection = 0


def shot(name):
    path = os.path.join(out, name + ".png")
    view.StillRender()
    SaveScreenshot(path, view, ImageResolution=[W, H], TransparentBackground=0)
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(float)[:, :3].reshape(H, W, 3)


def closed_form():
    """Expected RGB (0..255, bottom row first) and the mask of pixels away from the
    sphere's silhouette."""
    f = FOCAL - EYE
    f /= np.linalg.norm(f)
    right = np.cross(f, UP)
    right /= np.linalg.norm(right)
    up = np.cross(right, f)
    t = math.tan(math.radians(ANGLE) / 2)
    rgb = np.zeros((H, W, 3))
    hit = np.zeros((H, W), dtype=bool)
    for j in range(H):
        for i in range(W):
            nx, ny = (2 * (i + 0.5) / W - 1) * t * W / H, (2 * (j + 0.5) / H - 1) * t
            d = f + nx * right + ny * up
            d /= np.linalg.norm(d)
            with np.errstate(divide="ignore"):
                a, b = (LO - EYE) / d, (HI - EYE) / d
            t0, t1 = max(np.minimum(a, b).max(), 0.0), np.maximum(a, b).min()
            # The sphere: |EYE + s d| = r.
            bq = np.dot(EYE, d)
            disc = bq * bq - (np.dot(EYE, EYE) - RADIUS * RADIUS)
            under = np.zeros(3)
            if disc >= 0:
                hit[j, i] = True
                t1 = min(t1, -bq - math.sqrt(disc))
                under = np.array([1.0, 0.0, 0.0])
            alpha = 1 - math.exp(-A / U * max(0.0, t1 - t0)) if t1 > t0 else 0.0
            rgb[j, i] = 255 * (COLOUR * alpha + (1 - alpha) * under)
    padded = np.pad(hit, 1, mode="edge")
    same = np.ones((H, W), dtype=bool)
    for dj in (0, 1, 2):
        for di in (0, 1, 2):
            same &= padded[dj:dj + H, di:di + W] == hit
    return rgb, same, hit


expected, away, over = closed_form()
check(over[away].sum() > 1500, "the sphere covers many pixels (%d away from its silhouette)" % over[away].sum())


def maxdiff(a, b, mask):
    return float(np.abs(a - b)[mask].max())


display.HybridIntegration = "Exact"
display.HybridSamplesPerRay = 16
exact = shot("exact-16")
st = R.last_frame_statistics()
check(st is not None and st["integration"] == "exact",
      "HybridIntegration = Exact reaches the renderer (%s)" % (st and st["integration"]))
d_over = maxdiff(exact, expected, away & over)
d_beside = maxdiff(exact, expected, away & ~over)
check(d_over <= 2, "exact: closed form over the sphere (max %.2f/255, tolerance 2)" % d_over)
check(d_beside <= 2, "exact: closed form beside the sphere (max %.2f/255, tolerance 2)" % d_beside)

display.HybridIntegration = "Sampled"
display.HybridSamplesPerRay = 4000
fine = shot("sampled-4000")
st = R.last_frame_statistics()
check(st["integration"] == "sampled" and st["samples_per_ray"] == 4000, "back to sampled, 4000 samples")
d = float(np.abs(fine - exact).max())
check(d <= 2, "exact against sampled at 4000 samples per ray: max %.0f/255 over the whole picture (tolerance 2)" % d)
d_fine = maxdiff(fine, expected, away)
check(d_fine <= 2, "sampled at 4000: closed form (max %.2f/255)" % d_fine)

display.HybridSamplesPerRay = 16
coarse = shot("sampled-16")
d = float(np.abs(coarse - exact).max())
check(d > 6, "sampled at 16 samples per ray is visibly not the exact picture (max %.0f/255)" % d)

if failures:
    print("TestExactOpaque: %d failure(s)" % len(failures))
    sys.exit(1)
print("TestExactOpaque: ok")
