# pvbatch: the "Hybrid Volume" representation's properties reach the picture.
#   - the type is offered for unstructured grids, multiblocks and partitioned collections of
#     them (which render the grid's picture), not for polydata;
#   - editing the opacity function, the colour map or ScalarOpacityUnitDistance (the Volume
#     representation's property, shared, or the Hybrid group's copy) changes the picture and
#     undoing the edit gives the first picture back exactly;
#   - Solid Color (no array) draws nothing and does not crash;
#   - interactive (LOD) renders use the interactive samples per ray, still renders the full;
#   - Mode reaches the renderer; the statistics proxy answers;
#   - Styling > Opacity scales the opacity function (0.5 changes the picture as a doubled
#     unit distance would, within 1/255: the same tables; 1 gives the first picture back
#     exactly; 0 draws nothing); Lighting > Specular and Use Separate Opacity Array are warned
#     about once each (not supported);
#   - the parallel-only settings say so in the panel (their group's label, documentation).
# Usage: pvbatch TestRepresentationProperties.py PLUGIN EXAMPLE_DIR OUTDIR
import os
import sys

plugin, example_dir, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
sys.path.insert(0, example_dir)
import render_hybrid_volume as R  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


W, H = 160, 140
view, display, src = R.main(["--plugin", plugin, "--cells", "20000", "--size", str(W), str(H),
                             "--samples", "200", "--camera", "mid-zoom"])
shot_id = [0]


def shot():
    shot_id[0] += 1
    path = os.path.join(out, "props-%02d.png" % shot_id[0])
    view.StillRender()
    SaveScreenshot(path, view, ImageResolution=[W, H], TransparentBackground=0)
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(int)[:, :3]


def maxdiff(a, b):
    """Max channel difference (0..255): the checks below ask for the same picture (0) or a
    changed one, which vtkRegressionTestImage's error (105/255 per channel free, shifts of 2
    pixels) cannot tell apart (see Testing/Cxx/HybridVolumeImageDiff.cxx)."""
    return int(abs(a - b).max())


base = shot()
background = (0.32 * 255, 0.34 * 255, 0.43 * 255)
lit = (abs(base - [round(c) for c in background]).max(axis=1) > 8).mean()
check(lit > 0.05, "the first picture shows the volume (%.1f%% of pixels lit)" % (100 * lit))

# Representation types.
check("Hybrid Volume" in display.Representation.Available, "offered for an unstructured grid")
group = GroupDatasets(Input=[src])
gd = Show(group, view)
check("Hybrid Volume" in gd.Representation.Available, "offered for a multiblock of unstructured grids")
Hide(group, view)
sphere = Sphere()
sd = Show(sphere, view)
check("Hybrid Volume" not in sd.Representation.Available, "not offered for polydata")
Hide(sphere, view)
check(maxdiff(shot(), base) == 0, "hiding the other displays gives the first picture back")

# Opacity function (the Color Map Editor edits this proxy).
pwf = GetOpacityTransferFunction("density")
saved = list(pwf.Points)
pts = list(saved)
pts[-3] = min(1.0, pts[-3] * 3)  # the top point's opacity
pwf.Points = pts
d = maxdiff(shot(), base)
check(d > 20, "raising the opacity function changes the picture (max %d/255)" % d)
pwf.Points = saved
check(maxdiff(shot(), base) == 0, "restoring the opacity function restores the picture")

# Colour map.
lut = GetColorTransferFunction("density")
saved_rgb = list(lut.RGBPoints)
rgb = list(saved_rgb)
for i in range(0, len(rgb), 4):
    rgb[i + 1], rgb[i + 3] = rgb[i + 3], rgb[i + 1]  # swap red and blue
lut.RGBPoints = rgb
d = maxdiff(shot(), base)
check(d > 20, "editing the colour map changes the picture (max %d/255)" % d)
lut.RGBPoints = saved_rgb
check(maxdiff(shot(), base) == 0, "restoring the colour map restores the picture")

# ScalarOpacityUnitDistance: the display's (shared with Volume) and the Hybrid group's copy.
unit = display.ScalarOpacityUnitDistance
display.ScalarOpacityUnitDistance = unit / 4
d = maxdiff(shot(), base)
check(d > 20, "ScalarOpacityUnitDistance / 4 changes the picture (max %d/255)" % d)
check(abs(display.HybridScalarOpacityUnitDistance - unit / 4) < 1e-12,
      "the Hybrid group's unit distance follows the display's")
display.ScalarOpacityUnitDistance = unit
check(maxdiff(shot(), base) == 0, "restoring ScalarOpacityUnitDistance restores the picture")
display.HybridScalarOpacityUnitDistance = unit / 4
d = maxdiff(shot(), base)
check(d > 20, "the Hybrid group's unit distance changes the picture (max %d/255)" % d)
display.HybridScalarOpacityUnitDistance = unit
check(maxdiff(shot(), base) == 0, "and restoring it restores the picture")

# Samples per ray and mode reach the renderer.
display.HybridSamplesPerRay = 50
shot()
st = R.last_frame_statistics()
check(st is not None and st["samples_per_ray"] == 50, "HybridSamplesPerRay reaches the renderer")
display.HybridAutomaticSamples = 1
shot()
st = R.last_frame_statistics()
check(st["samples_auto"] is not None and st["samples_per_ray"] != 50,
      "HybridAutomaticSamples reaches the renderer (%s samples, %s)" % (
          st["samples_per_ray"], st["samples_auto"] and st["samples_auto"]["bound"]))
display.HybridTargetError = 4.0
shot()
coarse = R.last_frame_statistics()
check(abs(coarse["samples_auto"]["target_error"] - 4.0 / 255) < 1e-9
      and coarse["samples_per_ray"] < st["samples_per_ray"],
      "HybridTargetError reaches it: fewer samples for 4/255 (%d < %d)" % (
          coarse["samples_per_ray"], st["samples_per_ray"]))
display.HybridTargetError = 0.5
display.HybridAutomaticSamples = 0
display.HybridSamplesPerRay = 200
display.HybridMode = "Object order"
shot()
st = R.last_frame_statistics()
check(st["mode"] == "object-order", "HybridMode reaches the renderer (%s)" % st["mode"])
display.HybridMode = "Hybrid"
check(maxdiff(shot(), base) == 0, "back to the first settings, the first picture")
table = R.last_frame_statistics(table=True)
check("samples" in table and "phase" in table, "the statistics table is available")

# Interactive (LOD) renders: fewer samples; still renders: all of them. The image reduction
# is off here, so that the samples do not follow a reduction chosen by the frame time
# (TestInteractive.py tests it).
view.LODThreshold = 0.0
display.HybridInteractiveSamplesPerRay = 40
display.HybridInteractiveImageReduction = 0
view.SMProxy.InteractiveRender()
st = R.last_frame_statistics()
check(st["samples_per_ray"] == 40, "an interactive render uses 40 samples (got %s)" % st["samples_per_ray"])
view.StillRender()
st = R.last_frame_statistics()
check(st["samples_per_ray"] == 200, "a still render uses 200 samples (got %s)" % st["samples_per_ray"])
display.HybridInteractiveImageReduction = 1

# Solid Color: nothing drawn, no crash; coloring again brings the picture back.
ColorBy(display, None)
empty = shot()
check(maxdiff(empty, [round(c) for c in background]) <= 1, "Solid Color draws nothing")
ColorBy(display, ("POINTS", "density"))
check(maxdiff(shot(), base) == 0, "coloring by density again gives the first picture")

# Styling > Opacity: a global scale of the opacity function.
check(display.Opacity == 1.0, "Opacity defaults to 1")
display.Opacity = 0.5
half = shot()
d = maxdiff(half, base)
check(d > 20, "Opacity 0.5 changes the picture (max %d/255)" % d)
display.Opacity = 1.0
display.ScalarOpacityUnitDistance = unit * 2
d = maxdiff(shot(), half)
check(d <= 1, "Opacity 0.5 is the opacity function halved: the unit distance doubled (max %d/255)" % d)
display.ScalarOpacityUnitDistance = unit
check(maxdiff(shot(), base) == 0, "Opacity 1 gives the first picture back exactly")
display.Opacity = 0.0
d = maxdiff(shot(), [round(c) for c in background])
check(d <= 1, "Opacity 0 draws nothing (max %d/255 from the background)" % d)
display.Opacity = 1.0

# Settings it does not honour are warned about once (on the rendering rank 0).
from vtkmodules.vtkCommonCore import vtkCommand  # noqa: E402

rep = display.GetClientSideObject().GetActiveRepresentation()
messages = []


class Catcher:
    def __call__(self, obj, event, data):
        messages.append(data)


catcher = Catcher()
catcher.CallDataType = 13  # VTK_STRING: the warning's text
observer = rep.AddObserver(vtkCommand.WarningEvent, catcher)
display.Specular = 0.5
shot()
shot()
check(len([m for m in messages if "Specular" in m]) == 1,
      "Specular above 0: one warning in two renders (%s)" % messages)
display.Specular = 0.0
messages.clear()
display.UseSeparateOpacityArray = 1
shot()
shot()
check(len([m for m in messages if "separate opacity array" in m]) == 1,
      "Use Separate Opacity Array: one warning in two renders (%s)" % messages)
display.UseSeparateOpacityArray = 0
check(maxdiff(shot(), base) == 0, "without them, the first picture")
rep.RemoveObserver(observer)

# Mode and the cell-size threshold do nothing on one process: the panel says so.
groups = [display.SMProxy.GetPropertyGroup(i) for i in range(display.SMProxy.GetNumberOfPropertyGroups())]
parallel = [g for g in groups if g.GetXMLLabel() and "no effect on one process" in g.GetXMLLabel()]
names = [parallel[0].GetProperty(i).GetXMLName() for i in range(parallel[0].GetNumberOfProperties())] if parallel else []
check(names == ["HybridMode", "HybridRedistribute", "HybridAutomaticThreshold", "HybridCellSizeThreshold"],
      "the group 'Hybrid Volume: Parallel (no effect on one process)' holds Mode, Redistribute and the thresholds (%s)" % names)
for name in ("HybridMode", "HybridRedistribute", "HybridAutomaticThreshold", "HybridCellSizeThreshold"):
    doc = display.GetProperty(name).SMProperty.GetDocumentation().GetDescription()
    check("no effect on one process" in " ".join(doc.split()), "%s's documentation says it (%r...)" % (name, doc[:40]))

# A partitioned dataset collection of the same mesh renders the same picture.
pdc = ConvertToPartitionedDataSetCollection(Input=src)
pd = Show(pdc, view)
check("Hybrid Volume" in pd.Representation.Available, "offered for a partitioned dataset collection")
pd.SetRepresentationType("Hybrid Volume")
ColorBy(pd, ("POINTS", "density"))
pd.ScalarOpacityUnitDistance = display.ScalarOpacityUnitDistance
pd.HybridSamplesPerRay = display.HybridSamplesPerRay
Hide(src, view)
d = maxdiff(shot(), base)
check(d == 0, "the partitioned collection gives the grid's picture (max %d/255)" % d)

if failures:
    print("TestRepresentationProperties: %d failure(s)" % len(failures))
    sys.exit(1)
print("TestRepresentationProperties: ok")
