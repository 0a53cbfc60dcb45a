# pvbatch: screenshots and animations saved at another resolution than the view's equal a
# direct render at that resolution (the view resized). ParaView renders such a screenshot in
# tiles of the view's size (or of a smaller view, for a ratio that is not an integer: a
# 160 x 120 view saved at 400 x 280 is rendered as 4 x 4 tiles of 100 x 70), each through
# the camera's window centre and a narrower view angle; the mapper used to ignore both and
# drew a mosaic of enlarged pictures.
#
# Cases: 2x and 3x the view size, a ratio that is not an integer (2.5 x 2.33, as 400 x 300 ->
# 1000 x 700), and SaveAnimation of 2 frames (a camera track) at 2x against direct renders of
# both frames. Each screenshot is also checked to have been rendered in tiles (the render
# window's tile scale while it rendered), so that the comparison tests what it should.
#
# Tolerance 1/255 (max channel difference). The rays of a tile and of the direct render are
# the same up to rounding; the samples along them are not: a tile's samples span the depth
# range of the cells that tile sees, so the two pictures are different Riemann sums of the
# same integrals, whose difference shrinks with the sample spacing. Measured on this close,
# steep-opacity view: at ParaView's default of 512 samples per ray max 2/255 (12-31 pixels
# of 77000-112000 above 1/255), at 2048 max 2/255 (1-2 pixels), at the 8192 used here max
# 1/255 everywhere. See TestCameraProjections.cxx.
# FXAA is off (ParaView applies it per rank and per tile, so it would smear tile seams), and
# so are the orientation axes (drawn per tile at the tile's scale).
#
# Usage: [mpiexec -n N] pvbatch TestScreenshotResolution.py PLUGIN EXAMPLE_DIR OUTDIR [CASES]
# CASES: comma-separated subset of 2x,3x,noninteger,animation (default: all).
import glob
import os
import sys

plugin, example_dir, out = sys.argv[1:4]
cases = sys.argv[4].split(",") if len(sys.argv) > 4 else ["2x", "3x", "noninteger", "animation"]
os.makedirs(out, exist_ok=True)
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

TOLERANCE = 1
W, H = 160, 120
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def read(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).astype(int)[:, :3].reshape(h, w, 3)


R.load_plugin(plugin)
src = R.EnzolikeMesh(NumberOfCells=20000)  # noqa: F405 (the plugin's source)
src.UpdatePipeline()
view = CreateView("RenderView")
view.ViewSize = [W, H]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.32, 0.34, 0.43]
view.UseFXAA = 0
display = Show(src, view)
display.SetRepresentationType("Hybrid Volume")
ColorBy(display, ("POINTS", "density"))
lo, hi = src.PointData["density"].GetRange(0)
lut = GetColorTransferFunction("density")
lut.RGBPoints = [v for f, r, g, b in R.COLORS for v in (lo + f * (hi - lo), r, g, b)]
lut.ScalarRangeInitialized = 1
pwf = GetOpacityTransferFunction("density")
pwf.Points = [lo, 0.05, 0.5, 0.0, hi, 1.0, 0.5, 0.0]
pwf.ScalarRangeInitialized = 1
display.HybridSamplesPerRay = 8192
R.apply_camera(view, src.GetDataInformation().GetBounds(), "zoom-in")
background = [round(c * 255) for c in view.Background]

# The largest tile scale the render window had while rendering (rank 0's window).
tiles = [1]


def _seen(obj, event):
    tiles[0] = max(tiles[0], max(view.GetRenderWindow().GetTileScale()))


view.GetRenderer().AddObserver("StartEvent", _seen)


def screenshot(path, resolution, view_size):
    """Saves a screenshot at resolution from a view of view_size; returns (pixels, tiles)."""
    view.ViewSize = list(view_size)
    Render(view)
    tiles[0] = 1
    SaveScreenshot(path, view, ImageResolution=list(resolution), TransparentBackground=0)
    used = tiles[0]
    view.ViewSize = [W, H]
    return read(path), used


def lit(img):
    return (abs(img - background).max(axis=2) > 8).mean()


def compare(name, got, expected):
    same_size = got.shape == expected.shape
    d = int(abs(got - expected).max()) if same_size else -1
    n = int((abs(got - expected).max(axis=2) > 0).sum()) if same_size else -1
    over = int((abs(got - expected).max(axis=2) > 1).sum()) if same_size else -1
    check(same_size and d <= TOLERANCE and lit(expected) > 0.2,
          "%s: %d x %d, max channel difference %d/255 (tolerance %d), %d pixels differ, %d by more "
          "than 1, %.0f%% lit" % (name, expected.shape[1], expected.shape[0], d, TOLERANCE, n, over,
                                  100 * lit(expected)))


resolutions = {"2x": (2 * W, 2 * H), "3x": (3 * W, 3 * H), "noninteger": (400, 280)}
for case in cases:
    if case not in resolutions:
        continue
    res = resolutions[case]
    shot, used = screenshot(os.path.join(out, "shot-%s.png" % case), res, (W, H))
    direct, direct_tiles = screenshot(os.path.join(out, "direct-%s.png" % case), res, res)
    check(used > 1 and direct_tiles == 1,
          "%s: the screenshot was rendered in tiles (tile scale %d), the direct render not (%d)"
          % (case, used, direct_tiles))
    compare("SaveScreenshot %s (%d x %d from %d x %d)" % (case, res[0], res[1], W, H), shot, direct)

if "animation" in cases:
    res = (2 * W, 2 * H)
    scene = GetAnimationScene()
    scene.PlayMode = "Sequence"
    scene.NumberOfFrames = 2
    scene.StartTime = 0
    scene.EndTime = 1
    track = GetCameraTrack(view)
    track.Mode = "Interpolate Camera"
    keys = []
    for t, dolly in ((0.0, 1.0), (1.0, 0.8)):
        k = CameraKeyFrame()
        k.KeyTime = t
        k.FocalPoint = list(view.CameraFocalPoint)
        k.Position = [f + dolly * (p - f) for p, f in zip(view.CameraPosition, view.CameraFocalPoint)]
        k.ViewUp = list(view.CameraViewUp)
        k.ViewAngle = view.CameraViewAngle
        keys.append(k)
    track.KeyFrames = keys
    base = os.path.join(out, "animation.png")
    for old in glob.glob(os.path.join(out, "animation*.png")):
        os.remove(old)
    view.ViewSize = [W, H]
    tiles[0] = 1
    SaveAnimation(base, view, ImageResolution=list(res), FrameWindow=[0, 1], TransparentBackground=0)
    used = tiles[0]
    frames = sorted(glob.glob(os.path.join(out, "animation.*.png")))
    check(len(frames) == 2 and used > 1,
          "SaveAnimation wrote 2 frames (%d) rendered in tiles (tile scale %d)" % (len(frames), used))
    pictures = []
    for i, path in enumerate(frames):
        scene.AnimationTime = float(i)
        direct, _ = screenshot(os.path.join(out, "animation-direct-%d.png" % i), res, res)
        got = read(path)
        pictures.append(got)
        compare("SaveAnimation frame %d (%d x %d from %d x %d)" % (i, res[0], res[1], W, H), got, direct)
    if len(pictures) == 2:
        d = int(abs(pictures[0] - pictures[1]).max())
        check(d > 20, "the two frames differ (max %d/255): the camera track reached the renderer" % d)

if failures:
    print("TestScreenshotResolution: %d failure(s)" % len(failures))
    sys.exit(1)
print("TestScreenshotResolution: ok")
