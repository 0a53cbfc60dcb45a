#!/usr/bin/env pvpython
"""Benchmark hybrid-render's mapper against VTK's unstructured-grid volume mappers.

Run from the repository root with ParaView's Python and an X display:

    xvfb-run -a pvpython scripts/benchmark.py [options]

For each mapper (default: hybrid, bunyk, projected-tetra) the script runs

    /usr/bin/time -v <binary> --mapper M --dataset enzo --cells N --size WxH --samples S \
        --tf TF --camera CAM --threads T --frames F --output OUTDIR/M.png --stats OUTDIR/M.json

so every mapper renders the same generated mesh, camera, transfer function and image size.
It collects the last window render time (with --frames >= 2 a warm frame), the hybrid
mapper's own frame time and phases, peak RSS and process wall time, compares the images
pairwise (RMSE and max abs difference over RGB in 0..255 units) and prints the tables;
--markdown FILE also writes them, with the commands and the machine, as a Markdown section.

Exit status: 0 (even if a VTK mapper failed), 1 if the hybrid mapper failed, 2 on bad options.
"""

import argparse
import datetime
import json
import math
import os
import shlex
import subprocess
import sys
import time

import numpy
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchcommon import (TIME_BIN, add_hybrid_render_options, base_machine_info,  # noqa: E402
                         cpu_models, display_path, fmt, git_revision, invocation_command,
                         load_run_outputs, md_table, parse_time_report, positive_int, run_text,
                         split_time_output, tail_lines, text_table)

SCRIPT_DIR = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.dirname(SCRIPT_DIR)
KNOWN_MAPPERS = ("hybrid", "bunyk", "projected-tetra")
# The keys of machine_info() in the order summary.json has always had them.
MACHINE_KEYS = ("nproc", "cpu", "logical_cpus_in_cpuinfo", "memory", "os", "vtk", "paraview",
                "opengl", "git")


# --------------------------------------------------------------------------------------------
# Options


def non_negative_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError("expected an integer, got %r" % text)
    if v < 0:
        raise argparse.ArgumentTypeError("expected a non-negative integer, got %r" % text)
    return v


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="benchmark.py",
        description="Compare hybrid-render's mapper with VTK's Bunyk ray caster and projected "
        "tetrahedra on the same mesh, camera, transfer function and image.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_hybrid_render_options(p, os.path.join(REPO_ROOT, "build", "bin", "hybrid-render"),
                              "samples per ray (hybrid mapper only)")
    p.add_argument("--tf", default="medium",
                   help="transfer function preset (most-dense, dense, medium, light, most-light)")
    p.add_argument("--camera", default="zoom-out", help="camera preset (zoom-out, mid-zoom, zoom-in)")
    p.add_argument("--threads", type=non_negative_int, default=2,
                   help="threads for hybrid and bunyk (0 = all)")
    p.add_argument("--frames", type=positive_int, default=2,
                   help="frames rendered per run; the last one is timed (>= 2: a warm frame)")
    p.add_argument("--outdir", default="bench-out",
                   help="directory for the images, stats JSON and per-run logs")
    p.add_argument("--markdown", metavar="FILE", default=None,
                   help="also write a Markdown results section to FILE")
    p.add_argument("--mappers", default="hybrid,bunyk,projected-tetra",
                   help="comma-separated mappers to run, in order")
    p.add_argument("--timeout", type=float, default=0,
                   help="seconds after which a run is killed and recorded as failed (0 = none)")
    args = p.parse_args(argv)

    mappers = [m.strip() for m in args.mappers.split(",") if m.strip()]
    if not mappers:
        p.error("--mappers: no mapper given")
    bad = [m for m in mappers if m not in KNOWN_MAPPERS]
    if bad:
        p.error("--mappers: unknown mapper(s) %s (known: %s)" % (", ".join(bad), ", ".join(KNOWN_MAPPERS)))
    if len(set(mappers)) != len(mappers):
        p.error("--mappers: a mapper is listed twice")
    args.mapper_list = mappers
    if args.frames < 2:
        print("benchmark.py: warning: --frames %d: the timed frame is the first (cold) one, which "
              "includes OpenGL context creation and VTK's precomputation" % args.frames,
              file=sys.stderr)
    return args


# --------------------------------------------------------------------------------------------
# Helpers


def run_text_quiet(cmd):
    """run_text without the command's error output in the text."""
    return run_text(cmd, stderr=subprocess.DEVNULL)


def machine_info():
    info = base_machine_info(run_text_quiet)
    models = cpu_models()
    if models:
        info["logical_cpus_in_cpuinfo"] = len(models)
    try:
        from vtkmodules.vtkCommonCore import vtkVersion
        info["vtk"] = vtkVersion.GetVTKVersion()
    except ImportError:
        info["vtk"] = "unknown"
    info["opengl"] = opengl_renderer()
    rev = git_revision(REPO_ROOT, run=run_text_quiet)
    if rev:
        info["git"] = rev
    return {k: info[k] for k in MACHINE_KEYS if k in info}


def opengl_renderer():
    """OpenGL renderer string of this display (under Xvfb: Mesa's llvmpipe, i.e. CPU)."""
    try:
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL factories)
        from vtkmodules.vtkRenderingCore import vtkRenderWindow
        if not os.environ.get("DISPLAY"):
            return "unknown (no DISPLAY)"
        w = vtkRenderWindow()
        w.SetOffScreenRendering(1)
        w.SetSize(8, 8)
        w.Render()
        caps = w.ReportCapabilities() or ""
        w.Finalize()
        for line in caps.splitlines():
            if "OpenGL renderer string" in line:
                return line.split(":", 1)[1].strip()
    except Exception:  # noqa: BLE001  (informational only)
        pass
    return "unknown"


# --------------------------------------------------------------------------------------------
# Running the mappers


def mapper_command(args, binary, mapper, outdir):
    return [binary, "--mapper", mapper, "--dataset", "enzo", "--cells", str(args.cells),
            "--size", args.size, "--samples", str(args.samples), "--tf", args.tf,
            "--camera", args.camera, "--threads", str(args.threads), "--frames", str(args.frames),
            "--output", os.path.join(outdir, mapper + ".png"),
            "--stats", os.path.join(outdir, mapper + ".json")]


def run_mapper(args, binary, mapper, outdir):
    cmd = mapper_command(args, binary, mapper, outdir)
    png, stats = cmd[-3], cmd[-1]
    # A stale image or JSON from an earlier run must not pass for this run's output.
    for f in (png, stats):
        if os.path.exists(f):
            os.remove(f)
    full = [TIME_BIN, "-v"] + cmd
    r = {"mapper": mapper, "command": shlex.join(cmd), "png": png, "stats_file": stats,
         "ok": False, "error": None, "stderr_tail": []}
    print("== %s: %s" % (mapper, shlex.join(full)), flush=True)
    t0 = time.monotonic()
    try:
        # pvpython starts an MPI singleton and exports OMPI_*/PMIX_* variables: inherited, they
        # would make hybrid-render believe mpiexec launched it. Run it without them.
        env = {k: v for k, v in os.environ.items()
               if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "ORTE_", "PRTE_", "PMI_"))}
        proc = subprocess.run(full, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True, errors="replace", env=env,
                              timeout=args.timeout if args.timeout > 0 else None)
        rc, out, err = proc.returncode, proc.stdout, proc.stderr
    except subprocess.TimeoutExpired as e:
        rc = None
        out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        err = e.stderr.decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or "")
        r["error"] = "killed after the --timeout of %g s" % args.timeout
    except OSError as e:
        rc, out, err = None, "", ""
        r["error"] = "could not start %s: %s" % (TIME_BIN, e)
    r["script_wall_seconds"] = time.monotonic() - t0
    r["returncode"] = rc
    prog_err, time_report = split_time_output(err)
    r.update(parse_time_report(time_report))
    with open(os.path.join(outdir, mapper + ".stdout.txt"), "w") as f:
        f.write(out)
    with open(os.path.join(outdir, mapper + ".stderr.txt"), "w") as f:
        f.write(err)

    if r["error"] is None and rc != 0:
        if "signal" in r:
            r["error"] = "terminated by signal %d" % r["signal"]
        else:
            r["error"] = "exit status %s" % r.get("exit_status", rc)
    load_run_outputs(r, stats, png, "exit status 0 but no image %s" % png)
    if r["error"] is None:
        r["ok"] = True
        s = r["stats"]
        r["frame_seconds"] = s.get("render_window_seconds")
        r["load_seconds"] = s.get("load_seconds")
        # Only the hybrid mapper measures its own frame (VTK's mappers write total_seconds 0).
        if mapper == "hybrid":
            r["internal_seconds"] = s.get("total_seconds")
    else:
        r["stderr_tail"] = tail_lines(prog_err, 15) or tail_lines(out, 15)
        print("   FAILED (%s); last stderr lines:" % r["error"], flush=True)
        for l in r["stderr_tail"]:
            print("     " + l)
    if r["ok"]:
        print("   ok: last window render %.4f s, process wall %s s, peak RSS %s MiB"
              % (r["frame_seconds"], fmt(r.get("wall_seconds"), 2), fmt_mib(r.get("max_rss_kib"))),
              flush=True)
    return r


# --------------------------------------------------------------------------------------------
# Images


def load_png(path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    reader = vtkPNGReader()
    if not reader.CanReadFile(path):
        raise ValueError("not a readable PNG: %s" % path)
    reader.SetFileName(path)
    reader.Update()
    img = reader.GetOutput()
    nx, ny, _ = img.GetDimensions()
    scalars = img.GetPointData().GetScalars()
    if scalars is None:
        raise ValueError("no pixel data in %s" % path)
    a = vtk_to_numpy(scalars).reshape(ny, nx, -1)
    if a.shape[2] == 1 or a.shape[2] == 2:  # grey (+ alpha)
        a = numpy.repeat(a[:, :, :1], 3, axis=2)
    return a[:, :, :3].astype(numpy.float64)  # VTK's PNGs are 8 bit: 0..255


def image_summary(a):
    covered = numpy.any(a > 0, axis=2)
    return {"mean": float(a.mean()), "covered_percent": 100.0 * float(covered.mean()),
            "shape": "%dx%d" % (a.shape[1], a.shape[0])}


def compare_images(results):
    images = {}
    for r in results:
        if not r["ok"]:
            continue
        try:
            images[r["mapper"]] = load_png(r["png"])
            r["image"] = image_summary(images[r["mapper"]])
        except Exception as e:  # noqa: BLE001
            r["image_error"] = str(e)
    names = [r["mapper"] for r in results if r["mapper"] in images]
    pairs = []
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            a, b = images[names[i]], images[names[j]]
            p = {"a": names[i], "b": names[j]}
            if a.shape != b.shape:
                p["error"] = "sizes differ (%s vs %s)" % (a.shape, b.shape)
            else:
                d = a - b
                p["rmse"] = math.sqrt(float(numpy.mean(d * d)))
                p["max_abs"] = float(numpy.max(numpy.abs(d)))
                p["mean_abs"] = float(numpy.mean(numpy.abs(d)))
                p["over_10_percent"] = 100.0 * float(numpy.mean(numpy.max(numpy.abs(d), axis=2) > 10))
            pairs.append(p)
    return pairs


# --------------------------------------------------------------------------------------------
# Tables


def fmt_mib(kib):
    return "n/a" if kib is None else "%.1f" % (kib / 1024.0)


def results_rows(results):
    head = ["mapper", "status", "frame s (last window render)", "hybrid internal frame s",
            "load s", "peak RSS MiB", "process wall s"]
    rows = []
    for r in results:
        rows.append([r["mapper"], "ok" if r["ok"] else "FAILED: " + r["error"],
                     fmt(r.get("frame_seconds")), fmt(r.get("internal_seconds")),
                     fmt(r.get("load_seconds")), fmt_mib(r.get("max_rss_kib")),
                     fmt(r.get("wall_seconds"), 2)])
    return head, rows


def image_rows(results):
    head = ["mapper", "image", "mean RGB (0..255)", "non-black pixels %"]
    rows = []
    for r in results:
        if "image" in r:
            im = r["image"]
            rows.append([r["mapper"], display_path(r["png"]), "%.2f" % im["mean"],
                         "%.1f" % im["covered_percent"]])
        elif r["ok"]:
            rows.append([r["mapper"], display_path(r["png"]), "unreadable: " + r.get("image_error", "?"), ""])
    return head, rows


def rmse_rows(pairs):
    head = ["pair", "RMSE (RGB, 0..255)", "max abs diff", "mean abs diff", "% of pixels with a channel off by > 10"]
    rows = []
    for p in pairs:
        name = "%s vs %s" % (p["a"], p["b"])
        if "error" in p:
            rows.append([name, p["error"], "", "", ""])
        else:
            rows.append([name, "%.3f" % p["rmse"], "%.0f" % p["max_abs"], "%.3f" % p["mean_abs"],
                         "%.2f" % p["over_10_percent"]])
    return head, rows


def speedup_rows(results):
    by = {r["mapper"]: r for r in results}
    head = ["comparison", "speed-up (other / hybrid, last window render)"]
    rows = []
    h = by.get("hybrid")
    for other in ("bunyk", "projected-tetra"):
        if other not in by:
            continue
        o = by[other]
        name = "hybrid over %s" % other
        if h is None or not h["ok"] or not o["ok"]:
            rows.append([name, "n/a (a run failed)"])
        elif not h["frame_seconds"] or h["frame_seconds"] <= 0:
            rows.append([name, "n/a (hybrid frame time is 0)"])
        else:
            rows.append([name, "%.2fx (%.4f s / %.4f s)"
                         % (o["frame_seconds"] / h["frame_seconds"], o["frame_seconds"], h["frame_seconds"])])
    return head, rows


def phase_rows(results):
    h = next((r for r in results if r["mapper"] == "hybrid" and r["ok"]), None)
    if h is None:
        return None
    s = h["stats"]
    phases = s.get("phases") or {}
    total = s.get("total_seconds")
    head = ["phase", "seconds", "% of internal frame"]
    rows = []
    for name, sec in phases.items():
        pct = "%.1f" % (100.0 * sec / total) if total else "n/a"
        rows.append([name, "%.4f" % sec, pct])
    rows.append(["total (internal frame)", fmt(total), "100.0" if total else "n/a"])
    return head, rows


def hybrid_facts(results):
    h = next((r for r in results if r["mapper"] == "hybrid" and r["ok"]), None)
    if h is None:
        return []
    s = h["stats"]
    facts = []
    for key, label in (("threads", "threads"), ("smp_backend", "SMP backend"),
                       ("samples", "samples taken"), ("samples_per_ray", "samples per ray"),
                       ("partials", "partial composites"), ("input_cells", "cells")):
        if key in s:
            facts.append("%s: %s" % (label, s[key]))
    if "cells" in s and isinstance(s["cells"], dict):
        c = s["cells"]
        facts.append("cells culled: %s (frustum), %s (opacity); sampled: %s"
                     % (c.get("culled_frustum"), c.get("culled_opacity"), c.get("sampled")))
    if "peak_sample_bytes" in s:
        facts.append("peak sample storage: %.2f MiB" % (s["peak_sample_bytes"] / 1048576.0))
    return facts


# --------------------------------------------------------------------------------------------
# Markdown


def write_markdown(path, args, invocation, started, finished, machine, results, pairs):
    L = []
    L.append("## Benchmark results")
    L.append("")
    L.append("Date: %s (finished %s)." % (started.isoformat(timespec="seconds"),
                                          finished.isoformat(timespec="seconds")))
    L.append("")
    L.append("Configuration: generated Enzo-like mesh with `--cells %d` (%s cells), image %s, "
             "`--samples %d` (hybrid only), `--tf %s`, `--camera %s`, `--threads %d` (hybrid and "
             "bunyk; projected-tetra draws through OpenGL), `--frames %d`: the timed frame is the "
             "last window render%s."
             % (args.cells, cells_text(results), args.size, args.samples, args.tf, args.camera,
                args.threads, args.frames,
                ", a warm frame" if args.frames >= 2 else " (the first, cold frame)"))
    L.append("")
    L.append("Benchmark command (run in `%s`):" % os.getcwd())
    L.append("")
    L.append("```sh")
    L.append(invocation)
    L.append("```")
    L.append("")
    L.append("hybrid-render commands (each run as `/usr/bin/time -v <command>`):")
    L.append("")
    L.append("```sh")
    for r in results:
        L.append(r["command"])
    L.append("```")
    L.append("")
    L.append("### Machine")
    L.append("")
    L.append("- CPUs (`nproc`): %s" % machine["nproc"])
    L.append("- CPU model: %s" % machine["cpu"])
    L.append("- Memory: %s" % machine["memory"])
    L.append("- OpenGL renderer: %s" % machine["opengl"])
    L.append("- OS: %s" % machine["os"])
    L.append("- ParaView %s (VTK %s)" % (machine["paraview"], machine["vtk"]))
    if "git" in machine:
        L.append("- Source revision: %s" % machine["git"])
    L.append("")
    L.append("### Timings")
    L.append("")
    L.append(md_table(*results_rows(results)))
    L.append("")
    L.append("Frame s is `render_window_seconds` from the stats JSON (wall time of the last "
             "`vtkRenderWindow::Render()`, including OpenGL); hybrid internal frame s is the "
             "mapper's own `total_seconds`. Peak RSS and process wall time are from "
             "`/usr/bin/time -v` and cover the whole process (mesh generation, all frames, "
             "image capture and output).")
    L.append("")
    L.append(md_table(*speedup_rows(results)))
    L.append("")
    failed = [r for r in results if not r["ok"]]
    if failed:
        L.append("### Failed runs")
        L.append("")
        for r in failed:
            L.append("- **%s**: %s. Last stderr lines:" % (r["mapper"], r["error"]))
            L.append("")
            L.append("  ```")
            for l in r["stderr_tail"] or ["(empty)"]:
                L.append("  " + l)
            L.append("  ```")
        L.append("")
    L.append("### Image agreement")
    L.append("")
    if pairs:
        L.append(md_table(*rmse_rows(pairs)))
        L.append("")
        L.append("RMSE and differences over the RGB channels of the PNGs, in 0..255 units.")
        L.append("")
    else:
        L.append("Fewer than two images: no comparison.")
        L.append("")
    ih, ir = image_rows(results)
    if ir:
        L.append(md_table(ih, ir))
        L.append("")
    ph = phase_rows(results)
    L.append("### Hybrid mapper phases (timed frame)")
    L.append("")
    if ph:
        L.append(md_table(*ph))
        L.append("")
        facts = hybrid_facts(results)
        if facts:
            L.extend("- " + f for f in facts)
            L.append("")
    else:
        L.append("The hybrid mapper did not run successfully: no phases.")
        L.append("")
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(L))


def cells_text(results):
    for r in results:
        if r["ok"] and "input_cells" in r["stats"]:
            return "%d" % r["stats"]["input_cells"]
    return "n/a"


# --------------------------------------------------------------------------------------------


def main(argv):
    args = parse_args(argv)
    invocation = invocation_command()
    started = datetime.datetime.now().astimezone()

    binary = args.binary
    if not os.path.isfile(binary) or not os.access(binary, os.X_OK):
        print("benchmark.py: --binary %s is not an executable file" % binary, file=sys.stderr)
        return 1
    if not os.access(TIME_BIN, os.X_OK):
        print("benchmark.py: %s (GNU time) is needed for -v" % TIME_BIN, file=sys.stderr)
        return 1
    if not os.environ.get("DISPLAY"):
        print("benchmark.py: warning: DISPLAY is not set; ParaView's VTK needs X (run under "
              "xvfb-run -a)", file=sys.stderr)
    binary = display_path(binary)
    if os.sep not in binary:
        binary = os.path.join(".", binary)
    outdir = display_path(args.outdir)
    os.makedirs(outdir, exist_ok=True)

    machine = machine_info()
    print("benchmark: %s" % invocation)
    print("machine: %s CPUs (nproc), %s, %s, OpenGL %s"
          % (machine["nproc"], machine["cpu"], machine["memory"], machine["opengl"]))
    print("date: %s" % started.isoformat(timespec="seconds"))
    print(flush=True)

    results = [run_mapper(args, binary, m, outdir) for m in args.mapper_list]
    pairs = compare_images(results)
    finished = datetime.datetime.now().astimezone()

    print()
    print("Timings (frame = last window render%s):" % (", warm" if args.frames >= 2 else ", cold"))
    print(text_table(*results_rows(results)))
    print()
    print("Image agreement (RGB, 0..255):")
    if pairs:
        print(text_table(*rmse_rows(pairs)))
    else:
        print("fewer than two images: no comparison")
    ih, ir = image_rows(results)
    if ir:
        print()
        print(text_table(ih, ir))
    sh, sr = speedup_rows(results)
    if sr:
        print()
        print("Speed-up:")
        print(text_table(sh, sr))
    ph = phase_rows(results)
    if ph:
        print()
        print("Hybrid phases (timed frame):")
        print(text_table(*ph))
    for r in results:
        if not r["ok"]:
            print()
            print("%s FAILED: %s" % (r["mapper"], r["error"]))
            for l in r["stderr_tail"]:
                print("  " + l)

    summary = {"invocation": invocation, "started": started.isoformat(), "machine": machine,
               "results": [{k: v for k, v in r.items()} for r in results], "image_pairs": pairs}
    with open(os.path.join(outdir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    if args.markdown:
        write_markdown(args.markdown, args, invocation, started, finished, machine, results, pairs)
        print()
        print("wrote %s" % args.markdown)

    hybrid = next((r for r in results if r["mapper"] == "hybrid"), None)
    if hybrid is not None and not hybrid["ok"]:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
