#!/usr/bin/env pvpython
"""Writes a tetrahedral mesh of large cells: a refined sphere in a box (scene C of
docs/BENCHMARK-SPEED.md).

    pvpython scripts/make_large_cell_mesh.py --output large-cells.vtu [--tets 64000]

The mesh is the Delaunay tetrahedralization (vtkDelaunay3D) of a graded point set in the box
[-1, 1]^3 around a sphere of radius --radius at the origin:

- the target spacing is h(d) = scale * min(surface spacing + grading * d, max spacing), d the
  distance to the sphere's surface, so the cells are small at the sphere and grow away from it;
- one point per leaf of an octree of the box whose leaves are about h across (a leaf of size s
  is split while s > h at its point nearest the sphere), placed at the leaf's centre plus a
  seeded random offset of up to --jitter of its size (well spaced: no two points closer than
  (1 - 2 jitter) of the smaller leaf, so no tiny cells beside large ones);
- the leaves' faces, edges and corners on the box's boundary get points of their own (the box
  is the convex hull, fully covered by tetrahedra), and the sphere's surface a Fibonacci lattice
  of spacing h0 = scale * surface spacing (the octree points within h0 / 2 of it are dropped);
- the scale is found by bisection on the point count, then corrected with the measured number
  of tetrahedra per point, until the mesh has --tets tetrahedra within 3%; the size function's
  options are the shape of the grading, the scale sets the cell count.

The point scalar "field" is the distance to the sphere's surface plus a smooth wave,
--wave * sin(k x) sin(k y) sin(k z) with k = --wave-number * pi: smooth (linear in each
tetrahedron once interpolated), lowest at the sphere. Written as a binary .vtu with inline
data (appended data would read as well).

The run checks the cells (all tetrahedra, positive volumes, the box's volume covered, the
smallest volume relative to the cell's longest edge) and prints them; it exits 1 if a check
fails. The same options and seed give the same file.
"""

import argparse
import json
import math
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_TETRA, vtkCellArray, vtkPolyData, vtkUnstructuredGrid
from vtkmodules.vtkFiltersCore import vtkDelaunay3D
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

BOX = 1.0  # half width of the box
TETS_PER_POINT_GUESS = 6.3  # Delaunay tetrahedra per point of a well-spaced set (corrected)


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="make_large_cell_mesh.py",
        description="Tetrahedral mesh of a refined sphere in the box [-1,1]^3, cells graded from "
        "small at the sphere to large at the box, with a smooth point scalar 'field'.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--output", "-o", required=True, help="output .vtu (binary, inline data)")
    p.add_argument("--tets", type=int, default=64000, help="wanted number of tetrahedra (within ~3%%)")
    p.add_argument("--radius", type=float, default=0.35, help="sphere radius (box half width 1)")
    p.add_argument("--surface-spacing", type=float, default=0.03,
                   help="size function: spacing at the sphere (before scaling to --tets)")
    p.add_argument("--grading", type=float, default=0.6,
                   help="size function: growth of the spacing per unit distance from the sphere "
                   "(before scaling; 0: uniform)")
    p.add_argument("--max-spacing", type=float, default=0.5,
                   help="size function: the largest spacing (before scaling)")
    p.add_argument("--jitter", type=float, default=0.3,
                   help="random offset of a point from its leaf centre, fraction of the leaf (< 0.5)")
    p.add_argument("--wave", type=float, default=0.15, help="amplitude of the field's wave")
    p.add_argument("--wave-number", type=float, default=1.5, help="the wave's k / pi")
    p.add_argument("--seed", type=int, default=1, help="random seed")
    p.add_argument("--info", metavar="FILE.json", default=None,
                   help="also write the parameters and the checks as JSON")
    args = p.parse_args(argv)
    if args.tets < 100:
        p.error("--tets: at least 100")
    if not 0 < args.radius < BOX:
        p.error("--radius: in (0, 1)")
    if not 0 <= args.jitter < 0.5:
        p.error("--jitter: in [0, 0.5)")
    if args.grading < 0 or args.max_spacing <= 0 or args.surface_spacing <= 0:
        p.error("--grading must be >= 0, --surface-spacing and --max-spacing > 0")
    return args


# --------------------------------------------------------------------------------------------
# Point set


def sphere_distance(p, radius):
    return np.abs(np.linalg.norm(p, axis=-1) - radius)


def spacing(d, scale, args):
    """Target spacing at distance d from the sphere: the size function
    min(surface spacing + grading d, max spacing), times the scale that sets the cell count."""
    return scale * np.minimum(args.surface_spacing + args.grading * d, args.max_spacing)


def octree_leaves(scale, args):
    """Centres and sizes of the leaves of the octree of [-BOX, BOX]^3 refined to spacing()."""
    centres = np.zeros((1, 3))
    size = 2.0 * BOX
    out_c, out_s = [], []
    while len(centres):
        # The point of the cube nearest the sphere is at most half a diagonal from the centre.
        d = np.maximum(sphere_distance(centres, args.radius) - size * math.sqrt(3) / 2, 0.0)
        split = size > spacing(d, scale, args)
        out_c.append(centres[~split])
        out_s.append(np.full(int((~split).sum()), size))
        parents = centres[split]
        size /= 2
        offs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * (size / 2)
        centres = (parents[:, None, :] + offs[None, :, :]).reshape(-1, 3)
        if size < 1e-4:
            raise RuntimeError("octree refinement does not end (scale %g)" % scale)
    return np.concatenate(out_c), np.concatenate(out_s)


def fibonacci_sphere(n, radius, rng, jitter):
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    phi = i * math.pi * (3 - math.sqrt(5))
    r = np.sqrt(1 - z * z)
    p = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    # A small radial jitter: exactly cospherical points are a degenerate Delaunay input.
    h = math.sqrt(4 * math.pi / n) * radius
    return p * (radius + rng.uniform(-jitter, jitter, (n, 1)) * 0.1 * h)


def point_set(scale, args):
    """The graded point set of the size function times scale (deterministic for a seed), and
    the number of points on the sphere."""
    rng = np.random.default_rng(args.seed)
    h0 = scale * args.surface_spacing
    centres, sizes = octree_leaves(scale, args)
    j = args.jitter
    pts = [centres + rng.uniform(-j, j, centres.shape) * sizes[:, None]]
    # Boundary points: every leaf face on the box gets one in that face, every leaf edge on a
    # box edge one on that edge, and the 8 corners.
    lo, hi = centres - sizes[:, None] / 2, centres + sizes[:, None] / 2
    eps = 1e-12
    on_lo, on_hi = lo <= -BOX + eps, hi >= BOX - eps
    for axis in range(3):
        for side, mask in ((-BOX, on_lo[:, axis]), (BOX, on_hi[:, axis])):
            if not mask.any():
                continue
            q = centres[mask] + rng.uniform(-j, j, (int(mask.sum()), 3)) * sizes[mask][:, None]
            q[:, axis] = side
            pts.append(q)
    for a in range(3):  # edges along axis a
        b, c = [x for x in range(3) if x != a]
        for sb, mb in ((-BOX, on_lo[:, b]), (BOX, on_hi[:, b])):
            for sc, mc in ((-BOX, on_lo[:, c]), (BOX, on_hi[:, c])):
                mask = mb & mc
                if not mask.any():
                    continue
                q = centres[mask] + rng.uniform(-j, j, (int(mask.sum()), 3)) * sizes[mask][:, None]
                q[:, b], q[:, c] = sb, sc
                pts.append(q)
    pts.append(np.array([[x, y, z] for x in (-BOX, BOX) for y in (-BOX, BOX) for z in (-BOX, BOX)]))
    p = np.concatenate(pts)
    # The sphere's surface at spacing h0; interior points within 0.5 h0 of it make way.
    n_s = max(12, int(round(4 * math.pi * args.radius ** 2 / (0.8 * h0 * h0))))
    keep = sphere_distance(p, args.radius) > 0.5 * h0
    return np.concatenate([p[keep], fibonacci_sphere(n_s, args.radius, rng, j)]), n_s


# --------------------------------------------------------------------------------------------
# Mesh


def delaunay(points):
    vp = vtkPoints()
    vp.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=1))
    pd = vtkPolyData()
    pd.SetPoints(vp)
    d = vtkDelaunay3D()
    d.SetInputData(pd)
    d.SetTolerance(1e-9)  # merge nothing: the points are well spaced by construction
    d.SetAlpha(0.0)       # the whole convex hull
    d.Update()
    return d.GetOutput()


def tets_of(grid):
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    return vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64), conn


def field_values(p, args):
    k = args.wave_number * math.pi
    wave = np.sin(k * p[:, 0]) * np.sin(k * p[:, 1]) * np.sin(k * p[:, 2])
    return sphere_distance(p, args.radius) + args.wave * wave


def build_grid(points, conn, args):
    """A fresh vtkUnstructuredGrid of only the used points, every tetrahedron positively
    oriented, with the point scalar 'field'."""
    used = np.unique(conn)
    remap = np.full(len(points), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    p = points[used]
    c = remap[conn]
    x = p[c]
    vol = np.einsum("ij,ij->i", x[:, 1] - x[:, 0], np.cross(x[:, 2] - x[:, 0], x[:, 3] - x[:, 0]))
    neg = vol < 0
    c[neg] = c[neg][:, [0, 2, 1, 3]]
    vp = vtkPoints()
    vp.SetData(numpy_to_vtk(p, deep=1))
    cells = vtkCellArray()
    offsets = np.arange(0, 4 * len(c) + 1, 4, dtype=np.int64)
    cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=1),
                  numpy_to_vtkIdTypeArray(c.reshape(-1).astype(np.int64), deep=1))
    g = vtkUnstructuredGrid()
    g.SetPoints(vp)
    g.SetCells(VTK_TETRA, cells)
    f = numpy_to_vtk(field_values(p, args).astype(np.float32), deep=1)
    f.SetName("field")
    g.GetPointData().SetScalars(f)
    return g


def check(grid):
    """Facts about the cells and whether they pass: all tetrahedra, positive volumes, the box
    covered, no (near-)degenerate cell."""
    n = grid.GetNumberOfCells()
    types = vtk_to_numpy(grid.GetCellTypesArray()) if n else np.zeros(0)
    p, c = tets_of(grid)
    x = p[c]
    vol = np.einsum("ij,ij->i", x[:, 1] - x[:, 0], np.cross(x[:, 2] - x[:, 0], x[:, 3] - x[:, 0])) / 6
    edges = np.stack([np.linalg.norm(x[:, a] - x[:, b], axis=1)
                      for a, b in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))], axis=1)
    longest = edges.max(axis=1)
    # Volume relative to the regular tetrahedron of the same longest edge (1 = regular).
    q = vol / (longest ** 3 / (6 * math.sqrt(2)))
    box = (2 * BOX) ** 3
    used = np.zeros(len(p), dtype=bool)
    used[c.reshape(-1)] = True
    facts = {
        "tetrahedra": int(n),
        "points": int(grid.GetNumberOfPoints()),
        "all_tetrahedra": bool(n > 0 and np.all(types == VTK_TETRA)),
        "unused_points": int((~used).sum()),
        "min_volume": float(vol.min()),
        "volume_sum": float(vol.sum()),
        "box_volume": box,
        "min_relative_volume": float(q.min()),
        "relative_volume_below_1e-2": int((q < 1e-2).sum()),
        "relative_volume_median": float(np.median(q)),
        "longest_edge_min": float(longest.min()),
        "longest_edge_median": float(np.median(longest)),
        "longest_edge_max": float(longest.max()),
        "volume_percentiles": {str(k): float(np.percentile(vol, k)) for k in (10, 50, 90, 99)},
        # At 1024x1024, 1000 samples per ray and --camera zoom-out hybrid-render takes about
        # 2.6e7 samples per unit volume here: 4e-5 is ~1000 samples, 4e-4 ~10000.
        "cells_over_4e-5_volume": int((vol > 4e-5).sum()),
        "cells_over_4e-4_volume": int((vol > 4e-4).sum()),
    }
    field = vtk_to_numpy(grid.GetPointData().GetArray("field"))
    facts["field_range"] = [float(field.min()), float(field.max())]
    failures = []
    if not facts["all_tetrahedra"]:
        failures.append("not every cell is a tetrahedron")
    if facts["min_volume"] <= 0:
        failures.append("a tetrahedron has no positive volume (%g)" % facts["min_volume"])
    if abs(facts["volume_sum"] - box) > 1e-6 * box:
        failures.append("the tetrahedra cover %.9g of the box's %g" % (facts["volume_sum"], box))
    if facts["min_relative_volume"] < 1e-6:
        failures.append("a nearly flat tetrahedron (relative volume %g)" % facts["min_relative_volume"])
    if facts["unused_points"]:
        failures.append("%d points in no cell" % facts["unused_points"])
    return facts, failures


def write_vtu(grid, path):
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(grid)
    w.SetDataModeToBinary()  # inline (appended data reads as well)
    w.SetCompressorTypeToNone()
    if w.Write() != 1:
        raise RuntimeError("could not write %s" % path)


def scale_for_points(want, args):
    """The size function's scale whose point set has about `want` points: bisection (the count
    falls as the scale grows, in the octree's steps)."""
    lo, hi = 1e-3, 1e3
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        if len(point_set(mid, args)[0]) > want:
            lo = mid
        else:
            hi = mid
    return math.sqrt(lo * hi)


def main(argv):
    args = parse_args(argv)
    t0 = time.monotonic()
    # Scale on the point count (cheap), then on the measured tetrahedra per point.
    per_point = TETS_PER_POINT_GUESS
    points = None
    for attempt in range(3):
        scale = scale_for_points(args.tets / per_point, args)
        previous = points
        points, n_sphere = point_set(scale, args)
        if previous is not None and len(points) == len(previous):
            break  # the octree's step: no scale gives a count nearer the wanted one
        grid = delaunay(points)
        n = grid.GetNumberOfCells()
        print("scale %.5f (surface spacing %.5f): %d points, %d tetrahedra (%.1f s)"
              % (scale, scale * args.surface_spacing, len(points), n, time.monotonic() - t0),
              flush=True)
        if abs(n / float(args.tets) - 1) <= 0.03 or n == 0:
            break
        per_point = n / float(len(points))
    if abs(n / float(args.tets) - 1) > 0.03:
        print("note: %d tetrahedra, %.1f%% from --tets %d (the octree refines in steps, "
              "so not every count can be had)"
              % (n, 100.0 * (n / float(args.tets) - 1), args.tets))
    p, c = tets_of(grid)
    out = build_grid(p, c, args)
    facts, failures = check(out)
    # vtkDelaunay3D leaves out the odd point on the box's faces (it then warns of a "degenerate
    # triangle"); build_grid() drops such points, the box stays covered (checked).
    facts["points_left_out_by_delaunay"] = int(len(points) - facts["points"])
    write_vtu(out, args.output)
    params = {"tets_wanted": args.tets, "scale": scale,
              "surface_spacing": scale * args.surface_spacing,
              "max_spacing": scale * args.max_spacing, "grading": scale * args.grading,
              "radius": args.radius, "jitter": args.jitter, "wave": args.wave,
              "wave_number": args.wave_number, "seed": args.seed, "sphere_points": n_sphere,
              "box": [-BOX, BOX], "command": " ".join(["make_large_cell_mesh.py"] + list(argv))}
    print("wrote %s: %d tetrahedra, %d points (%d on the sphere; %d left out by the "
          "triangulation), field in [%.4f, %.4f]"
          % (args.output, facts["tetrahedra"], facts["points"], n_sphere,
             facts["points_left_out_by_delaunay"], facts["field_range"][0], facts["field_range"][1]))
    print("size function (after scaling): spacing %.4f at the sphere + %.4f per unit distance, "
          "at most %.4f" % (params["surface_spacing"], params["grading"], params["max_spacing"]))
    print("cells: all tetrahedra %s, min volume %.3g, volume %.9g of %g, min relative volume "
          "%.3g (%d below 1e-2, median %.3f), longest edge %.4f..%.4f (median %.4f), "
          "volume percentiles 10/50/90/99 %s, %d cells over 4e-5 and %d over 4e-4"
          % (facts["all_tetrahedra"], facts["min_volume"], facts["volume_sum"],
             facts["box_volume"], facts["min_relative_volume"],
             facts["relative_volume_below_1e-2"], facts["relative_volume_median"],
             facts["longest_edge_min"], facts["longest_edge_max"], facts["longest_edge_median"],
             "/".join("%.2g" % v for v in facts["volume_percentiles"].values()),
             facts["cells_over_4e-5_volume"], facts["cells_over_4e-4_volume"]))
    if args.info:
        with open(args.info, "w") as f:
            json.dump({"parameters": params, "checks": facts, "failures": failures}, f, indent=2)
    for m in failures:
        print("make_large_cell_mesh.py: check failed: %s" % m, file=sys.stderr)
    print("%.1f s" % (time.monotonic() - t0))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
