#!/usr/bin/env pvpython
"""Speed benchmark of hybrid-render: scenes A-D, several binaries, one run, lower bounds.

Run from the repository root with ParaView's Python and an X display:

    xvfb-run -a -s "-noreset" pvpython scripts/benchmark_speed.py \\
        --cli today=/path/to/old/hybrid-render --cli new=build/bin/hybrid-render \\
        [--scenes A,B,C,D] [--repeats 3] [--markdown FILE] [--quick]

Scenes (docs/BENCHMARK-SPEED.md; --quick shrinks them to validate the script in seconds):

    A  Enzo-like mesh, 1M cells, --camera zoom-out
    B  Enzo-like mesh, 10M cells, --camera zoom-out
    C  scripts/make_large_cell_mesh.py's refined sphere in a box, 64K tetrahedra, zoom-out
    D  Enzo-like mesh, 1M cells, --camera zoom-in

all with --tf medium, 1024x1024, 1000 samples per ray. Each repeat runs every scene with every
binary (the binaries' order rotated from one repeat to the next, so a drift of the machine
falls on all of them alike), each run a fresh hybrid-render process:

    <binary> <scene> --size WxH --samples S --threads T --frames 2 --stats F.json

- the main run at --threads (2): the last (warm) frame's time, phases, counters, and the
  process's peak RSS (/usr/bin/time -v, see benchcommon.run_timed);
- the same at --scaling-threads (1): the assessment phase's ns per input cell and the
  assessment and sampling phases' speed-ups from 1 to 2 threads (sampling = the frame's
  sample_small_cells + sample_large_cells steps);
- once per scene and binary, --frames 1 and --frames 2 under an allocation counter
  (scripts/alloc_counter.c, LD_PRELOAD): what the second frame allocated and how many new pages
  it touched (minor page faults), i.e. whether a second frame re-allocates.

A lower bound of each frame is computed from its own counters with per-operation costs given
as options (pixel tests, samples, cell assessments, cell setups; divided by the threads):
the report shows frame time / lower bound. The phase table takes the phases generically
(whatever names the stats JSON has); the assessment and sampling times are the sums of the
phases named by --assess-phases and --sample-phases that the stats JSON has.

Writes a Markdown report (--markdown) with medians and minima of the repeats and the ratios of
every binary to the baseline (the first --cli) within this run, and a JSON with every raw run.

Exit status: 0 when every run succeeded, 1 when a run failed or a binary is missing (the
report is still written), 2 on bad options.
"""

import argparse
import datetime
import hashlib
import json
import os
import shlex
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchcommon import (TIME_BIN, base_machine_info, child_environment,  # noqa: E402
                         display_path, fmt, git_revision, invocation_command, load_run_outputs,
                         loadavg, machine_busy_seconds, md_table, parse_size, positive_int,
                         run_timed, tail_lines, text_table, wait_quiet)

SCRIPT_DIR = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.dirname(SCRIPT_DIR)
DEFAULT_BINARY = os.path.join(REPO_ROOT, "build", "bin", "hybrid-render")
ALLOC_COUNTER_SOURCE = os.path.join(SCRIPT_DIR, "alloc_counter.c")
PAGE_SIZE = os.sysconf("SC_PAGE_SIZE")
MIB = 1048576.0

# The scenes: full size and --quick size (cells of the Enzo-like mesh, or tetrahedra of the
# generated large-cell mesh).
SCENES = {
    "A": {"title": "Enzo-like mesh, zoom-out", "kind": "enzo", "cells": 1000000,
          "quick": 30000, "camera": "zoom-out"},
    "B": {"title": "Enzo-like mesh, zoom-out", "kind": "enzo", "cells": 10000000,
          "quick": 150000, "camera": "zoom-out"},
    "C": {"title": "large cells: refined sphere in a box, zoom-out", "kind": "mesh",
          "cells": 64000, "quick": 8000, "camera": "zoom-out"},
    "D": {"title": "Enzo-like mesh, zoom-in", "kind": "enzo", "cells": 1000000,
          "quick": 30000, "camera": "zoom-in"},
}
QUICK = {"size": "256x256", "samples": 200, "repeats": 2}
FULL = {"size": "1024x1024", "samples": 1000, "repeats": 3}


# --------------------------------------------------------------------------------------------
# Options


def cli_arg(text):
    label, sep, path = text.partition("=")
    if not sep or not label.strip() or not path.strip():
        raise argparse.ArgumentTypeError("expected LABEL=PATH, got %r" % text)
    return label.strip(), path.strip()


def name_list(text):
    names = [x.strip() for x in text.split(",") if x.strip()]
    if not names:
        raise argparse.ArgumentTypeError("expected comma-separated names, got %r" % text)
    return names


def non_negative_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("expected a number, got %r" % text)
    if v < 0:
        raise argparse.ArgumentTypeError("expected a non-negative number, got %r" % text)
    return v


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="benchmark_speed.py",
        description="Speed benchmark of hybrid-render binaries on scenes A-D "
        "(docs/BENCHMARK-SPEED.md).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--cli", type=cli_arg, action="append", metavar="LABEL=PATH",
                   help="a hybrid-render to measure, repeatable; the first is the baseline of "
                   "the ratios (default: build=build/bin/hybrid-render)")
    p.add_argument("--scenes", type=name_list, default=list(SCENES),
                   help="comma-separated scenes among %s" % ",".join(SCENES))
    p.add_argument("--quick", action="store_true",
                   help="validation mode: small meshes, %s, %d samples, %d repeats (unless given)"
                   % (QUICK["size"], QUICK["samples"], QUICK["repeats"]))
    p.add_argument("--repeats", type=positive_int, default=None,
                   help="runs of each scene and binary (default %d, --quick %d)"
                   % (FULL["repeats"], QUICK["repeats"]))
    p.add_argument("--size", type=parse_size, default=None,
                   help="image size WxH (default %s, --quick %s)" % (FULL["size"], QUICK["size"]))
    p.add_argument("--samples", type=positive_int, default=None,
                   help="samples per ray (default %d, --quick %d)"
                   % (FULL["samples"], QUICK["samples"]))
    p.add_argument("--tf", default="medium", help="transfer function preset of every scene")
    p.add_argument("--threads", type=positive_int, default=2, help="threads of the main runs")
    p.add_argument("--scaling-threads", type=int, default=1,
                   help="threads of the scaling runs (0: no scaling runs)")
    p.add_argument("--scaling-scenes", type=name_list, default=None,
                   help="scenes that get scaling runs (default: all of --scenes)")
    p.add_argument("--frames", type=positive_int, default=2,
                   help="frames per run; the last is reported (>= 2: a warm frame)")
    p.add_argument("--time-field", default="render_window_seconds",
                   help="stats JSON member that is the frame time of the tables "
                   "(render_window_seconds: the window render, total_seconds: the mapper's own)")
    p.add_argument("--assess-phases", type=name_list, default=["assess"],
                   help="phases whose sum is the assessment time (those the stats JSON has)")
    p.add_argument("--sample-phases", type=name_list,
                   default=["sample_small_cells", "sample_large_cells"],
                   help="phases whose sum is the sampling time (those the stats JSON has; add "
                   "'sample' to compare with a binary older than the frame's steps)")
    p.add_argument("--pixel-test-fields", type=name_list, default=["pixel_tests"],
                   help="stats JSON members counting pixel tests (dotted for nested); when none "
                   "is there the lower bound counts one pixel test per sample")
    p.add_argument("--lb-pixel-ns", type=non_negative_float, default=1.0,
                   help="lower bound: ns per pixel test")
    p.add_argument("--lb-sample-ns", type=non_negative_float, default=1.0,
                   help="lower bound: ns per sample")
    p.add_argument("--lb-assess-ns", type=non_negative_float, default=20.0,
                   help="lower bound: ns per input cell assessed")
    p.add_argument("--lb-setup-ns", type=non_negative_float, default=30.0,
                   help="lower bound: ns per sampled cell's setup")
    p.add_argument("--no-alloc-check", action="store_true",
                   help="skip the --frames 1 / --frames 2 allocation runs")
    p.add_argument("--mesh-c", metavar="FILE.vtu", default=None,
                   help="scene C's mesh (point array 'field'); default: generated into --outdir")
    p.add_argument("--mesh-tets", type=positive_int, default=None,
                   help="tetrahedra of the generated scene C mesh (default %d, --quick %d)"
                   % (SCENES["C"]["cells"], SCENES["C"]["quick"]))
    p.add_argument("--quiet-wait", type=non_negative_float, default=0,
                   help="before each run wait up to this many seconds for the machine to be idle")
    p.add_argument("--timeout", type=non_negative_float, default=1800,
                   help="seconds after which a run is killed and recorded as failed (0 = none)")
    p.add_argument("--outdir", default="bench-speed-out",
                   help="directory for the stats JSON, logs, the scene C mesh and speed.json")
    p.add_argument("--markdown", metavar="FILE", default=None, help="also write the report here")
    p.add_argument("--json", metavar="FILE", default=None,
                   help="every raw run and the summary (default OUTDIR/speed.json)")
    p.add_argument("--list", action="store_true", help="print the planned runs and exit")
    args = p.parse_args(argv)

    mode = QUICK if args.quick else FULL
    args.repeats = args.repeats or mode["repeats"]
    args.size = args.size or mode["size"]
    args.samples = args.samples or mode["samples"]
    bad = [s for s in args.scenes if s not in SCENES]
    if bad:
        p.error("--scenes: unknown %s (known: %s)" % (", ".join(bad), ", ".join(SCENES)))
    if len(set(args.scenes)) != len(args.scenes):
        p.error("--scenes: a scene is listed twice")
    if args.scaling_scenes is None:
        args.scaling_scenes = list(args.scenes)
    bad = [s for s in args.scaling_scenes if s not in args.scenes]
    if bad:
        p.error("--scaling-scenes: %s not in --scenes" % ", ".join(bad))
    if args.scaling_threads < 0:
        p.error("--scaling-threads: expected >= 0")
    if args.scaling_threads == args.threads:
        p.error("--scaling-threads equals --threads: nothing to compare")
    args.cli = args.cli or [("build", DEFAULT_BINARY)]
    labels = [l for l, _ in args.cli]
    if len(set(labels)) != len(labels):
        p.error("--cli: a label is used twice")
    if args.frames < 2:
        print("benchmark_speed.py: warning: --frames %d: the reported frame is the first (cold) "
              "one" % args.frames, file=sys.stderr)
    return args


# --------------------------------------------------------------------------------------------
# Scenes and runs


def scene_cells(args, name):
    sc = SCENES[name]
    if name == "C" and args.mesh_tets:
        return args.mesh_tets
    return sc["quick"] if args.quick else sc["cells"]


def mesh_c(args, outdir):
    """Scene C's mesh: --mesh-c, or made by make_large_cell_mesh.py (kept in outdir; the
    generator is deterministic, so a file made by the same command is reused)."""
    if args.mesh_c:
        return {"path": args.mesh_c, "generated": False}
    tets = scene_cells(args, "C")
    path = os.path.join(outdir, "large-cells-%d.vtu" % tets)
    info = os.path.join(outdir, "large-cells-%d.json" % tets)
    gen_args = ["--output", path, "--tets", str(tets), "--info", info]
    command = " ".join(["make_large_cell_mesh.py"] + gen_args)
    try:
        with open(info) as f:
            made = json.load(f)
        if os.path.isfile(path) and made["parameters"].get("command") == command \
                and not made.get("failures"):
            print("== scene C mesh: reusing %s" % path, flush=True)
            return {"path": path, "generated": True, "info": made}
    except (OSError, ValueError, KeyError):
        pass
    print("== scene C mesh: %s" % command, flush=True)
    import make_large_cell_mesh
    if make_large_cell_mesh.main(gen_args) != 0:
        raise RuntimeError("make_large_cell_mesh.py failed its checks (see above)")
    with open(info) as f:
        return {"path": path, "generated": True, "info": json.load(f)}


def scene_args(args, name, mesh):
    sc = SCENES[name]
    if sc["kind"] == "enzo":
        data = ["--dataset", "enzo", "--cells", str(scene_cells(args, name))]
    else:
        data = ["--input", mesh["path"], "--array", "field"]
    return data + ["--tf", args.tf, "--camera", sc["camera"]]


def planned_runs(args):
    """(repeat, scene, label, kind, threads, frames) in execution order. kind: main, scaling,
    alloc1, alloc2 (the allocation runs once, after the repeats)."""
    labels = [l for l, _ in args.cli]
    plan = []
    for rep in range(args.repeats):
        order = labels[rep % len(labels):] + labels[:rep % len(labels)]
        for scene in args.scenes:
            for label in order:
                plan.append((rep, scene, label, "main", args.threads, args.frames))
                if args.scaling_threads and scene in args.scaling_scenes:
                    plan.append((rep, scene, label, "scaling", args.scaling_threads, args.frames))
    if not args.no_alloc_check:
        for scene in args.scenes:
            for label in labels:
                plan.append((0, scene, label, "alloc1", args.threads, 1))
                plan.append((0, scene, label, "alloc2", args.threads, 2))
    return plan


def build_alloc_counter(outdir):
    """Compiles scripts/alloc_counter.c into outdir; (path, None) or (None, why not)."""
    so = os.path.join(outdir, "alloc_counter.so")
    cmd = ["cc", "-O2", "-shared", "-fPIC", "-o", so, ALLOC_COUNTER_SOURCE]
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True, timeout=120)
    except (OSError, subprocess.SubprocessError) as e:
        return None, "cannot compile the allocation counter (%s)" % e
    if p.returncode != 0:
        return None, "cannot compile the allocation counter: %s" % (p.stdout.strip()[-300:])
    return os.path.abspath(so), None


def execute(args, outdir, binaries, mesh, run, alloc_so):
    rep, scene, label, kind, threads, frames = run
    name = "%s-%s-%s-t%d-f%d-r%d" % (scene, label, kind, threads, frames, rep)
    stats = os.path.join(outdir, name + ".json")
    cmd = [binaries[label]] + scene_args(args, scene, mesh) + [
        "--size", args.size, "--samples", str(args.samples), "--threads", str(threads),
        "--frames", str(frames), "--stats", stats]
    r = {"name": name, "repeat": rep, "scene": scene, "label": label, "kind": kind,
         "threads": threads, "frames": frames, "command": shlex.join(cmd), "stats_file": stats,
         "ok": False, "error": None, "stderr_tail": []}
    env = child_environment()
    counts = None
    if kind.startswith("alloc") and alloc_so:
        # Through env(1), so that only hybrid-render counts (not /usr/bin/time around it).
        counts = os.path.join(outdir, name + ".alloc.json")
        preload = " ".join(x for x in (alloc_so, env.get("LD_PRELOAD")) if x)
        cmd = ["env", "LD_PRELOAD=" + preload,
               "HVR_ALLOC_COUNT_FILE=" + os.path.abspath(counts)] + cmd
        r["command"] = shlex.join(cmd)
    for f in (stats, counts):
        if f and os.path.exists(f):  # stale output must not pass for this run's
            os.remove(f)
    if args.quiet_wait > 0:
        r["waited_seconds"], r["busy_before"] = wait_quiet(args.quiet_wait)
    r["load_before"] = loadavg()
    print("== %s: %s" % (name, r["command"]), flush=True)
    busy0 = machine_busy_seconds()
    t0 = time.monotonic()
    out, err, rc, r["error"], usage = run_timed(cmd, env, args.timeout)
    r["wall_seconds"] = time.monotonic() - t0
    busy1 = machine_busy_seconds()
    r["returncode"], r["usage"] = rc, usage
    if "user_seconds" in usage and busy0 is not None and busy1 is not None:
        # CPU seconds of other processes during the run: how disturbed it was.
        own = usage["user_seconds"] + usage["system_seconds"]
        r["other_cpu_seconds"] = max(0.0, busy1 - busy0 - own)
    with open(os.path.join(outdir, name + ".stdout.txt"), "w") as f:
        f.write(out or "")
    with open(os.path.join(outdir, name + ".stderr.txt"), "w") as f:
        f.write(err or "")
    if r["error"] is None and rc != 0:
        r["error"] = ("terminated by signal %d" % -rc) if rc < 0 else ("exit status %d" % rc)
    load_run_outputs(r, stats)
    if r["error"] is None and "max_rss_kib" not in usage:
        r["error"] = "no report of %s -v" % TIME_BIN
    if r["error"] is None and counts:
        try:
            with open(counts) as f:
                r["alloc_counts"] = json.load(f)
        except (OSError, ValueError) as e:
            r["alloc_counts_error"] = "no allocation counts (%s)" % e
    if r["error"] is None:
        r["ok"] = True
        s = r["stats"]
        print("   ok: frame %s s (%s), mapper %s s, %s samples, peak RSS %s MiB, process %.1f s"
              % (fmt(s.get(args.time_field)), args.time_field, fmt(s.get("total_seconds")),
                 s.get("samples"), fmt(usage["max_rss_kib"] / 1024.0, 1), r["wall_seconds"]),
              flush=True)
    else:
        r["stderr_tail"] = tail_lines(err, 12) or tail_lines(out, 12) or ["(no output)"]
        print("   FAILED after %.1f s (%s); last output lines:" % (r["wall_seconds"], r["error"]),
              flush=True)
        for l in r["stderr_tail"]:
            print("     " + l, flush=True)
    return r


# --------------------------------------------------------------------------------------------
# Quantities of one run's stats JSON


def phase_sum(phases, names):
    """(label, seconds) of the phases of names that phases has: their names joined by '+' and
    the sum of their seconds; (None, None) when it has none of them."""
    found = [n for n in names if isinstance(phases.get(n), (int, float))]
    if not found:
        return None, None
    return "+".join(found), sum(phases[n] for n in found)


def member(s, dotted):
    for k in dotted.split("."):
        if not isinstance(s, dict) or k not in s:
            return None
        s = s[k]
    return s


def counters(s, args):
    """The counts the lower bound is made of, and where the pixel tests came from."""
    cells = s.get("cells") if isinstance(s.get("cells"), dict) else {}
    total = cells.get("total", s.get("input_cells"))
    sampled = cells.get("sampled", cells.get("visible"))
    samples = s.get("samples")
    pixel_tests, source = None, None
    for f in args.pixel_test_fields:
        v = member(s, f)
        if isinstance(v, (int, float)):
            pixel_tests, source = v, f
            break
    if pixel_tests is None and samples is not None:
        pixel_tests, source = samples, "estimated = samples"
    return {"cells": total, "cells_sampled": sampled, "samples": samples,
            "pixel_tests": pixel_tests, "pixel_tests_source": source,
            "threads": s.get("threads")}


def lower_bound(c, args, threads):
    """Seconds: the counted operations at the given costs, shared perfectly by the threads."""
    if None in (c["cells"], c["cells_sampled"], c["samples"], c["pixel_tests"]):
        return None
    ns = (c["pixel_tests"] * args.lb_pixel_ns + c["samples"] * args.lb_sample_ns
          + c["cells"] * args.lb_assess_ns + c["cells_sampled"] * args.lb_setup_ns)
    return ns * 1e-9 / max(1, int(c["threads"] or threads))


def derive(r, args):
    """Adds the per-run quantities the tables use to an ok run."""
    s = r["stats"]
    phases = s.get("phases") if isinstance(s.get("phases"), dict) else {}
    r["frame_seconds"] = s.get(args.time_field)
    r["mapper_seconds"] = s.get("total_seconds")
    r["assess_phase"], r["assess_seconds"] = phase_sum(phases, args.assess_phases)
    r["sample_phase"], r["sample_seconds"] = phase_sum(phases, args.sample_phases)
    r["counters"] = c = counters(s, args)
    r["assess_ns_per_cell"] = (r["assess_seconds"] * 1e9 / c["cells"]
                               if r["assess_seconds"] is not None and c["cells"] else None)
    r["lower_bound_seconds"] = lower_bound(c, args, r["threads"])


# --------------------------------------------------------------------------------------------
# Summary over the repeats


def med(values):
    v = [x for x in values if x is not None]
    return statistics.median(v) if v else None


def low(values):
    v = [x for x in values if x is not None]
    return min(v) if v else None


def high(values):
    v = [x for x in values if x is not None]
    return max(v) if v else None


def ratio(a, b):
    return a / b if a is not None and b else None


def summarize(runs, args):
    """{scene: {label: {...}}}: medians and minima over the repeats of the ok runs."""
    out = {}
    for scene in args.scenes:
        out[scene] = {}
        for label, _ in args.cli:
            mine = [r for r in runs if r["scene"] == scene and r["label"] == label]
            main = [r for r in mine if r["kind"] == "main" and r["ok"]]
            scal = [r for r in mine if r["kind"] == "scaling" and r["ok"]]
            e = {"runs": len([r for r in mine if r["kind"] == "main"]), "ok_runs": len(main),
                 "failed": [r["name"] + ": " + r["error"] for r in mine if not r["ok"]]}
            if main:
                first = main[0]
                e.update(
                    frame_median=med(r["frame_seconds"] for r in main),
                    frame_min=low(r["frame_seconds"] for r in main),
                    mapper_median=med(r["mapper_seconds"] for r in main),
                    lower_bound=med(r["lower_bound_seconds"] for r in main),
                    counters=first["counters"],
                    counters_vary=any(r["counters"] != first["counters"] for r in main),
                    peak_rss_kib=med(r["usage"]["max_rss_kib"] for r in main),
                    peak_sample_bytes=med(r["stats"].get("peak_sample_bytes") for r in main),
                    other_cpu_max=high(r.get("other_cpu_seconds") for r in main),
                    load_seconds=med(r["stats"].get("load_seconds") for r in main),
                    assess_phase=first["assess_phase"], sample_phase=first["sample_phase"],
                    assess_seconds=med(r["assess_seconds"] for r in main),
                    sample_seconds=med(r["sample_seconds"] for r in main),
                    assess_ns=med(r["assess_ns_per_cell"] for r in main),
                    phases=phase_medians(main))
                e["frame_over_lb"] = ratio(e["frame_median"], e["lower_bound"])
            if scal:
                e.update(
                    scaling_threads=scal[0]["threads"],
                    scaling_frame=med(r["frame_seconds"] for r in scal),
                    scaling_assess_seconds=med(r["assess_seconds"] for r in scal),
                    scaling_sample_seconds=med(r["sample_seconds"] for r in scal),
                    scaling_assess_ns=med(r["assess_ns_per_cell"] for r in scal))
                if main:
                    e["assess_speedup"] = ratio(e["scaling_assess_seconds"], e["assess_seconds"])
                    e["sample_speedup"] = ratio(e["scaling_sample_seconds"], e["sample_seconds"])
                    e["frame_speedup"] = ratio(e["scaling_frame"], e["frame_median"])
            e["alloc"] = alloc_summary(mine)
            out[scene][label] = e
        base = out[scene].get(args.cli[0][0], {})
        for label, e in out[scene].items():
            e["ratio_median"] = ratio(e.get("frame_median"), base.get("frame_median"))
            e["ratio_min"] = ratio(e.get("frame_min"), base.get("frame_min"))
    return out


def phase_medians(runs):
    names = []
    for r in runs:
        for n in (r["stats"].get("phases") or {}):
            if n not in names:
                names.append(n)
    return {n: med((r["stats"].get("phases") or {}).get(n) for r in runs) for n in names}


def alloc_summary(runs):
    """What the second frame added to the first: from the --frames 1 and 2 runs."""
    one = next((r for r in runs if r["kind"] == "alloc1" and r["ok"]), None)
    two = next((r for r in runs if r["kind"] == "alloc2" and r["ok"]), None)
    if not one or not two:
        return None
    faults = two["usage"]["minor_faults"] - one["usage"]["minor_faults"]
    a = {"new_pages_bytes": faults * PAGE_SIZE,
         "peak_sample_bytes": two["stats"].get("peak_sample_bytes")}
    c1, c2 = one.get("alloc_counts"), two.get("alloc_counts")
    if c1 and c2:
        for k in ("allocations", "bytes", "large_allocations", "large_bytes"):
            a[k] = c2[k] - c1[k]
        a["large_threshold"] = c2.get("large_threshold")
    return a


def reallocates(a):
    """yes/no: the second frame asked for large blocks or touched new pages (>= 1 MiB)."""
    if a is None:
        return "n/a"
    if "large_bytes" in a:
        return "yes" if a["large_bytes"] >= MIB or a["new_pages_bytes"] >= MIB else "no"
    return ("yes (new pages)" if a["new_pages_bytes"] >= MIB
            else "no new pages (allocations not counted)")


# --------------------------------------------------------------------------------------------
# Tables


def mib(b, digits=1):
    return "n/a" if b is None else "%.*f" % (digits, b / MIB)


def fmt_x(v, digits=2):
    return "n/a" if v is None else "%.*fx" % (digits, v)


def num(v):
    return "n/a" if v is None else "{:,}".format(int(v))


def table_frames(summary, args):
    base = args.cli[0][0]
    head = ["scene", "binary", "frame s median", "frame s min", "/ %s median" % base,
            "/ %s min" % base, "mapper s median", "lower bound s", "frame / bound",
            "samples", "cells (sampled)", "peak RSS MiB", "other CPU s (max)", "ok runs"]

    def f(e):
        c = e["counters"]
        return [fmt(e["frame_median"], 3), fmt(e["frame_min"], 3), fmt_x(e["ratio_median"], 3),
                fmt_x(e["ratio_min"], 3), fmt(e["mapper_median"], 3), fmt(e["lower_bound"], 3),
                fmt_x(e["frame_over_lb"], 1), num(c["samples"]),
                "%s (%s)" % (num(c["cells"]), num(c["cells_sampled"])),
                fmt(e["peak_rss_kib"] / 1024.0 if e["peak_rss_kib"] else None, 0),
                fmt(e["other_cpu_max"], 1), "%d/%d" % (e["ok_runs"], e["runs"])]
    return head, list(rows_of_ok(summary, args, f, len(head)))


def rows_of_ok(summary, args, f, width):
    """A row [scene, binary] + f(summary entry) of every scene and binary, width cells long;
    "no successful run" where it had none."""
    for scene in args.scenes:
        for label, _ in args.cli:
            e = summary[scene][label]
            row = [scene, label] + (f(e) if e.get("ok_runs") else ["no successful run"])
            yield row + [""] * (width - len(row))


def table_phases(summary, args):
    names = []
    for scene in args.scenes:
        for label, _ in args.cli:
            for n in summary[scene][label].get("phases", {}):
                if n not in names:
                    names.append(n)
    head = ["scene", "binary"] + ["%s s" % n for n in names]
    return head, list(rows_of_ok(summary, args,
                                 lambda e: [fmt(e["phases"].get(n), 4) for n in names], len(head)))


def table_threads(summary, args):
    t1, t2 = args.scaling_threads, args.threads
    head = ["scene", "binary", "assess phase", "ns/cell @%d" % t1, "ns/cell @%d" % t2,
            "assess speed-up %d->%d" % (t1, t2), "sample phase", "sample s @%d" % t1,
            "sample s @%d" % t2, "sample speed-up", "frame speed-up"]

    def f(e):
        if "scaling_threads" not in e:
            return ["%s" % e["assess_phase"], "-", fmt(e["assess_ns"], 0), "-",
                    "%s" % e["sample_phase"], "-", fmt(e["sample_seconds"], 3), "-", "-"]
        return ["%s" % e["assess_phase"], fmt(e["scaling_assess_ns"], 0), fmt(e["assess_ns"], 0),
                fmt_x(e.get("assess_speedup")), "%s" % e["sample_phase"],
                fmt(e["scaling_sample_seconds"], 3), fmt(e["sample_seconds"], 3),
                fmt_x(e.get("sample_speedup")), fmt_x(e.get("frame_speedup"))]
    return head, list(rows_of_ok(summary, args, f, len(head)))


def table_alloc(summary, args):
    head = ["scene", "binary", "2nd frame: allocations", "MiB asked", "blocks >= 64 KiB",
            "their MiB", "new pages MiB", "peak sample storage MiB", "re-allocates"]
    rows = []
    for scene in args.scenes:
        for label, _ in args.cli:
            a = summary[scene][label].get("alloc")
            if a is None:
                rows.append([scene, label, "no successful allocation runs"]
                            + [""] * (len(head) - 3))
                continue
            rows.append([scene, label, num(a.get("allocations")), mib(a.get("bytes")),
                         num(a.get("large_allocations")), mib(a.get("large_bytes")),
                         mib(a["new_pages_bytes"]), mib(a["peak_sample_bytes"], 2),
                         reallocates(a)])
    return head, rows


def binary_info(path):
    info = {"path": path}
    try:
        st = os.stat(path)
        info["modified"] = datetime.datetime.fromtimestamp(st.st_mtime).astimezone().isoformat(
            timespec="seconds")
        h = hashlib.sha256()
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
        info["sha256"] = h.hexdigest()
    except OSError as e:
        info["error"] = str(e)
    return info


def machine_line(m, started, load):
    """The report's one-line description of the machine (docs/BENCHMARK-SPEED.md's template)."""
    return ("%s; %s CPUs (nproc), %s, %s; %s; ParaView %s; load average before %s; source %s"
            % (started.isoformat(timespec="seconds"), m["nproc"], m["cpu"], m["memory"], m["os"],
               m["paraview"], load, m.get("git", "unknown")))


def report_sections(summary, args, runs):
    """(title, head, rows, note) of every table."""
    t = "warm frame (last of %d)" % args.frames if args.frames >= 2 else "first (cold) frame"
    secs = [("Frame time: %s, `%s`, %d repeats" % (t, args.time_field, args.repeats),)
            + table_frames(summary, args)
            + ("Ratios are to the baseline `%s` of this run; lower bound = (pixel tests x %g ns + "
               "samples x %g ns + cells x %g ns + sampled cells x %g ns) / threads; "
               "pixel tests: %s" % (args.cli[0][0], args.lb_pixel_ns, args.lb_sample_ns,
                                    args.lb_assess_ns, args.lb_setup_ns, pixel_source(summary)),)]
    secs.append(("Phases (medians, seconds, main runs at %d threads)" % args.threads,)
                + table_phases(summary, args) + ("",))
    if args.scaling_threads:
        secs.append(("Threads: %d vs %d" % (args.scaling_threads, args.threads),)
                    + table_threads(summary, args)
                    + ("ns/cell = the assessment phase / input cells; speed-up = time at %d "
                       "thread(s) / time at %d (medians)" % (args.scaling_threads, args.threads),))
    if not args.no_alloc_check:
        secs.append(("Second frame: allocations (--frames 2 minus --frames 1)",)
                    + table_alloc(summary, args)
                    + ("Allocations counted by scripts/alloc_counter.c; new pages = minor page "
                       "faults x %d bytes; re-allocates = >= 1 MiB of blocks >= 64 KiB asked "
                       "for or of new pages touched" % PAGE_SIZE,))
    return secs


def pixel_source(summary):
    srcs = sorted({e["counters"]["pixel_tests_source"] for sc in summary.values()
                   for e in sc.values() if e.get("counters")} - {None})
    return ", ".join(srcs) or "n/a"


# --------------------------------------------------------------------------------------------
# Output


def write_markdown(path, args, invocation, started, finished, machine, load, binaries, mesh,
                   summary, runs):
    L = ["## Speed benchmark results%s" % (" (--quick validation run)" if args.quick else ""), ""]
    L.append("Machine: " + machine_line(machine, started, load) + ".")
    L.append("")
    L.append("Finished %s. Image %s, %d samples per ray, `--tf %s`, %d threads (scaling: %s), "
             "`--frames %d`, %d repeats, binaries' order rotated every repeat."
             % (finished.isoformat(timespec="seconds"), args.size, args.samples, args.tf,
                args.threads, args.scaling_threads or "none", args.frames, args.repeats))
    L.append("")
    L.append("```sh")
    L.append(invocation)
    L.append("```")
    L.append("")
    L.append("Binaries:")
    L.append("")
    for label, p in args.cli:
        b = binaries[label]
        L.append("- `%s` = `%s` (sha256 %s, modified %s)" % (
            label, p, (b.get("sha256") or "?")[:12], b.get("modified", "?")))
    L.append("")
    L.append("Scenes:")
    L.append("")
    for s in args.scenes:
        L.append("- **%s**: %s: `%s`"
                 % (s, SCENES[s]["title"], shlex.join(scene_args(args, s, mesh))))
        if s == "C" and mesh and mesh.get("info"):
            L.append("  (mesh: `%s`: %d tetrahedra)" % (mesh["info"]["parameters"].get("command"),
                                                        mesh["info"]["checks"]["tetrahedra"]))
    L.append("")
    for title, head, rows, note in report_sections(summary, args, runs):
        L.append("### " + title)
        L.append("")
        L.append(md_table(head, rows))
        L.append("")
        if note:
            L.append(note + ".")
            L.append("")
    failed = [r for r in runs if not r["ok"]]
    if failed:
        L.append("### Failed runs")
        L.append("")
        for r in failed:
            L.append("- `%s`: %s; last output: %s"
                     % (r["name"], r["error"], " / ".join(r["stderr_tail"][-3:])))
        L.append("")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(L))


def main(argv):
    args = parse_args(argv)
    invocation = invocation_command()
    outdir = display_path(args.outdir)
    binaries = {}
    for label, path in args.cli:
        if not os.path.isfile(path) or not os.access(path, os.X_OK):
            print("benchmark_speed.py: --cli %s=%s is not an executable file" % (label, path),
                  file=sys.stderr)
            return 1
        binaries[label] = os.path.abspath(path)
    plan = planned_runs(args)
    if args.list:
        for run in plan:
            print("repeat %d  scene %s  %-10s %-8s threads %d frames %d" % run)
        print("%d runs" % len(plan))
        return 0
    if not os.environ.get("DISPLAY"):
        print("benchmark_speed.py: warning: DISPLAY is not set; hybrid-render needs X (run under "
              "xvfb-run -a -s -noreset)", file=sys.stderr)
    os.makedirs(outdir, exist_ok=True)
    started = datetime.datetime.now().astimezone()
    machine = base_machine_info()
    rev = git_revision(REPO_ROOT)
    if rev:
        machine["git"] = rev
    load = loadavg()
    print("benchmark_speed: %s" % invocation)
    print("machine: %s" % machine_line(machine, started, load))
    print("%d runs planned" % len(plan), flush=True)

    try:
        mesh = mesh_c(args, outdir) if "C" in args.scenes else None
    except RuntimeError as e:
        print("benchmark_speed.py: scene C: %s" % e, file=sys.stderr)
        return 1
    alloc_so, alloc_note = (None, None)
    if not args.no_alloc_check:
        alloc_so, alloc_note = build_alloc_counter(outdir)
        if alloc_note:
            print("note: %s; the allocation check counts new pages only" % alloc_note, flush=True)
    runs = []
    for run in plan:
        r = execute(args, outdir, binaries, mesh, run, alloc_so)
        if r["ok"]:
            derive(r, args)
        runs.append(r)
    finished = datetime.datetime.now().astimezone()
    summary = summarize(runs, args)

    print()
    for title, head, rows, note in report_sections(summary, args, runs):
        print(title + ":")
        print(text_table(head, rows))
        if note:
            print("(" + note + ")")
        print()
    failed = [r for r in runs if not r["ok"]]
    for r in failed:
        print("FAILED %s: %s" % (r["name"], r["error"]))

    json_path = args.json or os.path.join(outdir, "speed.json")
    with open(json_path, "w") as f:
        json.dump({"invocation": invocation, "started": started.isoformat(),
                   "finished": finished.isoformat(), "machine": machine, "load_before": load,
                   "options": {k: v for k, v in vars(args).items()},
                   "binaries": {l: binary_info(binaries[l]) for l, _ in args.cli},
                   "mesh_c": mesh, "alloc_counter": alloc_so or alloc_note,
                   "summary": summary, "runs": runs}, f, indent=2)
    print("wrote %s" % json_path)
    if args.markdown:
        write_markdown(args.markdown, args, invocation, started, finished, machine, load,
                       {l: binary_info(binaries[l]) for l, _ in args.cli}, mesh, summary, runs)
        print("wrote %s" % args.markdown)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
