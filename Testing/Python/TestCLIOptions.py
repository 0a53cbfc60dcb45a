# hybrid-render's options checked by what they promise in the picture, not by the exit code:
#   study       --accuracy-study: the 32-sample row's errors are those of a direct --samples 32
#               float image against a direct --integration exact one (computed here in double);
#               the exact row has none, the auto row names its bound.
#   background  --background: the uncovered pixels (the empty corners) have the colour, and every
#               pixel is the float image blended over it (8-bit rounding: 2/255).
#   colormap    --colormap (a constant colour and opacity), --unit-distance and the explicit
#               orthographic camera (--camera-position, --focal-point, --view-up,
#               --parallel-scale) looking down z at the Enzo-like mesh's box [0, 1]^3: exactly
#               the pixels whose centres fall inside the box's square are covered, each ray
#               crosses length 1, so opacity = 1 - exp(-a / U) and colour = opacity x rgb, in
#               both integration modes (the sampled mode's samples all lie inside: exact too).
#   camera      --camera zoom-out|mid-zoom|zoom-in: with a constant opacity the covered pixels are
#               those whose rays meet the box, from the preset camera as README and
#               HvrCameraPresets.h define it (re-derived here; rays from vtkCamera's projection).
#               Exact integration: every chord through the box has some opacity (sampled, a
#               chord shorter than the sample spacing can fall between two samples).
#   tf          --tf most-dense|medium|most-light, exact integration: the presets differ only in
#               the opacity peak (1, 0.3, 0.05), so every pixel's optical depth -ln(1 - alpha)
#               is in the ratio of the peaks (20 and 6, within 0.5%).
# Float images are hybrid-render's --float-image (W x H x 4 float32, premultiplied RGBA, row 0
# at the bottom); PNGs are read with vtkPNGReader (row 0 at the bottom as well).
# Usage: pvpython TestCLIOptions.py HYBRID_RENDER OUTDIR CASE
import json
import math
import os
import re
import subprocess
import sys

import numpy as np
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkRenderingCore import vtkCamera
from vtkmodules.util.numpy_support import vtk_to_numpy

cli, out, case = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(out, exist_ok=True)
failures = []
MESH = ["--dataset", "enzo", "--cells", "3000"]  # 8^3 hexahedra = 3072 tets over [0, 1]^3


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def render(name, *args):
    """Runs hybrid-render; returns its stdout. A non-zero exit fails the test at once."""
    cmd = [cli] + [str(a) for a in args]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=240)
    if p.returncode != 0:
        sys.exit("FAIL: %s: exit %d\n%s\n%s\n%s" % (name, p.returncode, " ".join(cmd), p.stdout, p.stderr))
    return p.stdout


def floats(path, w, h):
    a = np.fromfile(path, dtype="<f4").astype(np.float64)
    assert a.size == w * h * 4, (path, a.size, w, h)
    return a.reshape(h, w, 4)


def png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).astype(np.int64)
    return a.reshape(h, w, -1)[:, :, :3]


def write_preset(path, rgb, opacity):
    """A ParaView preset: a constant colour and a constant opacity over the scalar range."""
    with open(path, "w") as f:
        json.dump([{"Name": "constant", "ColorSpace": "RGB",
                    "RGBPoints": [0] + list(rgb) + [1] + list(rgb),
                    "Points": [0, opacity, 0.5, 0, 1, opacity, 0.5, 0]}], f)


# ---- The orthographic view down z of the box [0, 1]^3.
W, H = 40, 30
ORTHO = ["--camera-position", "0.5,0.5,3", "--focal-point", "0.5,0.5,0.5", "--view-up", "0,1,0",
         "--parallel-scale", "0.7", "--size", "%dx%d" % (W, H)]


def ortho_box_mask():
    """Pixels whose centre lies inside the box's square: parallel scale 0.7 is half the view
    height in world units, the view width is that times W / H."""
    i = np.arange(W) + 0.5
    j = np.arange(H) + 0.5
    x = 0.5 + (2 * i / W - 1) * 0.7 * W / H
    y = 0.5 + (2 * j / H - 1) * 0.7
    return (y[:, None] > 0) & (y[:, None] < 1) & (x[None, :] > 0) & (x[None, :] < 1)


def case_colormap():
    rgb, a, unit = (0.2, 0.5, 0.9), 0.5, 0.4
    preset = os.path.join(out, "constant.json")
    write_preset(preset, rgb, a)
    inside = ortho_box_mask()
    expected_alpha = 1 - math.exp(-a * 1.0 / unit)
    for mode in (["--integration", "exact"], ["--samples", "16"]):
        tag = mode[1]
        raw = os.path.join(out, "colormap-%s.raw" % tag)
        render(tag, *MESH, *ORTHO, "--colormap", preset, "--unit-distance", unit, *mode,
               "--float-image", raw)
        img = floats(raw, W, H)
        alpha = img[:, :, 3]
        covered = alpha > 0
        check((covered == inside).all(),
              "%s: covered pixels are the box's square (%d covered, %d expected, %d differ)"
              % (tag, covered.sum(), inside.sum(), (covered != inside).sum()))
        err_a = np.abs(alpha[inside] - expected_alpha).max()
        check(err_a < 1e-5, "%s: opacity 1 - exp(-a/U) = %.6f on every covered pixel (largest error %.2e)"
              % (tag, expected_alpha, err_a))
        err_c = max(np.abs(img[:, :, c][inside] - rgb[c] * alpha[inside]).max() for c in range(3))
        check(err_c < 1e-5, "%s: colour = opacity x (%g, %g, %g) (largest error %.2e)" % ((tag,) + rgb + (err_c,)))


def case_background():
    bg = np.array([0.2, 0.6, 0.9])
    preset = os.path.join(out, "background-tf.json")
    write_preset(preset, (1.0, 0.4, 0.1), 0.2)
    raw, image = os.path.join(out, "background.raw"), os.path.join(out, "background.png")
    render("background", *MESH, *ORTHO, "--colormap", preset, "--unit-distance", 0.5,
           "--background", ",".join(str(c) for c in bg), "--float-image", raw, "--output", image)
    img, pic = floats(raw, W, H), png(image)
    uncovered = img[:, :, 3] == 0
    corners = [(0, 0), (0, W - 1), (H - 1, 0), (H - 1, W - 1)]
    check(all(uncovered[c] for c in corners), "the four corners are empty")
    bg8 = np.round(255 * bg)
    err_bg = np.abs(pic[uncovered] - bg8).max()
    check(err_bg <= 1, "every empty pixel (%d, corners included) has the background %s (largest "
          "difference %d/255)" % (uncovered.sum(), bg8.astype(int).tolist(), err_bg))
    blend = 255 * (img[:, :, :3] + (1 - img[:, :, 3:4]) * bg)
    err = np.abs(pic - blend).max()
    check(err <= 2, "every pixel is the float image over the background (largest difference "
          "%.2f/255, allowed 2: the image and the blend are rounded to 8 bits)" % err)


def preset_camera(name):
    """The camera presets as README/HvrCameraPresets.h define them for the bounds [0, 1]^3."""
    radius = 0.5 * math.sqrt(3.0)
    zoom_out = radius / math.sin(math.radians(15.0))
    d = np.array([0.35, 0.45, 1.0])
    d /= np.linalg.norm(d)
    focal, dist = np.array([0.5, 0.5, 0.5]), {"zoom-out": 1.0, "mid-zoom": 0.5, "zoom-in": 0.22}[name] * zoom_out
    if name == "zoom-in":
        focal = np.array([0.3, 0.35, 0.4])
    cam = vtkCamera()
    cam.SetFocalPoint(*focal)
    cam.SetPosition(*(focal + dist * d))
    cam.SetViewUp(0, 1, 0)
    cam.SetViewAngle(30)
    return cam


def box_mask(cam, w, h):
    """Pixels whose centre ray (VTK's projection for the aspect w / h, NDC 2 (i + 1/2) / w - 1)
    meets the box [0, 1]^3 in front of the eye (slab test), and the rays left undecided: those
    grazing it (a chord under 1e-4) or leaving it within 0.05 of the eye (near the clipping
    plane, which the test does not know)."""
    cam.SetClippingRange(0.01, 10)
    m = cam.GetCompositeProjectionTransformMatrix(w / h, -1, 1)
    P = np.array([[m.GetElement(r, c) for c in range(4)] for r in range(4)])
    ii, jj = np.meshgrid(np.arange(w), np.arange(h))
    ndc = np.stack([2 * (ii + 0.5) / w - 1, 2 * (jj + 0.5) / h - 1, np.ones((h, w)), np.ones((h, w))], -1)
    far = ndc.reshape(-1, 4) @ np.linalg.inv(P).T
    eye = np.array(cam.GetPosition())
    d = far[:, :3] / far[:, 3:4] - eye
    with np.errstate(divide="ignore", invalid="ignore"):
        t0, t1 = (0 - eye) / d, (1 - eye) / d
    t_in = np.nanmax(np.minimum(t0, t1), axis=1) * np.linalg.norm(d, axis=1)
    t_out = np.nanmin(np.maximum(t0, t1), axis=1) * np.linalg.norm(d, axis=1)
    chord = t_out - np.maximum(t_in, 0)
    hit = chord > 0
    undecided = (np.abs(chord) < 1e-4) | (hit & (t_out < 0.05))
    return hit.reshape(h, w), undecided.reshape(h, w)


def case_camera():
    w, h = 48, 40
    preset = os.path.join(out, "camera-tf.json")
    write_preset(preset, (0.9, 0.9, 0.9), 0.3)
    coverage = {}
    for name in ("zoom-out", "mid-zoom", "zoom-in"):
        raw = os.path.join(out, "camera-%s.raw" % name)
        render(name, *MESH, "--camera", name, "--colormap", preset, "--size", "%dx%d" % (w, h),
               "--integration", "exact", "--float-image", raw)
        covered = floats(raw, w, h)[:, :, 3] > 0
        expected, undecided = box_mask(preset_camera(name), w, h)
        wrong = (covered != expected) & ~undecided
        check(wrong.sum() == 0, "%s: the covered pixels are those whose rays meet the box from the preset "
              "camera (%d covered, %d expected, %d differ, %d on an edge left out)"
              % (name, covered.sum(), expected.sum(), wrong.sum(), undecided.sum()))
        coverage[name] = covered.mean()
    check(coverage["zoom-out"] < coverage["mid-zoom"] < coverage["zoom-in"] == 1.0,
          "coverage grows as the camera zooms in (%.3f, %.3f, %.3f)"
          % (coverage["zoom-out"], coverage["mid-zoom"], coverage["zoom-in"]))


def case_tf():
    w, h = 48, 40
    depth = {}
    for name in ("most-dense", "medium", "most-light"):
        raw = os.path.join(out, "tf-%s.raw" % name)
        render(name, *MESH, "--tf", name, "--integration", "exact", "--size", "%dx%d" % (w, h),
               "--float-image", raw)
        alpha = floats(raw, w, h)[:, :, 3]
        depth[name] = -np.log1p(-np.minimum(alpha, 1 - 1e-12))
    # Pixels where the lightest has some opacity and the densest is not close to opaque (early
    # ray termination at 0.999) or rounded to nothing.
    alpha_light = 1 - np.exp(-depth["most-light"])
    alpha_dense = 1 - np.exp(-depth["most-dense"])
    use = (alpha_light > 1e-3) & (alpha_dense < 0.99)
    check(use.sum() > 100, "%d pixels to compare (> 100)" % use.sum())
    for name, ratio in (("most-dense", 20.0), ("medium", 6.0)):
        r = depth[name][use] / depth["most-light"][use]
        err = np.abs(r / ratio - 1).max()
        check(err < 5e-3, "%s / most-light optical depth = %g on every pixel (range %.4f .. %.4f)"
              % (name, ratio, r.min(), r.max()))
    check((depth["most-dense"] >= depth["medium"]).all() and (depth["medium"] >= depth["most-light"]).all(),
          "denser presets are at least as opaque on every pixel")


def case_study():
    w, h = 48, 40
    scene = MESH[:2] + ["--cells", "5000", "--size", "%dx%d" % (w, h), "--threads", "2"]
    stats = os.path.join(out, "study.json")
    text = render("study", *scene, "--samples", "auto", "--accuracy-study", "exact,auto,32",
                  "--stats", stats)
    rows = {r["configuration"]: r for r in json.load(open(stats))["accuracy_study"]}
    ex, s32 = os.path.join(out, "study-exact.raw"), os.path.join(out, "study-32.raw")
    render("exact", *scene, "--integration", "exact", "--float-image", ex)
    render("32", *scene, "--samples", "32", "--float-image", s32)
    e, s = floats(ex, w, h).reshape(-1, 4), floats(s32, w, h).reshape(-1, 4)
    d = np.abs(s - e)
    rmse = math.sqrt((d ** 2).mean())
    largest = d.max()
    covered = (e[:, 3] > 0) | (s[:, 3] > 0)
    within = (d.max(axis=1)[covered] <= 0.5 / 255).mean()
    r = rows["32"]
    print("direct: rmse %.6f/255, largest %.6f/255, within %.4f; study: %.6f, %.6f, %.4f"
          % (255 * rmse, 255 * largest, within, 255 * r["rmse"], 255 * r["max_error"], r["within_target"]))
    check(r["samples_per_ray"] == 32, "the 32 row rendered %s samples per ray" % r["samples_per_ray"])
    check(rmse > 1e-4, "32 samples are not the exact integral (rmse %.3f/255)" % (255 * rmse))
    check(abs(r["rmse"] - rmse) <= 1e-3 * rmse and abs(r["max_error"] - largest) <= 1e-3 * largest,
          "the 32 row's rmse and largest error are those of the direct images (0.1%)")
    check(abs(r["within_target"] - within) <= 1.0 / covered.sum(),
          "the 32 row's share within the target is the direct images' (+- 1 pixel)")
    check(rows["exact"]["rmse"] == 0 and rows["exact"]["max_error"] == 0, "the exact row has no error")
    check(rows["auto"]["bound"] in ("target error", "minimum", "maximum") and rows["auto"]["samples_per_ray"] >= 16,
          "the auto row says what bounded its %s samples (%s)" % (rows["auto"]["samples_per_ray"], rows["auto"]["bound"]))
    line = re.search(r"^\s*32\s+32\s.*$", text, re.M)
    check(line is not None and ("%.3f" % (255 * rmse)) in line.group(0),
          "the printed table's 32 row shows the rmse %.3f/255: %s" % (255 * rmse, line.group(0) if line else text))


{"study": case_study, "background": case_background, "colormap": case_colormap,
 "camera": case_camera, "tf": case_tf}[case]()
if failures:
    sys.exit("TestCLIOptions %s: %d check(s) failed" % (case, len(failures)))
print("TestCLIOptions %s: ok" % case)
