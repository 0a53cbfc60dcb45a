"""Render an unstructured mesh with the "Hybrid Volume" representation in pvbatch.

Serial:      pvbatch render_hybrid_volume.py --screenshot out.png
Parallel:    mpiexec -n 4 pvbatch render_hybrid_volume.py --screenshot out.png --stats out.json
A file:      pvbatch render_hybrid_volume.py --input mesh.pvtu --array pressure ...
ParaView's own Volume representation on the same scene, for comparison:
             pvbatch render_hybrid_volume.py --representation Volume --volume-mapper "Bunyk ray cast"

Without --input the plugin's Enzo-like source generates the mesh (each rank its own block).
Readers give each rank its piece (a .pvtu's pieces are shared out among the ranks); the
Hybrid Volume representation renders the pieces where they are (ghost cells, as in a .pvtu
saved by parallel ParaView, are left out). Files written by ParaView in any data mode (inline,
appended, raw, base64, compressed) read fine.

The plugin is found with --plugin, else $HYBRID_VOLUME_PLUGIN, else the build tree next to
this script, else ParaView's plugin search path (PV_PLUGIN_PATH). It is loaded only where it is
not loaded yet (this process, and a connected server's ranks), so the script also runs against
a pvserver started with PV_PLUGIN_PATH, and main() can be called more than once.
"""
import argparse
import json
import math
import os
import sys
import time

from paraview.simple import *  # noqa: F401,F403 (pvbatch's usual namespace)
from paraview import servermanager

CAMERAS = ("zoom-out", "mid-zoom", "zoom-in", "reset")
OPACITY_PEAKS = {"most-dense": 1.0, "dense": 0.6, "medium": 0.3, "light": 0.12, "most-light": 0.05}
# The colour map of hybrid-render's presets (inferno-like), at fractions of the range.
COLORS = [(0.0, 0.0, 0.0, 0.016), (0.25, 0.341, 0.063, 0.431), (0.5, 0.737, 0.216, 0.329),
          (0.75, 0.976, 0.557, 0.035), (1.0, 0.988, 1.0, 0.643)]


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--plugin", help="path of HybridVolume.so")
    p.add_argument("--input", help=".vtu/.pvtu/.vtk file (default: the Enzo-like source)")
    p.add_argument("--cells", type=int, default=200000, help="Enzo-like source: cells (default 200000)")
    p.add_argument("--array", help="point or cell array to render (default: density, else the first)")
    p.add_argument("--clip-x", type=float, help="keep only the part of the mesh with x below this")
    p.add_argument("--group", action="store_true", help="render the mesh as a block of a multiblock")
    p.add_argument("--representation", default="Hybrid Volume", help='"Hybrid Volume" (default) or "Volume"')
    p.add_argument("--volume-mapper", default="Projected tetra",
                   help='for --representation Volume: "Projected tetra", "Bunyk ray cast", "Resample To Image"')
    p.add_argument("--mode", choices=("hybrid", "object-order"), default="hybrid")
    p.add_argument("--redistribute", choices=("when-unbalanced", "always", "never"),
                   default="when-unbalanced",
                   help="move unbalanced pieces before rendering (default when-unbalanced)")
    p.add_argument("--samples", type=int, default=512, help="samples per ray (default 512)")
    p.add_argument("--threshold", default="auto", help="cell-size threshold: auto or a number of samples")
    p.add_argument("--threads", type=int, default=0, help="threads per rank (0: all)")
    p.add_argument("--camera", choices=CAMERAS, default="zoom-out")
    p.add_argument("--tf", choices=sorted(OPACITY_PEAKS), default="medium", help="opacity preset (default medium)")
    p.add_argument("--unit-distance", type=float, help="ScalarOpacityUnitDistance (default: ParaView's)")
    p.add_argument("--size", nargs="+", default=["512x512"], metavar="WxH",
                   help="image size as WxH (hybrid-render's form) or W H (default 512x512)")
    p.add_argument("--frames", type=int, default=1, help="renders to time (default 1)")
    p.add_argument("--interactive-frames", type=int, default=0,
                   help="after the still renders, this many interactive renders while the camera "
                        "turns 3 degrees a frame (as a mouse drag does), then a still one; their "
                        "times and image sizes go into the statistics (default 0)")
    p.add_argument("--screenshot", help="PNG to write")
    p.add_argument("--stats", help="JSON to write: frame times and, for Hybrid Volume, the renderer's statistics")
    p.add_argument("--log-statistics", action="store_true", help="print the per-frame statistics tables")
    p.add_argument("--fxaa", action="store_true",
                   help="keep ParaView's FXAA anti-aliasing (off by default here: in parallel ParaView applies it "
                        "to each rank's image before compositing, which smears the edges of the ranks' tiles)")
    args = p.parse_args(argv)
    args.size = parse_size(p, args.size)
    return args


def parse_size(parser, values):
    """[W, H] from ["WxH"] or ["W", "H"] (positive integers); a parser error otherwise."""
    parts = values[0].lower().split("x") if len(values) == 1 else values
    try:
        size = [int(v) for v in parts]
    except ValueError:
        size = []
    if len(size) != 2 or min(size) < 1:
        parser.error("--size: expected WxH or W H (positive integers), got '%s'" % " ".join(values))
    return size


PLUGIN_NAME = "HybridVolume"


def _plugin_state(info):
    """(loaded, file name) of the plugin in a vtkPVPluginsInformation, (False, None) if absent."""
    for i in range(info.GetNumberOfPlugins()):
        if info.GetPluginName(i) == PLUGIN_NAME:
            return bool(info.GetPluginLoaded(i)), info.GetPluginFileName(i)
    return False, None


def load_plugin(path=None, ns=None):
    """Loads the plugin where it is not loaded yet: in this process and, connected to a server,
    on the server's ranks; adds its constructors (EnzolikeMesh) to this module and to ns.

    Each side is asked only when its plugin information (the server's is its rank 0's) says
    the plugin is missing. A side may already have it from PV_PLUGIN_PATH, an earlier call or
    the GUI, and ParaView 5.11 answers a remote load of a file a server has already loaded with
    "Plugin load failed: No plugin loaded yet." (vtkPVPluginLoader returns early without
    setting its Loaded flag), which LoadPlugin(..., remote=True) raises as an error.
    """
    if path and not os.path.isfile(path):
        sys.exit("render_hybrid_volume.py: no plugin at %s" % path)
    candidates = [path, os.environ.get("HYBRID_VOLUME_PLUGIN"),
                  os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "lib",
                               "paraview-plugins", "HybridVolume", "HybridVolume.so")]
    found = next((os.path.abspath(c) for c in candidates if c and os.path.isfile(c)), None)
    manager = servermanager.vtkSMProxyManager.GetProxyManager().GetPluginManager()
    sides = [("this process", False, manager.GetLocalInformation())]
    connection = servermanager.ActiveConnection
    if connection and connection.IsRemote():
        sides.append(("the server", True, manager.GetRemoteInformation(connection.Session)))
    for where, remote, info in sides:
        loaded, known = _plugin_state(info)
        if loaded:
            if path and known and os.path.realpath(known) != os.path.realpath(path):
                print("render_hybrid_volume.py: %s already has the plugin from %s; %s is not loaded"
                      % (where, known, path))
            continue
        # The file found here, else one the side knows of but has not loaded (a plugin
        # configuration file's).
        plugin = found or known
        if not plugin:
            sys.exit("render_hybrid_volume.py: the %s plugin is not loaded in %s and no HybridVolume.so was found "
                     "(--plugin, $HYBRID_VOLUME_PLUGIN, the build tree; or start with PV_PLUGIN_PATH)"
                     % (PLUGIN_NAME, where))
        LoadPlugin(plugin, remote=remote, ns=globals())
    # Plugins loaded before (PV_PLUGIN_PATH, another module) are not yet in these namespaces.
    import paraview.simple
    paraview.simple._add_functions(globals())
    if ns is not None:
        paraview.simple._add_functions(ns)


def make_pipeline(args):
    if args.input:
        if not os.path.isfile(args.input):
            sys.exit("render_hybrid_volume.py: no such file: %s" % args.input)
        src = OpenDataFile(args.input)
        if src is None:
            sys.exit("render_hybrid_volume.py: ParaView has no reader for %s" % args.input)
    else:
        src = EnzolikeMesh(NumberOfCells=args.cells)  # noqa: F405 (defined by the plugin)
    if args.clip_x is not None:
        src = Clip(Input=src, ClipType="Plane", Crinkleclip=0)
        src.ClipType.Origin = [args.clip_x, 0, 0]
        src.ClipType.Normal = [1, 0, 0]
        src.Invert = 1  # keep x < clip_x
    if args.group:
        src = GroupDatasets(Input=[src])
    return src


def apply_camera(view, bounds, name):
    if name == "reset":
        view.ResetCamera(False)
        return
    c = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5])]
    d = [bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]]
    radius = 0.5 * math.sqrt(sum(x * x for x in d)) or 1.0
    angle = 30.0
    zoom_out = radius / math.sin(0.5 * math.radians(angle))
    direction = [0.35, 0.45, 1.0]
    n = math.sqrt(sum(x * x for x in direction))
    direction = [x / n for x in direction]
    focal, dist = c, zoom_out
    if name == "mid-zoom":
        dist = 0.5 * zoom_out
    elif name == "zoom-in":
        focal = [bounds[0] + 0.3 * d[0], bounds[2] + 0.35 * d[1], bounds[4] + 0.4 * d[2]]
        dist = 0.22 * zoom_out
    view.CameraFocalPoint = focal
    view.CameraPosition = [focal[i] + dist * direction[i] for i in range(3)]
    view.CameraViewUp = [0, 1, 0]
    view.CameraViewAngle = angle
    view.CameraParallelProjection = 0


def pick_array(src, wanted):
    for assoc, arrays in (("POINTS", src.PointData), ("CELLS", src.CellData)):
        names = [arrays[i].Name for i in range(len(arrays))]
        if wanted and wanted in names:
            return assoc, wanted
        if not wanted and "density" in names:
            return assoc, "density"
    if wanted:
        sys.exit("render_hybrid_volume.py: no point or cell array named %s" % wanted)
    for assoc, arrays in (("POINTS", src.PointData), ("CELLS", src.CellData)):
        if len(arrays):
            return assoc, arrays[0].Name
    sys.exit("render_hybrid_volume.py: the mesh has no point or cell array to render")


def setup_display(args, src, view):
    display = Show(src, view)
    display.SetRepresentationType(args.representation)
    assoc, name = pick_array(src, args.array)
    ColorBy(display, (assoc, name))
    arrays = src.PointData if assoc == "POINTS" else src.CellData
    lo, hi = arrays[name].GetRange(0)
    hi = hi if hi > lo else lo + 1
    lut = GetColorTransferFunction(name)
    lut.RGBPoints = [v for f, r, g, b in COLORS for v in (lo + f * (hi - lo), r, g, b)]
    lut.ScalarRangeInitialized = 1
    pwf = GetOpacityTransferFunction(name)
    peak = OPACITY_PEAKS[args.tf]
    pwf.Points = [lo, 0.0, 0.5, 0.0, lo + 0.1 * (hi - lo), 0.0, 0.5, 0.0, hi, peak, 0.5, 0.0]
    if args.unit_distance:
        display.ScalarOpacityUnitDistance = args.unit_distance
    if args.representation == "Volume":
        display.SelectMapper = args.volume_mapper
    elif args.representation == "Hybrid Volume":
        display.HybridMode = "Hybrid" if args.mode == "hybrid" else "Object order"
        display.HybridRedistribute = {"when-unbalanced": "When Unbalanced", "always": "Always",
                                      "never": "Never"}[args.redistribute]
        display.HybridSamplesPerRay = args.samples
        display.HybridNumberOfThreads = args.threads
        if args.threshold == "auto":
            display.HybridAutomaticThreshold = 1
        else:
            display.HybridAutomaticThreshold = 0
            display.HybridCellSizeThreshold = float(args.threshold)
        display.HybridLogStatistics = 1 if args.log_statistics else 0
    return display


_STATISTICS = []


def last_frame_statistics(table=False, summary=False):
    """Statistics of the last Hybrid Volume frame, from the rendering processes' rank 0
    (also through a client-server connection): a dict (JSON), the text tables, or the
    one-line summary (time, tetrahedra, samples, ranks, load imbalance)."""
    if not _STATISTICS:
        _STATISTICS.append(servermanager.misc.HybridVolumeStatistics())
    proxy = _STATISTICS[0]
    proxy.UpdatePropertyInformation()
    if table:
        return proxy.GetPropertyValue("LastFrameStatisticsTable")
    if summary:
        return proxy.GetPropertyValue("LastFrameSummary")
    text = proxy.GetPropertyValue("LastFrameStatistics")
    return json.loads(text) if text else None


def interact(view, frames):
    """Interactive renders while the camera turns (what the GUI does during a drag), then a
    still render (the GUI's on release): per frame the wall time and, for Hybrid Volume, the
    renderer's seconds, image size and samples per ray."""
    out = []

    def frame(kind):
        t0 = time.perf_counter()
        (view.SMProxy.InteractiveRender if kind == "interactive" else view.StillRender)()
        wall = time.perf_counter() - t0
        st = last_frame_statistics() or {}
        out.append({"kind": kind, "wall_seconds": wall, "mapper_seconds": st.get("total_seconds"),
                    "image": st.get("image"), "samples_per_ray": st.get("samples_per_ray"),
                    "image_sample_distance": st.get("image_sample_distance")})
        print("%-11s frame: %.3f s (renderer %.3f s), image %s, %s samples per ray" % (
            kind, wall, st.get("total_seconds", 0), st.get("image"), st.get("samples_per_ray")))

    for _ in range(frames):
        view.GetActiveCamera().Azimuth(3)
        frame("interactive")
    frame("still")
    return out


def main(argv=None):
    args = parse_args(argv)
    load_plugin(args.plugin)
    src = make_pipeline(args)
    src.UpdatePipeline()
    info = src.GetDataInformation()
    bounds = info.GetBounds()
    view = CreateView("RenderView")
    view.ViewSize = list(args.size)
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0.32, 0.34, 0.43]
    view.UseFXAA = 1 if args.fxaa else 0
    display = setup_display(args, src, view)
    apply_camera(view, bounds, args.camera)
    times = []
    for _ in range(max(1, args.frames)):
        t0 = time.perf_counter()
        # The view proxy's own render: paraview.simple.Render() resets the camera on the
        # first render of the session, which would undo the preset.
        view.StillRender()
        times.append(time.perf_counter() - t0)
    interactive = interact(view, args.interactive_frames) if args.interactive_frames > 0 else None
    if args.screenshot:
        SaveScreenshot(args.screenshot, view, ImageResolution=list(args.size), TransparentBackground=0)
    stats = {"representation": args.representation, "cells": info.GetNumberOfCells(),
             "frame_seconds": times, "size": list(args.size)}
    if args.representation == "Volume":
        stats["volume_mapper"] = args.volume_mapper
    if args.representation == "Hybrid Volume":
        stats["hybrid"] = last_frame_statistics()
    if interactive:
        stats["interactive"] = interactive
    if args.stats:
        with open(args.stats, "w") as f:
            json.dump(stats, f, indent=2)
    print("rendered %d cells, %s, %d x %d, frame %.3f s%s" % (
        info.GetNumberOfCells(), args.representation, args.size[0], args.size[1], times[-1],
        (", wrote " + args.screenshot) if args.screenshot else ""))
    return view, display, src


if __name__ == "__main__":
    main()
