#!/usr/bin/env pvpython
"""One tetrahedron, one ray: what VTK's unstructured-grid ray integrators compute.

Run from the repository root with ParaView's Python and an X display:

    scripts/with-display.sh pvpython scripts/one_tet_integrators.py [--hybrid-render PATH]

The scene (the same as Testing/Cxx/TestVTKIntegratorConventions.cxx):

- one tetrahedron (1.5,0.3,-1) (-1.5,0.3,-1) (0.3,-1.5,1) (0.3,1.5,1), point scalar
  s = (z + 1) / 2 (0 at the bottom edge, 1 at the top edge, linear inside);
- an orthographic camera looking down -z at the origin with a tiny field of view (parallel
  scale 0.02, 51x51 pixels), so the centre pixel's ray is x = y = 0: it enters at z = 2/3
  (s = 5/6) and leaves at z = -2/3 (s = 1/6), length 4/3, and every pixel nearby sees the
  same ray;
- colour in RGB space, linear: c(s) = (s, 0.5, 1 - s); ScalarOpacityUnitDistance u = 0.5;
- three opacity set-ups:
    linear : a(s) = 0.2 + 0.6 s (points at s = 0 and 1, where the colour has its points);
    kink   : a(s) = 0 up to s = 0.5, then rising linearly to 0.8 at s = 1 (the shape of the
             project's opacity presets: zero below a threshold, then a ramp);
    kink+knot: the same opacity, and the colour function gets an extra point at s = 0.5 with
             the colour it already has there (so the colour map is unchanged).

For each set-up it prints the centre pixel (0..255) of vtkUnstructuredGridVolumeRayCastMapper
(Bunyk) and vtkUnstructuredGridVolumeZSweepMapper with the linear, partial pre-integration,
pre-integration and homogeneous integrators, next to

(a) the project's convention, integrated by brute force along the ray (1e5 steps):
    C = integral c(s) tau(s) exp(-integral tau) dt with tau(s) = a(s) / u;
(b) what VTK's linear integrator computes (read from its source, VTK 9.2): the same integral,
    but with c and a replaced by their linear interpolants through the knots
    K = {x of every colour-function point} + {x of the FIRST opacity point only}
        + {min and max of the data's scalar range}.
    The loop that should collect the opacity function's points stops after the first one
    (`if (function[0] == function_range[0]) break;`), so opacity points that are not also
    colour points are lost and the opacity is interpolated straight across them.
    Within each piece VTK evaluates the integral in closed form (Moreland and Angel 2004:
    c_f (1 - Psi) + c_b (Psi - zeta)); that formula is exact for linear c and tau, so (b) is
    just the integral over the interpolants. The partial pre-integration integrator builds
    the same knots (the loop was copied) and uses a tabulated Psi; the pre-integration
    integrator tabulates the partial pre-integration one (128 scalars x 256 lengths);
(h) what the homogeneous integrator computes: one constant segment with the scalar at the
    ray's entry into the cell, looked up in a 1024-entry table:
    c(x_i) (1 - exp(-a(x_i) L / u)), i = floor(1024 s_front), x_i = i / 1023.

VTK's mappers store colours as bytes by truncation, so their pixel is floor(255 C) (+-1).

With --hybrid-render PATH (default: build/bin/hybrid-render when it exists) it also renders
the tet with the project's mapper (4096 samples per ray, no early termination) and prints its
centre pixel.

Last, a side effect in colour spaces other than RGB: the linear integrator interpolates the
colour linearly in RGB between its knots, while the colour function interpolates in its own
space. For a two-point map (ParaView's Cool to Warm end colours) and a constant opacity it
calls the integrator directly on the same ray and prints it next to the exact integral.

With --mesh-check (needs hybrid-render) it then renders the Enzo-like mesh (--mesh-cells,
default 100000; camera mid-zoom, 256x256) with the project's "medium" preset written as a
colour-map file, once as it is and once with an extra colour point at the opacity's kink
(s = 0.1 of the range, with the colour the map has there), with our mapper and with VTK's
Bunyk + linear integrator, and prints the RMSE (0..255) of each picture against ours.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from vtkmodules.vtkCommonCore import vtkFloatArray, vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_TETRA, vtkPiecewiseFunction, vtkUnstructuredGrid
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOLegacy import vtkUnstructuredGridWriter
from vtkmodules.vtkRenderingCore import (
    vtkColorTransferFunction,
    vtkRenderer,
    vtkRenderWindow,
    vtkVolume,
    vtkVolumeProperty,
    vtkWindowToImageFilter,
)
from vtkmodules.vtkRenderingVolume import (
    vtkUnstructuredGridHomogeneousRayIntegrator,
    vtkUnstructuredGridLinearRayIntegrator,
    vtkUnstructuredGridPartialPreIntegration,
    vtkUnstructuredGridPreIntegration,
    vtkUnstructuredGridVolumeRayCastMapper,
    vtkUnstructuredGridVolumeZSweepMapper,
)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (OpenGL back end)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
from vtkmodules.util.numpy_support import vtk_to_numpy

# Positively oriented (ZSweep draws nothing for a negatively oriented tet; Bunyk does not care).
VERTICES = np.array([[1.5, 0.3, -1.0], [-1.5, 0.3, -1.0], [0.3, -1.5, 1.0], [0.3, 1.5, 1.0]])
SCALARS = (VERTICES[:, 2] + 1.0) / 2.0
UNIT = 0.5
S_FRONT, S_BACK, LENGTH = 5.0 / 6.0, 1.0 / 6.0, 4.0 / 3.0
SIZE = 51
PARALLEL_SCALE = 0.02

COLOR = [(0.0, 0.0, 0.5, 1.0), (1.0, 1.0, 0.5, 0.0)]
CASES = {
    "linear": (COLOR, [(0.0, 0.2), (1.0, 0.8)]),
    "kink": (COLOR, [(0.0, 0.0), (0.5, 0.0), (1.0, 0.8)]),
    "kink+knot": (COLOR[:1] + [(0.5, 0.5, 0.5, 0.5)] + COLOR[1:], [(0.0, 0.0), (0.5, 0.0), (1.0, 0.8)]),
}
INTEGRATORS = [
    ("linear", vtkUnstructuredGridLinearRayIntegrator),
    ("partial pre-int.", vtkUnstructuredGridPartialPreIntegration),
    ("pre-integration", vtkUnstructuredGridPreIntegration),
    ("homogeneous", vtkUnstructuredGridHomogeneousRayIntegrator),
]


def make_grid():
    pts = vtkPoints()
    for v in VERTICES:
        pts.InsertNextPoint(*v)
    g = vtkUnstructuredGrid()
    g.SetPoints(pts)
    g.InsertNextCell(VTK_TETRA, 4, [0, 1, 2, 3])
    s = vtkFloatArray()
    s.SetName("s")
    for v in SCALARS:
        s.InsertNextValue(v)
    g.GetPointData().SetScalars(s)
    return g


def make_property(color, opacity):
    c = vtkColorTransferFunction()  # RGB colour space (VTK's default)
    for x, r, g, b in color:
        c.AddRGBPoint(x, r, g, b)
    o = vtkPiecewiseFunction()
    for x, a in opacity:
        o.AddPoint(x, a)
    p = vtkVolumeProperty()
    p.SetColor(c)
    p.SetScalarOpacity(o)
    p.SetScalarOpacityUnitDistance(UNIT)
    return p


def centre_pixel(grid, prop, mapper):
    mapper.SetInputData(grid)
    vol = vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    ren = vtkRenderer()
    ren.SetBackground(0, 0, 0)
    ren.AddVolume(vol)
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(SIZE, SIZE)
    win.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()
    cam.SetParallelScale(PARALLEL_SCALE)
    cam.SetFocalPoint(0, 0, 0)
    cam.SetPosition(0, 0, 10)
    cam.SetViewUp(0, 1, 0)
    ren.ResetCameraClippingRange()
    win.Render()
    w2i = vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.ReadFrontBufferOff()
    w2i.Update()
    img = vtk_to_numpy(w2i.GetOutput().GetPointData().GetScalars()).reshape(SIZE, SIZE, -1)
    return img[SIZE // 2, SIZE // 2, :3].astype(int)


def integrate(color_of_s, tau_of_s, steps=100000):
    """Brute-force emission-absorption integral along the centre ray, front to back:
    midpoint rule, C = sum c tau exp(-depth) dt."""
    dt = LENGTH / steps
    t = (np.arange(steps) + 0.5) * dt
    s = S_FRONT + (S_BACK - S_FRONT) * t / LENGTH
    tau = tau_of_s(s)
    depth = np.cumsum(tau * dt) - 0.5 * tau * dt
    w = tau * np.exp(-depth) * dt
    return (color_of_s(s) * w[:, None]).sum(axis=0), 1.0 - np.exp(-(tau * dt).sum())


def piecewise(points, k):
    xs = [p[0] for p in points]
    ys = [p[k] for p in points]
    return lambda s: np.interp(s, xs, ys)


def convention(color, opacity):
    """(a): the documented convention with the transfer functions as given."""
    rgb = [piecewise(color, k) for k in (1, 2, 3)]
    return integrate(lambda s: np.stack([f(s) for f in rgb], axis=1), lambda s: piecewise(opacity, 1)(s) / UNIT)


def vtk_linear_formula(color, opacity):
    """(b): the same integral over VTK's knots (colour points, the first opacity point, the
    data range), colour and opacity interpolated linearly between them."""
    knots = sorted(set([p[0] for p in color] + [opacity[0][0], SCALARS.min(), SCALARS.max()]))
    a = piecewise(opacity, 1)
    rgb = [piecewise(color, k) for k in (1, 2, 3)]
    kc = [np.array([f(x) for x in knots]) for f in rgb]
    ka = np.array([a(x) for x in knots])
    return integrate(
        lambda s: np.stack([np.interp(s, knots, c) for c in kc], axis=1),
        lambda s: np.interp(s, knots, ka) / UNIT,
    )


def moreland_angel_closed_form(color, opacity):
    """(b) again, piece by piece with VTK's own closed form (Moreland and Angel):
    c_f (1 - Psi) + c_b (Psi - zeta), composited front to back. Psi is computed here as the
    segment's average transmittance with 1e4 steps, zeta = exp(-L (tau_f + tau_b) / 2)."""
    knots = sorted(set([p[0] for p in color] + [opacity[0][0], SCALARS.min(), SCALARS.max()]))
    a = piecewise(opacity, 1)
    rgb = [piecewise(color, k) for k in (1, 2, 3)]
    interp_c = lambda s: np.array([np.interp(s, knots, [f(x) for x in knots]) for f in rgb])
    interp_tau = lambda s: np.interp(s, knots, [a(x) for x in knots]) / UNIT
    # Split the ray where it crosses knots.
    cuts = [0.0, 1.0] + [(k - S_FRONT) / (S_BACK - S_FRONT) for k in knots if min(S_FRONT, S_BACK) < k < max(S_FRONT, S_BACK)]
    cuts = sorted(cuts)
    out = np.zeros(4)
    for f0, f1 in zip(cuts, cuts[1:]):
        d = LENGTH * (f1 - f0)
        sf, sb = S_FRONT + (S_BACK - S_FRONT) * f0, S_FRONT + (S_BACK - S_FRONT) * f1
        tf, tb = interp_tau(sf), interp_tau(sb)
        n = 10000
        x = (np.arange(n) + 0.5) / n
        psi = np.exp(-d * (tf * x + 0.5 * (tb - tf) * x * x)).mean()
        zeta = np.exp(-0.5 * d * (tf + tb))
        seg = interp_c(sf) * (1 - psi) + interp_c(sb) * (psi - zeta)
        out[:3] += (1 - out[3]) * seg
        out[3] += (1 - out[3]) * (1 - zeta)
    return out[:3], out[3]


def homogeneous_formula(color, opacity):
    """(h): one segment, constant at the entry scalar's table entry."""
    n = 1024
    i = min(int(n * (S_FRONT - SCALARS.min()) / (SCALARS.max() - SCALARS.min())), n - 1)
    x = SCALARS.min() + i * (SCALARS.max() - SCALARS.min()) / (n - 1)
    c = np.array([piecewise(color, k)(x) for k in (1, 2, 3)])
    alpha = 1 - np.exp(-piecewise(opacity, 1)(x) / UNIT * LENGTH)
    return c * alpha, alpha


def hybrid_pixel(exe, grid, color, opacity, workdir, name):
    vtk_file = os.path.join(workdir, "tet.vtk")
    if not os.path.exists(vtk_file):
        w = vtkUnstructuredGridWriter()
        w.SetFileName(vtk_file)
        w.SetInputData(grid)
        w.Write()
    cmap = os.path.join(workdir, name + ".json")
    with open(cmap, "w") as f:
        json.dump(
            [{"Name": name, "RGBPoints": [v for p in color for v in p], "Points": [v for x, a in opacity for v in (x, a, 0.5, 0.0)]}],
            f,
        )
    png = os.path.join(workdir, name + "-hybrid.png")
    cmd = [exe, "--input", vtk_file, "--colormap", cmap, "--unit-distance", str(UNIT),
           "--camera-position", "0,0,10", "--focal-point", "0,0,0", "--view-up", "0,1,0",
           "--parallel-scale", str(PARALLEL_SCALE), "--size", "%dx%d" % (SIZE, SIZE),
           "--samples", "4096", "--termination", "1", "--output", png]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    img = load_png(png).reshape(SIZE, SIZE, 3)
    return img[SIZE // 2, SIZE // 2].astype(int)


def load_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)


def mesh_check(exe, cells, workdir):
    """The project's medium preset (Apps/HvrColorMap.cxx), plain and with a colour knot at the
    opacity's kink: VTK's Bunyk + linear picture against ours."""
    colors = [(0.0, 0.0, 0.0, 0.016), (0.25, 0.341, 0.063, 0.431), (0.5, 0.737, 0.216, 0.329),
              (0.75, 0.976, 0.557, 0.035), (1.0, 0.988, 1.0, 0.643)]
    opacity = [(0.0, 0.0), (0.1, 0.0), (1.0, 0.3)]
    at = [np.interp(0.1, [c[0] for c in colors], [c[k] for c in colors]) for k in (1, 2, 3)]
    knot = sorted(colors + [(0.1, *at)])
    pngs = {}
    for name, cmap in (("medium", colors), ("medium-knot", knot)):
        path = os.path.join(workdir, name + ".json")
        with open(path, "w") as f:
            json.dump([{"Name": name, "RGBPoints": [v for p in cmap for v in p],
                        "Points": [v for x, a in opacity for v in (x, a, 0.5, 0.0)]}], f)
        for mapper in ("hybrid", "bunyk"):
            png = os.path.join(workdir, "mesh-%s-%s.png" % (name, mapper))
            subprocess.run([exe, "--dataset", "enzo", "--cells", str(cells), "--camera", "mid-zoom",
                            "--size", "256x256", "--colormap", path, "--mapper", mapper, "--output", png],
                           check=True, stdout=subprocess.DEVNULL)
            pngs[(name, mapper)] = load_png(png)
    ref = pngs[("medium", "hybrid")]
    print("\n== Enzo-like mesh, %d cells, mid-zoom, 256x256, medium preset (RMSE and mean signed "
          "difference against ours, 0..255); pictures in %s" % (cells, workdir))
    for key, img in pngs.items():
        d = img - ref
        print("  %-12s %-6s RMSE %6.2f  mean %+6.2f" % (key[0], key[1], np.sqrt((d * d).mean()), d.mean()))


def color_space_check():
    import array
    from vtkmodules.vtkCommonCore import vtkDoubleArray

    print("\n== colour spaces: 2-point map (0.23,0.30,0.75) -> (0.71,0.016,0.15), opacity 0.5, same ray")
    for space in ("RGB", "HSV", "Lab", "Diverging"):
        c = vtkColorTransferFunction()
        getattr(c, "SetColorSpaceTo" + space)()
        c.AddRGBPoint(0, 0.23, 0.30, 0.75)
        c.AddRGBPoint(1, 0.71, 0.016, 0.15)
        o = vtkPiecewiseFunction()
        o.AddPoint(0, 0.5)
        o.AddPoint(1, 0.5)
        p = vtkVolumeProperty()
        p.SetColor(c)
        p.SetScalarOpacity(o)
        p.SetScalarOpacityUnitDistance(UNIT)
        vol = vtkVolume()
        vol.SetProperty(p)
        rng = vtkDoubleArray()
        rng.InsertNextValue(0)
        rng.InsertNextValue(1)
        exact, _ = integrate(lambda s: np.array([c.GetColor(x) for x in s]), lambda s: 0.5 / UNIT + 0 * s, steps=20000)
        integ = vtkUnstructuredGridLinearRayIntegrator()
        integ.Initialize(vol, rng)
        arrays = []
        for v in (LENGTH, S_FRONT, S_BACK):
            a = vtkDoubleArray()
            a.InsertNextValue(v)
            arrays.append(a)
        out = array.array("f", [0, 0, 0, 0])
        integ.Integrate(arrays[0], arrays[1], arrays[2], out)
        print("  %-9s exact %s  VTK linear %s" % (space, fmt(255 * exact), fmt(255 * np.array(out[:3]))))


def fmt(c):
    return "(%s)" % ", ".join("%6.2f" % v for v in c)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    default_exe = os.path.join(here, "..", "build", "bin", "hybrid-render")
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--hybrid-render", default=default_exe if os.path.exists(default_exe) else None,
                   help="the project's hybrid-render, to render the tet with our mapper too (default: build/bin/hybrid-render if built)")
    p.add_argument("--no-zsweep", action="store_true", help="skip vtkUnstructuredGridVolumeZSweepMapper")
    p.add_argument("--mesh-check", action="store_true", help="also compare on the Enzo-like mesh (needs hybrid-render)")
    p.add_argument("--mesh-cells", type=int, default=100000, help="cells of the mesh for --mesh-check (default 100000)")
    args = p.parse_args()

    grid = make_grid()
    workdir = tempfile.mkdtemp(prefix="one-tet-")
    print("Centre pixel of one tet, ray s = %.4f -> %.4f, length %.4f, u = %.2f (RGB on 0..255)" % (S_FRONT, S_BACK, LENGTH, UNIT))
    for case, (color, opacity) in CASES.items():
        a, a_alpha = convention(color, opacity)
        b, b_alpha = vtk_linear_formula(color, opacity)
        bc, _ = moreland_angel_closed_form(color, opacity)
        h, _ = homogeneous_formula(color, opacity)
        print("\n== %s: colour points %s, opacity points %s" % (case, [x for x, *_ in color], opacity))
        print("  (a) convention, exact integral     %s  opacity %.4f" % (fmt(255 * a), a_alpha))
        print("  (b) VTK linear formula (knots)     %s  opacity %.4f" % (fmt(255 * b), b_alpha))
        print("      same, Moreland-Angel closed form %s" % fmt(255 * bc))
        print("      -> bytes floor(255 C)          %s" % (tuple(int(v) for v in np.floor(255 * b)),))
        print("  (h) homogeneous formula            %s  -> %s" % (fmt(255 * h), tuple(int(v) for v in np.floor(255 * h))))
        mappers = [("Bunyk", vtkUnstructuredGridVolumeRayCastMapper)]
        if not args.no_zsweep:
            mappers.append(("ZSweep", vtkUnstructuredGridVolumeZSweepMapper))
        for mname, mcls in mappers:
            for iname, icls in INTEGRATORS:
                m = mcls()
                m.SetRayIntegrator(icls())
                m.AutoAdjustSampleDistancesOff()
                m.SetImageSampleDistance(1.0)
                px = centre_pixel(grid, make_property(color, opacity), m)
                print("  %-6s + %-17s pixel %s" % (mname, iname, tuple(int(v) for v in px)))
        if args.hybrid_render:
            px = hybrid_pixel(args.hybrid_render, grid, color, opacity, workdir, case.replace("+", "-"))
            print("  Hybrid Volume (4096 samples/ray)   pixel %s" % (tuple(int(v) for v in px),))
    color_space_check()
    if args.mesh_check:
        if not args.hybrid_render:
            print("--mesh-check needs hybrid-render (build the project or pass --hybrid-render)", file=sys.stderr)
            return 2
        mesh_check(args.hybrid_render, args.mesh_cells, workdir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
