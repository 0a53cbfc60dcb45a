# Per-pixel colour of a whole frame of the Enzo-like scene against an independent integration
# written here, not against stored pictures of the renderer.
#
# The scene: the plugin's Enzo-like mesh (6000 tetrahedra over [0, 1]^3, point array "density")
# written to a .vtu, a perspective camera outside the box that sees all of it with empty
# corners, a ParaView colour-map preset with absolute positions (RGB, linear, midpoint 0.5,
# sharpness 0: piecewise linear in the scalar), --unit-distance U, no early ray termination.
# hybrid-render renders it in exact integration (--float-image) and sampled at S samples per
# ray, and a PNG over a background.
#
# The reference (numpy, double): for every pixel the ray from the eye through the pixel centre
# (vtkCamera's projection for the aspect W/H, NDC 2 (i + 0.5) / W - 1), its interval in every
# tetrahedron from the tetrahedron's barycentric coordinates along the ray (each linear in t:
# inside where all four are >= 0), the scalar at any t by barycentric interpolation of the
# vertex scalars; the transfer function from the preset's control points (np.interp), the
# attenuation tau = opacity / U (VTK's convention, HvrTransferFunction.h); the emission-
# absorption integral C = int c tau T dt, alpha = 1 - T(end), marched front to back with
# FINE steps per ray (each step composited exactly for its midpoint values: alpha_k =
# 1 - exp(-tau_k h)). Its own error is estimated by halving the steps.
#
# Assertions:
#  * exact mode: every channel (premultiplied r, g, b and alpha) of every pixel within
#    EXACT_TOL of the reference (the closed form in double against a converged midpoint sum;
#    the slack is the renderer's float storage of points, scalars and partials);
#  * sampled mode: the renderer's samples are the midpoint rule on its depth grid (samples at
#    view depths z0 + (k + 1/2) dz, dz = (z1 - z0) / S, [z0, z1] its statistics'
#    depth_range; along a ray of direction d and view direction v at t = z / (d.v), each standing
#    for a length L = dz / (d.v): alpha_k = 1 - exp(-tau L)); the same sum computed here
#    from the mesh must match within SAMPLED_TOL (the slack also covers the 4096-entry table
#    the sampled mode interpolates instead of the control points);
#  * and the sampled picture is within its discretisation bound of the reference: the sum is the
#    exact integral of tau and c held constant on each sample's length L, so (with E = int
#    |tau - tau~| dt <= L V(tau), V the total variation of tau along the ray, jumps at the mesh
#    boundary included) |alpha - alpha~| <= E and |C - C~| <= L tau_max V(c) + c_max E (3 + E)
#    per channel; V is taken from the fine steps, times 1.05. Derivation: C - C~ =
#    int (c - c~) tau T + int c~ (tau T - tau~ T~); on a sample's length |c - c~| <= V(c) there
#    and int tau T <= tau_max L, which gives the first term; |T - T~| <= max(T, T~) E,
#    int tau~ T~ <= 1 and int tau~ T <= 1 + E bound the second by c_max (E + E (2 + E));
#    alpha = 1 - T(end) moves by at most |T - T~| <= E;
#  * the PNG is the reference blended over the background within 2/255 (8-bit rounding of the
#    image and of the blend) plus the exact tolerance.
# Usage: pvpython TestEnzoBruteForce.py HYBRID_RENDER PLUGIN OUTDIR
import json
import math
import os
import subprocess
import sys

import numpy as np
from paraview import servermanager
from paraview.simple import LoadPlugin
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
from vtkmodules.vtkRenderingCore import vtkCamera

cli, plugin, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
W, H = 64, 48
EYE, FOCAL, UP, ANGLE = (1.9, 1.45, 2.7), (0.5, 0.45, 0.5), (0, 1, 0), 30.0
UNIT = 0.1
S = 256
FINE = 20000  # reference steps per ray over the ray's extent in the mesh
EXACT_TOL = 2e-5  # 0.005/255; measured 7.9e-7
SAMPLED_TOL = 5e-5  # 0.013/255; measured 5.5e-6
BACKGROUND = (0.15, 0.1, 0.05)
failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


# ---- The mesh: the plugin's source, written to a file that hybrid-render reads.
LoadPlugin(plugin, ns=globals())
src = EnzolikeMesh(NumberOfCells=6000)  # noqa: F821 (the plugin's constructor)
grid = servermanager.Fetch(src)
mesh = os.path.join(out, "enzo.vtu")
w = vtkXMLUnstructuredGridWriter()
w.SetFileName(mesh)
w.SetInputData(grid)
assert w.Write() == 1
pts = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
scal = vtk_to_numpy(grid.GetPointData().GetArray("density")).astype(np.float64)
conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
assert all(grid.GetCellType(c) == 10 for c in range(grid.GetNumberOfCells()))
print("mesh: %d tetrahedra, %d points, density %.4f .. %.4f" % (len(conn), len(pts), scal.min(), scal.max()))

# ---- The transfer function: control points at absolute scalars (not all in [0, 1], so that
# hybrid-render does not rescale them).
lo, hi = float(np.float32(scal.min())), float(np.float32(scal.max()))
assert hi > 1
fr = [0.0, 0.1, 0.3, 0.6, 1.0]
tf_x = np.array([lo + f * (hi - lo) for f in fr])
tf_rgb = np.array([(0.1, 0.2, 0.8), (0.2, 0.7, 0.6), (0.9, 0.3, 0.1), (1.0, 0.8, 0.2), (1.0, 1.0, 0.9)])
tf_a = np.array([0.0, 0.08, 0.3, 0.6, 0.9])
preset = os.path.join(out, "tf.json")
with open(preset, "w") as f:
    json.dump([{"Name": "brute-force", "ColorSpace": "RGB",
                "RGBPoints": [v for x, c in zip(tf_x, tf_rgb) for v in (x, *c)],
                "Points": [v for x, a in zip(tf_x, tf_a) for v in (x, a, 0.5, 0.0)]}], f)


def transfer(s):
    """(r, g, b, tau) at scalars s (any shape): the preset's piecewise-linear functions, clamped."""
    rgb = np.stack([np.interp(s, tf_x, tf_rgb[:, c]) for c in range(3)], axis=-1)
    return rgb, np.interp(s, tf_x, tf_a) / UNIT


# ---- The renderer.
def render(tag, *args):
    cmd = [cli, "--input", mesh, "--array", "density", "--colormap", preset, "--unit-distance",
           str(UNIT), "--camera-position", ",".join(map(str, EYE)), "--focal-point",
           ",".join(map(str, FOCAL)), "--view-up", ",".join(map(str, UP)), "--view-angle", str(ANGLE),
           "--size", "%dx%d" % (W, H), "--termination", "1", "--threads", "2"] + [str(a) for a in args]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    if p.returncode != 0:
        sys.exit("FAIL: %s: exit %d\n%s\n%s" % (tag, p.returncode, p.stdout, p.stderr))


def floats(path):
    a = np.fromfile(path, dtype="<f4").astype(np.float64)
    assert a.size == W * H * 4, (path, a.size)
    return a.reshape(H, W, 4)


render("exact", "--integration", "exact", "--float-image", os.path.join(out, "exact.raw"),
       "--output", os.path.join(out, "exact.png"), "--background", ",".join(map(str, BACKGROUND)))
render("sampled", "--samples", S, "--float-image", os.path.join(out, "sampled.raw"),
       "--stats", os.path.join(out, "sampled.json"))
exact_img, sampled_img = floats(os.path.join(out, "exact.raw")), floats(os.path.join(out, "sampled.raw"))
z0, z1 = json.load(open(os.path.join(out, "sampled.json")))["depth_range"]
dz = (z1 - z0) / S

# ---- Rays through the pixel centres, from VTK's camera.
cam = vtkCamera()
cam.SetPosition(*EYE)
cam.SetFocalPoint(*FOCAL)
cam.SetViewUp(*UP)
cam.SetViewAngle(ANGLE)
cam.SetClippingRange(0.1, 10)
m = cam.GetCompositeProjectionTransformMatrix(W / H, -1, 1)
P = np.array([[m.GetElement(r, c) for c in range(4)] for r in range(4)])
Pinv = np.linalg.inv(P)
eye = np.array(EYE)
view = np.array(FOCAL) - eye
view /= np.linalg.norm(view)
ii, jj = np.meshgrid(np.arange(W), np.arange(H))
ndc = np.stack([2 * (ii + 0.5) / W - 1, 2 * (jj + 0.5) / H - 1, np.ones_like(ii, float),
                np.ones_like(ii, float)], axis=-1).reshape(-1, 4)
far = ndc @ Pinv.T
far = far[:, :3] / far[:, 3:4]
dirs = far - eye
dirs /= np.linalg.norm(dirs, axis=1)[:, None]
# The mesh's view-depth range bounds the renderer's (its visible cells' range).
depths = (pts - eye) @ view
check(z0 >= depths.min() - 1e-6 and z1 <= depths.max() + 1e-6,
      "the sampled depth range [%.6f, %.6f] lies within the mesh's [%.6f, %.6f]" % (z0, z1, depths.min(), depths.max()))

# ---- Barycentric coordinates along a ray: lambda(t) = B0 + t B1 per tetrahedron.
v = pts[conn]  # (n, 4, 3)
M = np.stack([v[:, 0] - v[:, 3], v[:, 1] - v[:, 3], v[:, 2] - v[:, 3]], axis=2)  # columns
Minv = np.linalg.inv(M)
tet_s = scal[conn]  # (n, 4)


def hits(d):
    """Per tetrahedron that the ray eye + t d crosses: [t_in, t_out] and the barycentric
    coordinates' affine functions (a, b) with lambda(t) = a + t b."""
    a3 = np.einsum("nij,nj->ni", Minv, eye - v[:, 3])
    b3 = np.einsum("nij,j->ni", Minv, d)
    a = np.concatenate([a3, 1 - a3.sum(1, keepdims=True)], axis=1)
    b = np.concatenate([b3, -b3.sum(1, keepdims=True)], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -a / b
    t_in = np.where(b > 0, t, -np.inf).max(axis=1)
    t_out = np.where(b < 0, t, np.inf).min(axis=1)
    # b == 0: the coordinate is constant along the ray; outside if negative.
    ok = ~((b == 0) & (a < 0)).any(axis=1)
    t_in = np.maximum(t_in, 0)
    keep = ok & (t_out > t_in)
    order = np.argsort(t_in[keep])
    idx = np.nonzero(keep)[0][order]
    return t_in[idx], t_out[idx], a[idx], b[idx], idx


def scalar_at(t, t_in, t_out, a, b, idx):
    """Scalars at the increasing positions t (np.nan outside the mesh)."""
    k = np.searchsorted(t_in, t, side="right") - 1
    inside = (k >= 0) & (t < t_out[np.maximum(k, 0)])
    kk = np.maximum(k, 0)
    lam = a[kk] + t[:, None] * b[kk]
    s = (lam * tet_s[idx[kk]]).sum(axis=1)
    return np.where(inside, s, np.nan)


def composite(s, length):
    """Front-to-back composite of samples of scalars s (nan: no sample), each standing for a
    piece of the given length: premultiplied (r, g, b, alpha)."""
    on = ~np.isnan(s)
    rgb, tau = transfer(np.where(on, s, lo))
    alpha = np.where(on, -np.expm1(-tau * length), 0.0)
    trans = np.concatenate([[1.0], np.cumprod(1 - alpha)[:-1]])
    wgt = trans * alpha
    return np.array([(wgt * rgb[:, c]).sum() for c in range(3)] + [1 - np.prod(1 - alpha)])


def variation(s, n_on):
    """Total variation of tau and of each colour channel along the fine samples (tau = 0
    outside the mesh; colour variation inside only)."""
    on = ~np.isnan(s)
    rgb, tau = transfer(np.where(on, s, lo))
    tau = np.where(on, tau, 0.0)
    v_tau = np.abs(np.diff(np.concatenate([[0.0], tau, [0.0]]))).sum()
    both = on[1:] & on[:-1]
    v_c = np.array([np.abs(np.diff(rgb[:, c]))[both].sum() for c in range(3)])
    return v_tau, v_c, tau.max() if n_on else 0.0


ref = np.zeros((W * H, 4))
ref_half = np.zeros((W * H, 4))
midpoint = np.zeros((W * H, 4))
bound = np.zeros((W * H, 4))
for r in range(W * H):
    d = dirs[r]
    t_in, t_out, a, b, idx = hits(d)
    if len(idx) == 0:
        continue
    t0, t1 = t_in[0], t_out.max()
    for steps, dest in ((FINE, ref), (FINE // 2, ref_half)):
        h = (t1 - t0) / steps
        t = t0 + (np.arange(steps) + 0.5) * h
        s = scalar_at(t, t_in, t_out, a, b, idx)
        dest[r] = composite(s, h)
        if steps == FINE:
            v_tau, v_c, tau_max = variation(s, (~np.isnan(s)).sum())
    cosine = d @ view
    L = dz / cosine
    k = np.arange(S)
    tk = (z0 + (k + 0.5) * dz) / cosine
    midpoint[r] = composite(scalar_at(tk, t_in, t_out, a, b, idx), L)
    E = 1.05 * L * v_tau
    bound[r, :3] = 1.05 * L * tau_max * v_c + tf_rgb.max() * E * (3 + E)
    bound[r, 3] = E

ref = ref.reshape(H, W, 4)
ref_half = ref_half.reshape(H, W, 4)
midpoint = midpoint.reshape(H, W, 4)
bound = bound.reshape(H, W, 4)
covered = ref[:, :, 3] > 0
own = np.abs(ref - ref_half).max()
print("reference: %d of %d pixels covered, alpha up to %.3f; its own error (%d vs %d steps) %.2e"
      % (covered.sum(), W * H, ref[:, :, 3].max(), FINE, FINE // 2, own))
check(own < EXACT_TOL / 10, "the reference is converged (%.2e < %.0e)" % (own, EXACT_TOL / 10))
check(covered.mean() > 0.3 and not covered[0, 0] and not covered[-1, -1],
      "the frame has the mesh (%.0f%% covered) and empty corners" % (100 * covered.mean()))
err_exact = np.abs(exact_img - ref).max()
check(err_exact <= EXACT_TOL, "exact mode vs the reference: largest channel error %.2e (%.3f/255), "
      "tolerance %.0e" % (err_exact, 255 * err_exact, EXACT_TOL))
err_mid = np.abs(sampled_img - midpoint).max()
check(err_mid <= SAMPLED_TOL, "sampled mode (S %d) vs the midpoint rule on its depth grid: largest "
      "channel error %.2e (%.3f/255), tolerance %.0e" % (S, err_mid, 255 * err_mid, SAMPLED_TOL))
disc = np.abs(sampled_img - ref)
over = disc > bound + SAMPLED_TOL
check(not over.any(), "sampled mode vs the reference within the discretisation bound on every channel "
      "(largest error %.2e, largest bound %.2e, %d channels over)" % (disc.max(), bound.max(), over.sum()))
print("sampled mode's discretisation error: largest %.4f/255, rmse %.4f/255"
      % (255 * disc.max(), 255 * math.sqrt((disc ** 2).mean())))
r = vtkPNGReader()
r.SetFileName(os.path.join(out, "exact.png"))
r.Update()
pic = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).reshape(H, W, -1)[:, :, :3].astype(float)
blend = 255 * (ref[:, :, :3] + (1 - ref[:, :, 3:4]) * np.array(BACKGROUND))
err_png = np.abs(pic - blend).max()
check(err_png <= 2 + 255 * EXACT_TOL, "the PNG is the reference over the background: largest difference "
      "%.2f/255 (allowed %.2f)" % (err_png, 2 + 255 * EXACT_TOL))
if failures:
    sys.exit("TestEnzoBruteForce: %d check(s) failed" % len(failures))
print("TestEnzoBruteForce: ok")
