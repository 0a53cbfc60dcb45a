# Python steps of the GUI test HybridVolumeGUI.xml, run inside the ParaView desktop
# application by the XML test script through its Python shell:
#   pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget  executeCommand  "..."
# The first such event exec()s this file (path in $HYBRID_VOLUME_GUI_STEPS); later events call
# hvg_step(NAME, ...). A step's exception is caught and logged (the Python shell would only
# print it, and ParaView's exit code ignores Python errors); "finish" writes the marker file
# $HYBRID_VOLUME_GUI_OUT/marker.txt only when every expected step passed, and the driver
# script (run-hybrid-volume-gui-test.sh) checks it.
#
# The GUI events do the interactive part (source menu, Apply, representation combo box,
# coloring combo box, opacity table of the Color Map Editor); these steps only do what the GUI
# cannot (NumberOfCells has no widget) or what must be fixed for a reproducible picture
# (view size, camera, background, colour map and the opacity function before the GUI edit),
# and they check the state the GUI events must have produced.
import json
import os
import traceback

import paraview.simple as ps

HVG_OUT = os.environ["HYBRID_VOLUME_GUI_OUT"]
HVG_SIZE = [400, 400]
HVG_BACKGROUND = [0.32, 0.34, 0.43]
# hybrid-render's inferno-like colour map, at fractions of the data range.
HVG_COLORS = [(0.0, 0.0, 0.0, 0.016), (0.25, 0.341, 0.063, 0.431), (0.5, 0.737, 0.216, 0.329),
              (0.75, 0.976, 0.557, 0.035), (1.0, 0.988, 1.0, 0.643)]
# Opacity before the GUI edit: transparent up to 10% of the range, then a ramp to 0.3.
# The XML edits row 2 / column 1 of the opacity table (the last point's opacity) to 0.9.
HVG_PEAK_BEFORE = 0.3
HVG_PEAK_AFTER = 0.9
# The edit must change at least this fraction of the pixels by more than 8/255.
HVG_MIN_CHANGED_FRACTION = 0.05
HVG_EXPECTED = ["cells", "representation", "setup", "after", "finish"]
hvg_done = []
hvg_failed = []


def _hvg_log(text):
    with open(os.path.join(HVG_OUT, "steps.log"), "a") as f:
        f.write(text.rstrip("\n") + "\n")


def _hvg_check(cond, what):
    if not cond:
        raise AssertionError(what)


def _hvg_objects():
    src = ps.GetActiveSource()
    view = ps.GetActiveViewOrCreate("RenderView")
    return src, view, ps.GetDisplayProperties(src, view)


def _hvg_range(src):
    lo, hi = src.PointData["density"].GetRange(0)
    return lo, (hi if hi > lo else lo + 1.0)


def _hvg_check_cells(src):
    # NumberOfCells is approximate (whole hexahedra, 6 tetrahedra each).
    cells = src.GetDataInformation().GetNumberOfCells()
    _hvg_check(src.NumberOfCells == 20000 and 18000 <= cells <= 22000,
               "Apply: %d cells (NumberOfCells %d), expected about 20000" % (cells, src.NumberOfCells))


def _hvg_screenshot(view, name):
    path = os.path.join(HVG_OUT, name)
    ps.Render(view)
    ps.SaveScreenshot(path, view, ImageResolution=HVG_SIZE, TransparentBackground=0)
    _hvg_check(os.path.getsize(path) > 0, "no screenshot %s" % path)
    return path


def _hvg_changed_fraction(path_a, path_b):
    import numpy
    from paraview.vtk.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader

    def load(path):
        reader = vtkPNGReader()
        reader.SetFileName(path)
        reader.Update()
        image = reader.GetOutput()
        pixels = vtk_to_numpy(image.GetPointData().GetScalars())
        return pixels.reshape(-1, pixels.shape[-1] if pixels.ndim > 1 else 1)[:, :3].astype(int)

    a, b = load(path_a), load(path_b)
    _hvg_check(a.shape == b.shape, "screenshots of different sizes")
    return float(numpy.mean(numpy.abs(a - b).max(axis=1) > 8))


def _hvg_statistics(display):
    display.UpdatePropertyInformation()
    return display.GetPropertyValue("HybridLastFrameStatistics") or ""


def _step_cells(n):
    # The source's NumberOfCells is an IdTypeVectorProperty, for which ParaView 5.11's
    # Properties panel makes no widget: set it here, before the GUI's Apply.
    src = ps.GetActiveSource()
    _hvg_check(src is not None and src.GetXMLName() == "EnzoLikeSource",
               "the active source is not the Enzo-like Mesh from the Sources menu: %r" % (src,))
    src.NumberOfCells = n


def _step_representation():
    src, view, display = _hvg_objects()
    _hvg_check_cells(src)
    _hvg_check(display.Representation == "Hybrid Volume",
               "representation combo box: %r" % display.Representation)
    _hvg_check(not display.ColorArrayName[1],
               "coloring combo box (Solid Color): %r" % list(display.ColorArrayName))


def _step_setup():
    src, view, display = _hvg_objects()
    # What the GUI events must have done: Apply, representation combo box, coloring combo box.
    _hvg_check_cells(src)
    _hvg_check(display.Representation == "Hybrid Volume",
               "representation combo box: %r" % display.Representation)
    _hvg_check(list(display.ColorArrayName) == ["POINTS", "density"],
               "coloring combo box: %r" % list(display.ColorArrayName))
    # A fixed picture: view size, no orientation axes, background, camera.
    # (paraview.simple's first Render() would reset the camera, as in a new pvpython session.)
    ps._DisableFirstRenderCameraReset()
    ps.GetLayout(view).PreviewMode = HVG_SIZE
    view.ViewSize = HVG_SIZE
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = HVG_BACKGROUND
    # The unit cube's centre from direction (0.35, 0.45, 1) with a 30 degree view angle, at
    # 3/4 of the distance of Examples/pvbatch/render_hybrid_volume.py's "zoom-out" camera.
    view.CameraFocalPoint = [0.5, 0.5, 0.5]
    view.CameraPosition = [1.2631, 1.4811, 2.6802]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraViewAngle = 30.0
    view.CameraParallelProjection = 0
    # A fixed colour map and opacity function (the ones of the colored array "density").
    lo, hi = _hvg_range(src)
    lut = ps.GetColorTransferFunction("density")
    _hvg_check(display.LookupTable.SMProxy == lut.SMProxy, "display not colored with density's map")
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RGBPoints = [v for f, r, g, b in HVG_COLORS for v in (lo + f * (hi - lo), r, g, b)]
    lut.ScalarRangeInitialized = 1
    pwf = ps.GetOpacityTransferFunction("density")
    pwf.Points = [lo, 0.0, 0.5, 0.0, lo + 0.1 * (hi - lo), 0.0, 0.5, 0.0,
                  hi, HVG_PEAK_BEFORE, 0.5, 0.0]
    pwf.ScalarRangeInitialized = 1
    display.SetScalarBarVisibility(view, False)
    display.HybridSamplesPerRay = 512
    _hvg_screenshot(view, "before.png")
    # The picture must come from the plugin's renderer: it reports each frame's statistics.
    stats = json.loads(_hvg_statistics(display) or "null")
    _hvg_check(isinstance(stats, dict) and stats,
               "the Hybrid Volume renderer reported no statistics: %r" % (stats,))
    _hvg_log("density range %.6g %.6g; renderer statistics: %s" % (lo, hi, ", ".join(sorted(stats)[:8])))


def _step_after():
    src, view, display = _hvg_objects()
    # What the GUI edit of the opacity table must have done.
    pwf = ps.GetOpacityTransferFunction("density")
    points = list(pwf.Points)
    _hvg_check(len(points) == 12, "opacity function has %d values, expected 3 points" % len(points))
    _hvg_check(abs(points[9] - HVG_PEAK_AFTER) < 1e-9,
               "opacity table edit: last point's opacity is %r, expected %r" % (points[9], HVG_PEAK_AFTER))
    _hvg_check(display.ScalarOpacityFunction.SMProxy == pwf.SMProxy,
               "the display does not use density's opacity function")
    _hvg_check(display.Representation == "Hybrid Volume", "representation changed: %r" % display.Representation)
    _hvg_screenshot(view, "after.png")
    _hvg_log("opacity points after the GUI edit: %s" % points)
    changed = _hvg_changed_fraction(os.path.join(HVG_OUT, "before.png"),
                                    os.path.join(HVG_OUT, "after.png"))
    _hvg_log("pixels changed by the opacity edit (> 8/255): %.1f%%" % (100.0 * changed))
    _hvg_check(changed >= HVG_MIN_CHANGED_FRACTION,
               "the opacity edit changed only %.2f%% of the pixels" % (100.0 * changed))


def _step_finish():
    missing = [s for s in HVG_EXPECTED[:-1] if s not in hvg_done]
    _hvg_check(not missing, "steps not passed: %s" % missing)
    _hvg_check(not hvg_failed, "failed steps: %s" % hvg_failed)
    with open(os.path.join(HVG_OUT, "marker.txt"), "w") as f:
        f.write("steps passed: %s\n" % " ".join(hvg_done + ["finish"]))


def hvg_step(name, *args):
    try:
        globals()["_step_" + name](*args)
        hvg_done.append(name)
        _hvg_log("ok %s" % name)
    except Exception:
        hvg_failed.append(name)
        _hvg_log("FAIL %s\n%s" % (name, traceback.format_exc()))
