#!/usr/bin/env pvpython
"""Side-by-side comparison of the plugin's "Hybrid Volume" with ParaView's own Volume representation.

Run from the repository root with ParaView's Python and an X display:

    scripts/with-display.sh pvpython scripts/compare_paraview_volume.py [options]

For every camera preset it runs the example Examples/pvbatch/render_hybrid_volume.py on the
same generated Enzo-like mesh, at 1 rank and at 2 ranks (`mpiexec -n N pvbatch ...`, 1 rank
included), with

- ParaView's Volume representation with the "Projected tetra", "Bunyk ray cast" and
  "Resample To Image" mappers;
- the plugin's "Hybrid Volume" representation;
- at 2 ranks also ParaView's Volume with `UseDataPartitions = 1` (the representation renders
  the ranks' pieces as they are instead of redistributing them). The example has no option for
  it, so those runs go through a small wrapper (written to --outdir) that imports the example,
  sets the property on the display and calls the example's main() with the same options.

Each run renders --frames frames (the first is cold: it includes building the mesh and the
mapper's setup), writes a screenshot and a stats JSON, and is killed after --timeout seconds.
The script reports, per run: whether it ran (exit status, timeout, error lines in its output),
the first frame, the warm frames (frames 2..K) and their median, the process's wall and CPU
seconds, and the picture's difference against the same configuration's serial picture (max
channel difference, RMSE, share of pixels off by more than --pixel-tolerance) and against
Hybrid Volume's serial picture (RMSE). Image metrics are on the 8-bit RGB channels (0..255).

Hybrid Volume's threads per rank (--hybrid-threads): "auto" gives each rank nproc / ranks
threads (serial: all cores; 2 ranks on 2 cores: one each), so no run oversubscribes the cores
with the plugin's own threads. ParaView's mappers choose their threads themselves.

With the defaults (1M cells, 512x512, mid-zoom and zoom-in, 22 runs) the whole comparison takes
about 9-10 minutes on the project's 2-core machine when it is otherwise idle.

Exit status: 0 when at least one run succeeded, 1 when every run failed, 2 on bad options.
"""

import argparse
import datetime
import json
import os
import re
import resource
import shlex
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchcommon import (base_machine_info, child_environment, clean_lines,  # noqa: E402
                         display_path, fmt, git_revision, invocation_command, load_run_outputs,
                         loadavg, machine_busy_seconds, md_table, mpi_run_environment,
                         nproc_int, parse_size, positive_int, run_in_group, text_table,
                         wait_quiet)
from benchcommon import run_text as common_run_text  # noqa: E402

SCRIPT_DIR = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.dirname(SCRIPT_DIR)
EXAMPLE = os.path.join(REPO_ROOT, "Examples", "pvbatch", "render_hybrid_volume.py")
WITH_DISPLAY = os.path.join(SCRIPT_DIR, "with-display.sh")
KNOWN_CAMERAS = ("zoom-out", "mid-zoom", "zoom-in")
HV = "Hybrid Volume"
MAPPERS = ("Projected tetra", "Bunyk ray cast", "Resample To Image")
SHORT = {"Projected tetra": "PT", "Bunyk ray cast": "Bunyk", "Resample To Image": "RTI"}
# The example's view.Background (0.32, 0.34, 0.43), in 0..255: what "covered" pixels differ from.
BACKGROUND = (0.32 * 255, 0.34 * 255, 0.43 * 255)
# A picture covering less than this share of pixels, where Hybrid Volume's serial picture covers
# much more, is flagged as nearly empty.
EMPTY_COVERAGE = 0.05
# Output lines worth reporting for a run that exited 0 (VTK's error macros, expat, MPI aborts).
ERROR_LINE = re.compile(r"\bERROR\b|\berror\b|not well-formed|Segmentation|Aborted|abort\b|"
                        r"Traceback|exception", re.IGNORECASE)

UDP_WRAPPER = '''\
"""Written by scripts/compare_paraview_volume.py: runs the example with UseDataPartitions = 1.

pvbatch udp_wrapper.py EXAMPLE [the example's options]
"""
import importlib.util
import sys

example, argv = sys.argv[1], sys.argv[2:]
spec = importlib.util.spec_from_file_location("render_hybrid_volume", example)
mod = importlib.util.module_from_spec(spec)
spec.loader.exec_module(mod)
setup_display = mod.setup_display


def setup_display_udp(args, src, view):
    display = setup_display(args, src, view)
    display.UseDataPartitions = 1
    print("udp_wrapper: UseDataPartitions = %s" % display.GetPropertyValue("UseDataPartitions"))
    return display


mod.setup_display = setup_display_udp
mod.main(argv)
'''


# --------------------------------------------------------------------------------------------
# Options


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="compare_paraview_volume.py",
        description="ParaView's Volume representation (Projected tetra, Bunyk ray cast, Resample "
        "To Image) against the plugin's Hybrid Volume, at 1 and 2 ranks, on the Enzo-like mesh.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--cells", type=positive_int, default=1000000,
                   help="approximate number of tetrahedra of the generated Enzo-like mesh")
    p.add_argument("--size", type=parse_size, default="512x512",
                   help="image size WxH (1024x1024, the project benchmarks' size, takes about 3-4 "
                   "times as long: over half an hour on the 2-core machine)")
    p.add_argument("--cameras", default="mid-zoom,zoom-in",
                   help="comma-separated camera presets (zoom-out, mid-zoom, zoom-in)")
    p.add_argument("--frames", type=positive_int, default=4,
                   help="frames rendered per run; frame 1 is cold, frames 2..K are the warm ones")
    p.add_argument("--tf", default="medium", help="the example's opacity preset (--tf)")
    p.add_argument("--ranks", default="1,2",
                   help="comma-separated rank counts (each run is mpiexec -n N pvbatch ...)")
    p.add_argument("--mappers", default=",".join(MAPPERS),
                   help="comma-separated ParaView Volume mappers to run")
    p.add_argument("--no-hybrid", action="store_true", help="leave out the Hybrid Volume runs")
    p.add_argument("--no-data-partitions", action="store_true",
                   help="leave out the multi-rank ParaView Volume runs with UseDataPartitions = 1")
    p.add_argument("--hybrid-threads", default="auto",
                   help="Hybrid Volume's --threads per rank: auto (nproc / ranks, at least 1) or N "
                   "(0 = all cores in every rank)")
    p.add_argument("--pixel-tolerance", type=int, default=16,
                   help="a pixel counts as different when a channel differs by more than this (0..255)")
    p.add_argument("--quiet-wait", type=float, default=60,
                   help="before each run, wait up to this many seconds for the machine to be nearly "
                   "idle (under 0.25 cores busy over 2 s); 0 = do not wait")
    p.add_argument("--timeout", type=float, default=600,
                   help="seconds after which a run is killed and recorded as timed out (0 = none)")
    p.add_argument("--outdir", default="/tmp/paraview-comparison-out",
                   help="directory for screenshots, stats JSON, per-run logs and summary.json")
    p.add_argument("--markdown", metavar="FILE", help="write the results as Markdown")
    p.add_argument("--reuse", action="store_true",
                   help="skip runs whose outputs in --outdir were made by the same command and succeeded")
    p.add_argument("--example", default=EXAMPLE, help="the example pvbatch script")
    p.add_argument("--pvbatch", default="pvbatch", help="pvbatch executable")
    p.add_argument("--mpiexec", default="mpiexec", help="MPI launcher")
    args = p.parse_args(argv)

    try:
        ranks = sorted({int(x) for x in args.ranks.split(",") if x.strip()})
    except ValueError:
        p.error("--ranks: expected comma-separated integers, got %r" % args.ranks)
    if not ranks or ranks[0] <= 0:
        p.error("--ranks: expected positive integers, got %r" % args.ranks)
    args.rank_list = ranks
    cams = [c.strip() for c in args.cameras.split(",") if c.strip()]
    bad = [c for c in cams if c not in KNOWN_CAMERAS]
    if not cams or bad or len(set(cams)) != len(cams):
        p.error("--cameras: expected distinct presets among %s, got %r" % (", ".join(KNOWN_CAMERAS), args.cameras))
    args.camera_list = cams
    mappers = [m.strip() for m in args.mappers.split(",") if m.strip()]
    bad = [m for m in mappers if m not in MAPPERS]
    if bad:
        p.error("--mappers: unknown %s; known: %s" % (", ".join(bad), ", ".join(MAPPERS)))
    args.mapper_list = [m for m in MAPPERS if m in mappers]
    if args.hybrid_threads != "auto":
        try:
            if int(args.hybrid_threads) < 0:
                raise ValueError
        except ValueError:
            p.error("--hybrid-threads: expected auto or a non-negative integer, got %r" % args.hybrid_threads)
    if not 0 <= args.pixel_tolerance <= 255:
        p.error("--pixel-tolerance: expected 0..255")
    if not os.path.isfile(args.example):
        p.error("--example: no such file: %s" % args.example)
    return args


# --------------------------------------------------------------------------------------------
# Machine


def run_text(cmd):
    """run_text in child_environment(), without pvpython's MPI variables."""
    return common_run_text(cmd, env=child_environment())


def machine_info(mpiexec):
    info = base_machine_info(run_text)
    info["mpi"] = (run_text([mpiexec, "--version"]).splitlines() or ["unknown"])[0]
    info["opengl"] = gl_renderer()
    rev = git_revision(REPO_ROOT, " (with uncommitted changes in the tree)", run_text)
    if rev:
        info["git"] = rev
    return info


def gl_renderer():
    """The OpenGL renderer string of a render window opened by this process (X display needed)."""
    if not os.environ.get("DISPLAY"):
        return "unknown (no DISPLAY in the driver script)"
    try:
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the OpenGL render window)
        from vtkmodules.vtkRenderingCore import vtkRenderWindow
        rw = vtkRenderWindow()
        rw.SetOffScreenRendering(1)
        rw.SetSize(8, 8)
        rw.Render()
        for l in (rw.ReportCapabilities() or "").splitlines():
            if "renderer string" in l.lower():
                return l.split(":", 1)[1].strip()
    except Exception as e:  # noqa: BLE001 (only informative)
        return "unknown (%s)" % e
    return "unknown"


def example_version(path):
    """sha256 (first 12 hex digits) of the example and its git state, to tell whether it changed."""
    import hashlib
    try:
        with open(path, "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()[:12]
    except OSError as e:
        return "unreadable (%s)" % e
    rel = os.path.relpath(os.path.abspath(path), REPO_ROOT)
    last = run_text(["git", "-C", REPO_ROOT, "log", "-1", "--format=%h", "--", rel])
    dirty = run_text(["git", "-C", REPO_ROOT, "status", "--porcelain", "--", rel])
    return "sha256 %s%s" % (digest, (", last commit %s%s" % (last, ", with uncommitted changes" if dirty else ""))
                            if last else "")


# --------------------------------------------------------------------------------------------
# The runs


class Config:
    def __init__(self, camera, representation, mapper, ranks, udp=False):
        self.camera, self.representation, self.mapper, self.ranks, self.udp = (
            camera, representation, mapper, ranks, udp)

    @property
    def label(self):
        if self.representation == HV:
            return HV
        return "Volume / %s%s" % (self.mapper, " + UseDataPartitions" if self.udp else "")

    @property
    def family(self):
        """The configuration whose serial picture this one is compared with."""
        return HV if self.representation == HV else self.mapper

    @property
    def name(self):
        tag = "hybrid" if self.representation == HV else SHORT[self.mapper].lower()
        return "%s-%s%s-%dr" % (self.camera, tag, "-udp" if self.udp else "", self.ranks)


def planned_configs(args):
    plan = []
    for cam in args.camera_list:
        for n in args.rank_list:
            if not args.no_hybrid:
                plan.append(Config(cam, HV, None, n))
            for m in args.mapper_list:
                plan.append(Config(cam, "Volume", m, n))
            if n > 1 and not args.no_data_partitions:
                for m in args.mapper_list:
                    plan.append(Config(cam, "Volume", m, n, udp=True))
    return plan


def hybrid_threads(args, n, nproc):
    if args.hybrid_threads == "auto":
        return max(1, nproc // n)
    return int(args.hybrid_threads)


def run_command(args, cfg, png, stats, wrapper, nproc, display_prefix):
    w, h = args.size.split("x")
    script = [display_path(args.example)]
    if cfg.udp:
        script = [display_path(wrapper), display_path(args.example)]
    opts = ["--cells", str(args.cells), "--camera", cfg.camera, "--size", w, h,
            "--frames", str(args.frames), "--tf", args.tf]
    if cfg.representation == HV:
        opts = ["--representation", HV] + opts + ["--threads", str(hybrid_threads(args, cfg.ranks, nproc))]
    else:
        opts = ["--representation", "Volume", "--volume-mapper", cfg.mapper] + opts
    cmd = [args.mpiexec, "-n", str(cfg.ranks), args.pvbatch] + script + opts + [
        "--screenshot", png, "--stats", stats]
    return display_prefix + cmd


def error_lines(text):
    """Distinct error-like lines of a run's output, in order."""
    seen, out = set(), []
    for l in clean_lines(text):
        if ERROR_LINE.search(l):
            key = re.sub(r"0x[0-9a-fA-F]+|\d+", "#", l)
            if key not in seen:
                seen.add(key)
                out.append(l)
    return out


def children_cpu():
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def execute(args, cfg, outdir, env, wrapper, nproc, display_prefix):
    png = os.path.join(outdir, cfg.name + ".png")
    stats = os.path.join(outdir, cfg.name + ".json")
    meta_file = os.path.join(outdir, cfg.name + ".run.json")
    cmd = run_command(args, cfg, png, stats, wrapper, nproc, display_prefix)
    r = {"name": cfg.name, "camera": cfg.camera, "label": cfg.label, "family": cfg.family,
         "ranks": cfg.ranks, "udp": cfg.udp, "command": shlex.join(cmd), "png": png,
         "stats_file": stats, "ok": False, "error": None, "reused": False, "error_lines": [],
         "tail": []}

    if args.reuse and os.path.isfile(meta_file) and os.path.isfile(png) and os.path.isfile(stats):
        try:
            with open(meta_file) as f:
                meta = json.load(f)
            with open(stats) as f:
                s = json.load(f)
        except (OSError, ValueError):
            meta = None
        if meta and meta.get("command") == r["command"] and meta.get("error") is None:
            r.update(ok=True, reused=True, stats=s)
            for k in ("wall_seconds", "cpu_seconds", "returncode", "error_lines", "load_before",
                      "other_cpu_seconds", "waited_seconds", "busy_before", "started"):
                r[k] = meta.get(k)
            r["error_lines"] = r["error_lines"] or []
            if not r["started"]:  # records of older versions of this script: the file's time
                t = os.path.getmtime(meta_file) - (r["wall_seconds"] or 0)
                r["started"] = datetime.datetime.fromtimestamp(t).astimezone().isoformat(timespec="seconds")
            print("== %s: reusing %s" % (cfg.name, stats), flush=True)
            return r

    for f in (png, stats):  # stale outputs must not pass for this run's
        if os.path.exists(f):
            os.remove(f)
    if args.quiet_wait > 0:
        r["waited_seconds"], r["busy_before"] = wait_quiet(args.quiet_wait)
    r["load_before"] = loadavg()
    r["started"] = datetime.datetime.now().astimezone().isoformat(timespec="seconds")
    print("== %s: %s" % (cfg.name, r["command"]), flush=True)
    busy0 = machine_busy_seconds()
    cpu0 = children_cpu()
    t0 = time.monotonic()
    out, err, rc, r["error"] = run_in_group(cmd, env, args.timeout, "timeout: killed after %g s")
    r["wall_seconds"] = time.monotonic() - t0
    r["cpu_seconds"] = children_cpu() - cpu0
    busy1 = machine_busy_seconds()
    if busy0 is not None and busy1 is not None:
        # Other processes' CPU seconds during the run (the system time of this script's own
        # waiting is negligible): a measure of how disturbed the run was.
        r["other_cpu_seconds"] = max(0.0, busy1 - busy0 - r["cpu_seconds"])
    if r["error"] is not None and r["error"].startswith("timeout"):
        # Ranks killed under mpiexec are not reaped through it: their CPU time is not counted.
        r["cpu_seconds"] = r["other_cpu_seconds"] = None
    r["returncode"] = rc
    with open(os.path.join(outdir, cfg.name + ".stdout.txt"), "w") as f:
        f.write(out or "")
    with open(os.path.join(outdir, cfg.name + ".stderr.txt"), "w") as f:
        f.write(err or "")
    r["error_lines"] = error_lines((err or "") + "\n" + (out or ""))
    if r["error"] is None and rc != 0:
        r["error"] = ("terminated by signal %d" % -rc) if rc < 0 else ("exit status %d" % rc)
    load_run_outputs(r, stats, png, "exit status 0 but no screenshot")
    with open(meta_file, "w") as f:
        json.dump({k: r.get(k) for k in ("command", "started", "wall_seconds", "cpu_seconds", "returncode",
                                         "error", "error_lines", "load_before", "other_cpu_seconds",
                                         "waited_seconds", "busy_before")}, f, indent=2)
    if r["error"] is None:
        r["ok"] = True
        fs = r["stats"].get("frame_seconds") or []
        print("   ok: process wall %.1f s, CPU %.1f s, other processes' CPU %s s, frames %s%s" % (
            r["wall_seconds"], r["cpu_seconds"], fmt(r.get("other_cpu_seconds"), 1),
            ", ".join("%.3f" % t for t in fs),
            ("; %d error line(s) in the output, first: %s" % (len(r["error_lines"]), r["error_lines"][0]))
            if r["error_lines"] else ""), flush=True)
    else:
        r["tail"] = (clean_lines(err) or clean_lines(out) or ["(no output)"])[-12:]
        print("   FAILED after %.1f s (%s); last output lines:" % (r["wall_seconds"], r["error"]), flush=True)
        for l in r["tail"]:
            print("     " + l, flush=True)
    return r


# --------------------------------------------------------------------------------------------
# Frames and pictures


def frame_times(r):
    if not r["ok"]:
        return None, [], None
    fs = r["stats"].get("frame_seconds") or []
    warm = fs[1:]
    return (fs[0] if fs else None), warm, (statistics.median(warm) if warm else None)


_images = {}


def read_png(path):
    """The picture as a float64 array (height, width, 3) of RGB 0..255, or None."""
    if path in _images:
        return _images[path]
    import numpy as np
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    a = None
    if os.path.isfile(path):
        rd = vtkPNGReader()
        rd.SetFileName(path)
        rd.Update()
        img = rd.GetOutput()
        sc = img.GetPointData().GetScalars() if img is not None else None
        if sc is not None:
            w, h, _ = img.GetDimensions()
            a = vtk_to_numpy(sc).reshape(h, w, -1)
            if a.shape[2] == 1:
                a = np.repeat(a, 3, axis=2)
            a = a[:, :, :3].astype(np.float64)
    _images[path] = a
    return a


def compare(png_a, png_b, tol):
    """{max, rmse, frac} of picture a against picture b, or a str saying why not."""
    import numpy as np
    a, b = read_png(png_a), read_png(png_b)
    if a is None or b is None:
        return "unreadable picture"
    if a.shape != b.shape:
        return "size %dx%d vs %dx%d" % (a.shape[1], a.shape[0], b.shape[1], b.shape[0])
    d = np.abs(a - b)
    return {"max": float(d.max()), "rmse": float(np.sqrt(np.mean(d * d))),
            "frac": float(np.mean(d.max(axis=2) > tol))}


def coverage(png, tol):
    """Share of pixels that differ from the example's background colour by more than tol."""
    import numpy as np
    a = read_png(png)
    if a is None:
        return None
    return float(np.mean(np.abs(a - np.array(BACKGROUND)).max(axis=2) > tol))


def write_montage(paths, labels, out):
    """Pictures side by side (rows of 4, each halved) with no labels; returns whether written."""
    import numpy as np
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.util.numpy_support import numpy_to_vtk
    ims = [read_png(p) for p in paths]
    ims = [im[::2, ::2] for im in ims if im is not None]
    if not ims or len({im.shape for im in ims}) != 1:
        return False
    h, w, _ = ims[0].shape
    cols = 4
    rows = (len(ims) + cols - 1) // cols
    m = np.full((rows * h, cols * w, 3), 255.0)
    for i, im in enumerate(ims):
        rr, cc = divmod(i, cols)
        m[(rows - 1 - rr) * h:(rows - rr) * h, cc * w:(cc + 1) * w] = im  # VTK images start at the bottom
    img = vtkImageData()
    img.SetDimensions(cols * w, rows * h, 1)
    img.GetPointData().SetScalars(numpy_to_vtk(m.reshape(-1, 3).astype(np.uint8), deep=1))
    wr = vtkPNGWriter()
    wr.SetFileName(out)
    wr.SetInputData(img)
    wr.Write()
    with open(os.path.splitext(out)[0] + ".txt", "w") as f:
        f.write("left to right, top to bottom:\n" + "\n".join(labels) + "\n")
    return True


# --------------------------------------------------------------------------------------------
# Tables


def status_text(r):
    if r is None:
        return "not run"
    if not r["ok"]:
        return "FAILED (%s)" % r["error"]
    return "ok" + (" (reused)" if r["reused"] else "") + (
        ", %d error line(s)" % len(r["error_lines"]) if r["error_lines"] else "")


def find(results, camera, family, ranks, udp=False):
    for r in results:
        if r["camera"] == camera and r["family"] == family and r["ranks"] == ranks and r["udp"] == udp:
            return r
    return None


def metric_cells(c, keys):
    if c is None:
        return ["n/a"] * len(keys)
    if isinstance(c, str):
        return [c] + [""] * (len(keys) - 1)
    out = []
    for k in keys:
        out.append("%.0f" % c[k] if k == "max" else "%.2f" % c[k] if k == "rmse" else "%.2f%%" % (100 * c[k]))
    return out


HEAD = ["configuration", "ranks", "ran?", "first frame s", "warm frames s", "warm median s",
        "speed-up vs own serial", "wall s / CPU s", "others' CPU s", "vs own serial: max diff", "RMSE", "px > tol",
        "vs HV serial: RMSE", "coverage", "notes"]


def table(results, camera, tol):
    rows = []
    common_cells = next((r["stats"].get("cells") for r in results if r["ok"]), None)
    for r in [x for x in results if x["camera"] == camera]:
        first, warm, med = frame_times(r)
        own = find(results, camera, r["family"], 1)
        hv = find(results, camera, HV, 1)
        _, _, own_med = frame_times(own) if own is not None else (None, [], None)
        if r["ranks"] == 1 and not r["udp"]:
            own_c = "(reference)"
        elif r["ok"] and own is not None and own["ok"]:
            own_c = compare(r["png"], own["png"], tol)
        else:
            own_c = None
        if r["family"] == HV and r["ranks"] == 1:
            hv_c = "(reference)"
        elif r["ok"] and hv is not None and hv["ok"]:
            hv_c = compare(r["png"], hv["png"], tol)
            hv_c = hv_c if isinstance(hv_c, str) else "%.2f" % hv_c["rmse"]
        else:
            hv_c = "n/a"
        notes = []
        if r["ok"]:
            h = r["stats"].get("hybrid")
            if isinstance(h, dict):
                notes.append("threads/rank %s" % h.get("threads"))
                if h.get("load_imbalance") is not None:
                    notes.append("load imbalance %.3f" % h["load_imbalance"])
            cells = r["stats"].get("cells")
            if cells is not None and cells != common_cells:
                notes.append("%s cells" % "{:,}".format(int(cells)))
        cov = coverage(r["png"], tol) if r["ok"] else None
        hv_cov = coverage(hv["png"], tol) if hv is not None and hv["ok"] else None
        if cov is not None and hv_cov and cov < EMPTY_COVERAGE and hv_cov > 4 * EMPTY_COVERAGE:
            notes.append("**picture nearly empty** (coverage %.1f%%, Hybrid Volume serial %.1f%%)"
                         % (100 * cov, 100 * hv_cov))
        if r["error_lines"]:
            notes.append("output: " + r["error_lines"][0][:120])
        is_ref = r["ranks"] == 1 and not r["udp"]
        speed = "%.2f" % (own_med / med) if (not is_ref and med and own_med) else ""
        rows.append([r["label"], str(r["ranks"]), status_text(r), fmt(first, 3),
                     " / ".join("%.3f" % t for t in warm) if warm else "n/a", fmt(med, 3), speed,
                     "%s / %s" % (fmt(r.get("wall_seconds"), 1), fmt(r.get("cpu_seconds"), 1)),
                     fmt(r.get("other_cpu_seconds"), 1)]
                    + metric_cells(own_c, ("max", "rmse", "frac"))
                    + [hv_c, "n/a" if cov is None else "%.1f%%" % (100 * cov), "; ".join(notes)])
    return HEAD, rows


def notes_text(args, nproc, env):
    return [
        "Warm median = the median of frames 2..%d of the run. Frame 1 is cold: the representation's "
        "preprocessing, redistribution or resampling and the mapper's setup (the example generates "
        "the mesh before the timed frames). Every frame is the wall time of one collective "
        "render of the view on the client (rank 0), so at 2 ranks it covers both ranks. The screenshot is "
        "one more (untimed) render after the timed frames." % args.frames,
        "Speed-up vs own serial = the same representation and mapper's serial warm median / this "
        "warm median.",
        "wall s / CPU s = the whole process (mpiexec and its pvbatch ranks): wall seconds and "
        "user+system CPU seconds over all its processes, mesh generation and the cold frame "
        "included. CPU / wall above 1 means more than one core was busy on average. Others' CPU s = "
        "CPU seconds the machine spent on anything else during the run (other processes, and "
        "hypervisor steal time where the kernel reports it): a disturbance measure, see the runs "
        "table.",
        "Picture differences are on the screenshots' 8-bit RGB channels (0..255): max diff = "
        "largest difference of any channel of any pixel, RMSE = root mean square over all channels "
        "of all pixels (background included), px > tol = share of pixels with a channel off by "
        "more than %d. \"vs own serial\" compares with the same representation and mapper's 1-rank "
        "picture (the UseDataPartitions rows with the plain Volume serial picture of their mapper); "
        "\"vs HV serial\" with Hybrid Volume's 1-rank picture. Coverage = share of pixels that "
        "differ from the example's background colour (0.32, 0.34, 0.43) by more than %d; a picture "
        "with under %d%% coverage where Hybrid Volume's serial picture has several times more is "
        "flagged as nearly empty in the notes (the run succeeded but drew next to nothing)." % (
            args.pixel_tolerance, args.pixel_tolerance, round(100 * EMPTY_COVERAGE)),
        "Hybrid Volume runs with --threads %s per rank (%s). ParaView's mappers pick their own "
        "threads; the OpenGL they draw with is Mesa's llvmpipe under Xvfb, whose rasterizer "
        "threads are off with LP_NUM_THREADS=%s. This machine has %d cores." % (
            "N" if args.hybrid_threads == "auto" else args.hybrid_threads,
            "auto: nproc / ranks, i.e. %s" % ", ".join("%d at %d rank%s" % (
                max(1, nproc // n), n, "" if n == 1 else "s") for n in args.rank_list)
            if args.hybrid_threads == "auto" else "as given",
            env.get("LP_NUM_THREADS", "(unset)"), nproc),
        "\"ran?\" is the exit status / timeout; \"error line(s)\" counts distinct lines of the "
        "run's output that look like errors (ERROR, error, not well-formed, Traceback, ...), and "
        "the notes show the first.",
    ]


# --------------------------------------------------------------------------------------------
# Output


def print_report(results, args, nproc, env):
    for cam in args.camera_list:
        print()
        print("camera %s:" % cam)
        print(text_table(*table(results, cam, args.pixel_tolerance)))
    print()
    for n in notes_text(args, nproc, env):
        print("- " + n)
    failed = [r for r in results if not r["ok"]]
    if failed:
        print()
        print("Failed runs:")
        for r in failed:
            print("  %s: %s" % (r["name"], r["error"]))
            for l in r["tail"]:
                print("      " + l)
    sys.stdout.flush()


def write_markdown(path, args, invocation, started, finished, machine, results, nproc, env,
                   load_start, load_end, montages):
    L = ["## ParaView Volume vs Hybrid Volume: results", ""]
    L.append("Generated by `scripts/compare_paraview_volume.py`. Date: %s (finished %s)." % (
        started.isoformat(timespec="seconds"), finished.isoformat(timespec="seconds")))
    reused = [r for r in results if r["reused"]]
    if reused:
        times = sorted(r["started"] for r in reused if r.get("started"))
        L.append("")
        L.append("%d of the %d runs were not run again but reused (`--reuse`) from `%s`; they were "
                 "measured from %s to %s%s." % (
                     len(reused), len(results), display_path(args.outdir),
                     times[0] if times else "?", times[-1] if times else "?",
                     (" by `%s`" % args.previous_invocation) if args.previous_invocation else ""))
    L.append("")
    cells = next((r["stats"].get("cells") for r in results if r["ok"]), None)
    w, h = args.size.split("x")
    L.append("Configuration: the plugin's EnzolikeMesh source with `--cells %d` (%s cells), "
             "image %sx%s, `--tf %s`, `--frames %d`, cameras %s, ranks %s; ParaView Volume with %s%s; "
             "Hybrid Volume with the example's defaults (hybrid mode, automatic threshold, 512 "
             "samples per ray)." % (
                 args.cells, "{:,}".format(int(cells)) if cells else "n/a", w, h, args.tf, args.frames,
                 ", ".join(args.camera_list), ", ".join(map(str, args.rank_list)),
                 ", ".join(args.mapper_list),
                 "" if args.no_data_partitions else " (and at more than one rank also with "
                 "`UseDataPartitions = 1`)"))
    L.append("")
    L.append("### Machine")
    L.append("")
    L.append("- CPUs (`nproc`): %s; CPU model: %s; memory: %s" % (machine["nproc"], machine["cpu"], machine["memory"]))
    L.append("- Load average (1, 5, 15 min) at start: %s; at the end: %s" % (load_start, load_end))
    L.append("- OS: %s" % machine["os"])
    L.append("- ParaView %s; MPI: %s; OpenGL renderer: %s" % (machine["paraview"], machine["mpi"], machine["opengl"]))
    L.append("- Environment of the runs: LP_NUM_THREADS=%s; without pvpython's `OMPI_*`/`PMIX_*` "
             "variables%s" % (env.get("LP_NUM_THREADS", "(unset)"),
                              "; as root with OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
                              if env.get("OMPI_ALLOW_RUN_AS_ROOT") else ""))
    if "git" in machine:
        L.append("- Source revision: %s" % machine["git"])
    ex = display_path(args.example)
    if machine.get("example_start") == machine.get("example_end"):
        L.append("- Example `%s`: %s" % (ex, machine.get("example_start")))
    else:
        L.append("- Example `%s` CHANGED during the runs: %s at the start, %s at the end" % (
            ex, machine.get("example_start"), machine.get("example_end")))
    L.append("")
    L.append("### Command")
    L.append("")
    L.append("Run in `%s`:" % os.getcwd())
    L.append("")
    L.append("```sh")
    L.append(invocation)
    L.append("```")
    L.append("")
    for cam in args.camera_list:
        L.append("### Camera %s" % cam)
        L.append("")
        L.append(md_table(*table(results, cam, args.pixel_tolerance)))
        L.append("")
    L.append("### Notes on the columns")
    L.append("")
    for n in notes_text(args, nproc, env):
        L.append("- " + n)
    L.append("")
    L.append("### Runs")
    L.append("")
    L.append("Each configuration ran once. Outputs (screenshots, stats JSON, stdout/stderr) are in "
             "`%s`%s." % (display_path(args.outdir), "; side-by-side pictures: " + ", ".join(
                 "`%s`" % display_path(m) for m in montages) if montages else ""))
    L.append("")
    L.append("```sh")
    for r in results:
        L.append(r["command"])
    L.append("```")
    L.append("")
    L.append("How quiet the machine was: before each run the script waited up to %g s for fewer "
             "than 0.25 cores to be busy (\"waited\", \"busy before\" = busy cores over the last 2 s "
             "of that wait); \"other CPU s\" = CPU seconds that other processes of the machine used "
             "while the run ran (from /proc/stat, minus the run's own)." % args.quiet_wait)
    L.append("")
    L.append(md_table(["run", "status", "waited s", "busy before (cores)", "load avg before",
                       "wall s", "CPU s", "other CPU s"],
                      [[r["name"], status_text(r), fmt(r.get("waited_seconds"), 0),
                        fmt(r.get("busy_before"), 2), r.get("load_before") or "n/a",
                        fmt(r.get("wall_seconds"), 1), fmt(r.get("cpu_seconds"), 1),
                        fmt(r.get("other_cpu_seconds"), 1)] for r in results]))
    L.append("")
    flagged = [r for r in results if not r["ok"] or r["error_lines"]]
    if flagged:
        L.append("### Failed runs and runs with error output")
        L.append("")
        for r in flagged:
            L.append("- **%s**: %s." % (r["name"], status_text(r)))
            lines = r["error_lines"][:8] if r["ok"] else (r["tail"] or ["(no output)"])
            if r["ok"] and len(r["error_lines"]) > 8:
                lines = lines + ["... (%d more distinct error lines)" % (len(r["error_lines"]) - 8)]
            if lines:
                L.append("")
                L.append("  ```")
                for l in lines:
                    L.append("  " + l[:300])
                L.append("  ```")
        L.append("")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(L))


# --------------------------------------------------------------------------------------------


def main(argv):
    args = parse_args(argv)
    invocation = invocation_command()
    started = datetime.datetime.now().astimezone()
    args.previous_invocation = None
    try:
        with open(os.path.join(os.path.abspath(args.outdir), "summary.json")) as f:
            prev = json.load(f)
            args.previous_invocation = prev.get("measured_by") or prev.get("invocation") or None
    except (OSError, ValueError):
        pass
    load_start = loadavg()
    outdir = os.path.abspath(args.outdir)
    os.makedirs(outdir, exist_ok=True)
    wrapper = os.path.join(outdir, "udp_wrapper.py")
    with open(wrapper, "w") as f:
        f.write(UDP_WRAPPER)

    env = mpi_run_environment()
    env.setdefault("LP_NUM_THREADS", "0")
    display_prefix = []
    if not os.environ.get("DISPLAY"):
        display_prefix = [display_path(WITH_DISPLAY)]
        print("note: DISPLAY is not set: each run goes through %s (Xvfb); run the whole script "
              "under it instead to use one X server" % display_prefix[0], file=sys.stderr)

    machine = machine_info(args.mpiexec)
    machine["example_start"] = example_version(args.example)
    nproc = nproc_int(machine)
    plan = planned_configs(args)
    print("compare_paraview_volume: %s" % invocation)
    print("machine: %s CPUs, %s, %s; %s; ParaView %s; GL %s" % (
        machine["nproc"], machine["cpu"], machine["memory"], machine["mpi"], machine["paraview"],
        machine["opengl"]))
    print("date: %s; load average %s; %d runs; LP_NUM_THREADS=%s" % (
        started.isoformat(timespec="seconds"), load_start, len(plan), env["LP_NUM_THREADS"]))
    print(flush=True)

    t_all = time.monotonic()
    results = [execute(args, cfg, outdir, env, wrapper, nproc, display_prefix) for cfg in plan]
    finished = datetime.datetime.now().astimezone()
    load_end = loadavg()
    machine["example_end"] = example_version(args.example)
    if machine["example_end"] != machine["example_start"]:
        print("warning: %s changed while the runs ran (%s -> %s)" % (
            display_path(args.example), machine["example_start"], machine["example_end"]), flush=True)
    print("all runs: %.1f s" % (time.monotonic() - t_all), flush=True)

    montages = []
    for cam in args.camera_list:
        ok = [r for r in results if r["camera"] == cam and r["ok"]]
        out = os.path.join(outdir, "montage-%s.png" % cam)
        if ok and write_montage([r["png"] for r in ok], ["%s, %d rank(s)" % (r["label"], r["ranks"]) for r in ok], out):
            montages.append(out)

    print_report(results, args, nproc, env)
    summary = {"invocation": invocation, "started": started.isoformat(), "finished": finished.isoformat(),
               "measured_by": (args.previous_invocation or invocation) if any(r["reused"] for r in results)
               else invocation,
               "machine": machine, "load_average": {"start": load_start, "end": load_end},
               "runs": [{k: v for k, v in r.items()} for r in results]}
    for cam in args.camera_list:
        summary["table " + cam] = dict(zip(("head", "rows"), table(results, cam, args.pixel_tolerance)))
    with open(os.path.join(outdir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    if args.markdown:
        write_markdown(args.markdown, args, invocation, started, finished, machine, results, nproc,
                       env, load_start, load_end, montages)
        print()
        print("wrote %s" % args.markdown, flush=True)
    return 0 if any(r["ok"] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
