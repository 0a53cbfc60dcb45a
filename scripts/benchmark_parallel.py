#!/usr/bin/env pvpython
"""Distributed benchmark of hybrid-render: the paper's Tables 3, 4, 5 and 7 at this machine's scale.

Run from the repository root with ParaView's Python and an X display:

    xvfb-run -a pvpython scripts/benchmark_parallel.py [options]

Every run, 1 rank included, renders the generated Enzo-like mesh once and writes a stats JSON:

    mpiexec -n N --oversubscribe <binary> --dataset enzo --cells C --size WxH --samples S \
        --tf TF --camera CAM --threads 1 --mode hybrid|object-order [--threshold T] --stats F

Each (camera, mode, ranks) combination runs once and all tables are derived from that set of
runs, from the same members of every stats JSON whatever the number of ranks (the per-rank
phases assess, classify, assign_tiles, sample_small_cells, exchange_large_cells,
sample_large_cells, exchange_partials, composite, collect):

- Table 3 (zoom-in, 2 ranks): per-phase seconds (maximum over ranks) of object order (OO) and
  hybrid (HB) in the paper's columns (SC processing = sample_small_cells, exchange LC =
  exchange_large_cells, LC processing = sample_large_cells, exchange PC = exchange_partials,
  compositing = composite, collect; the rest of the frame = assess + classify + assign_tiles),
  total time, load imbalance, samples, partials sent, bytes sent, threshold;
- Tables 4 (mid-zoom) and 5 (zoom-in): OO and HB time and speed-up over the 1-rank run,
  load imbalance and max busy seconds for 1..4 ranks;
- Table 7 (zoom-in, mid-zoom, zoom-out at 2 and at 4 ranks): exchange time, sampling time,
  total time and load imbalance of OO and HB;
- the aims (PASS/MISS), with the per-rank phase breakdown of both runs where an aim is missed.

Ranks run with one thread each. On a machine with fewer cores than ranks (the project's
machine has 2) the ranks are oversubscribed: they time-share the cores, so their wall times
are not meaningful and the per-rank busy seconds (waiting excluded) are what to compare.

On one rank no cell is large, so both modes render the same frame there: each mode's 1-rank
run is its own speed-up baseline, and the two differ only by the machine's run-to-run noise.

Exit status: 0 when at least one run succeeded (failed runs are recorded and reported),
1 when the binary is missing or every run failed, 2 on bad options.
"""

import argparse
import datetime
import json
import os
import shlex
import sys
import time
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchcommon import (add_hybrid_render_options, base_machine_info, display_path,  # noqa: E402
                         fmt, git_revision, invocation_command, load_run_outputs, loadavg, md_table,
                         mpi_run_environment, nproc_int, run_in_group, run_text, tail_lines,
                         text_table)

SCRIPT_DIR = os.path.dirname(os.path.abspath(__file__))
REPO_ROOT = os.path.dirname(SCRIPT_DIR)
KNOWN_CAMERAS = ("zoom-in", "mid-zoom", "zoom-out")
MODES = ("object-order", "hybrid")
SHORT = {"object-order": "OO", "hybrid": "HB"}
# The steps of a frame, in order: every rank's phases in the stats JSON (per_rank[].phases).
STEPS = ("assess", "classify", "assign_tiles", "sample_small_cells", "exchange_large_cells",
         "sample_large_cells", "exchange_partials", "composite", "collect")
# The paper's Table 3 columns and the per-rank phases (stats JSON per_rank[].phases) they sum.
TABLE3_PHASES = (
    ("SC processing", ("sample_small_cells",)),
    ("exchange LC", ("exchange_large_cells",)),
    ("LC processing", ("sample_large_cells",)),
    ("exchange PC", ("exchange_partials",)),
    ("compositing", ("composite",)),
    ("collect", ("collect",)),
    ("rest of the frame", ("assess", "classify", "assign_tiles")),
)
EXCHANGE_PHASES = ("exchange_large_cells", "exchange_partials")
SAMPLING_PHASES = ("sample_small_cells", "sample_large_cells")
# Cameras of Tables 4/5 (all --ranks); the other cameras are only needed by Table 7.
SCALING_CAMERAS = {"mid-zoom": "Table 4", "zoom-in": "Table 5"}
TABLE7_RANKS = (2, 4)
AIM_A_HB_MAX = 1.15      # (a) HB load imbalance at most this
AIM_A_OO_MIN = 1.15      # (a) OO load imbalance "clearly > 1": above this
AIM_B_RATIO = 0.6        # (b) HB total <= 0.6 x OO total
AIM_C_RATIO = 1.03       # (c) HB total at most 3% above OO total


# --------------------------------------------------------------------------------------------
# Options


def threshold_arg(text):
    t = text.strip()
    if t in ("auto", "inf"):
        return t
    try:
        v = float(t)
    except ValueError:
        raise argparse.ArgumentTypeError("expected a number, auto or inf, got %r" % text)
    if v < 0:
        raise argparse.ArgumentTypeError("expected a non-negative number, got %r" % text)
    return t


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="benchmark_parallel.py",
        description="Distributed benchmark of hybrid-render (object order vs hybrid over 1..N "
        "MPI ranks, one thread each): the paper's Tables 3, 4, 5 and 7 and the aims check.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_hybrid_render_options(p, os.path.join(REPO_ROOT, "build", "bin", "hybrid-render"))
    p.add_argument("--tf", default="medium",
                   help="transfer function preset (most-dense, dense, medium, light, most-light)")
    p.add_argument("--ranks", default="1,2,3,4",
                   help="comma-separated rank counts (each run through mpiexec -n N)")
    p.add_argument("--cameras", default="zoom-in,mid-zoom,zoom-out",
                   help="comma-separated camera presets (zoom-in, mid-zoom, zoom-out)")
    p.add_argument("--threshold", type=threshold_arg, default="auto",
                   help="hybrid mode's --threshold (N, auto or inf); aim (c) is defined for auto")
    p.add_argument("--outdir", default="bench-parallel-out",
                   help="directory for the stats JSON and the per-run logs")
    p.add_argument("--markdown", metavar="FILE", default=None,
                   help="also write the tables, commands, machine, date and aims as Markdown")
    p.add_argument("--timeout", type=float, default=600,
                   help="seconds after which a run is killed and recorded as failed (0 = none)")
    p.add_argument("--reuse", action="store_true",
                   help="skip runs whose stats JSON already exists in --outdir (and matches)")
    p.add_argument("--mpiexec", default="mpiexec", help="MPI launcher")
    args = p.parse_args(argv)

    try:
        ranks = [int(x) for x in args.ranks.split(",") if x.strip()]
    except ValueError:
        p.error("--ranks: expected comma-separated integers, got %r" % args.ranks)
    if not ranks or any(r <= 0 for r in ranks):
        p.error("--ranks: expected positive integers, got %r" % args.ranks)
    if len(set(ranks)) != len(ranks):
        p.error("--ranks: a rank count is listed twice")
    args.rank_list = sorted(ranks)
    cams = [c.strip() for c in args.cameras.split(",") if c.strip()]
    bad = [c for c in cams if c not in KNOWN_CAMERAS]
    if not cams or bad:
        p.error("--cameras: unknown or no camera (%s); known: %s"
                % (", ".join(bad) or "none", ", ".join(KNOWN_CAMERAS)))
    if len(set(cams)) != len(cams):
        p.error("--cameras: a camera is listed twice")
    args.camera_list = cams
    return args


# --------------------------------------------------------------------------------------------
# Helpers


def machine_info(mpiexec):
    info = base_machine_info()
    info["mpi"] = (run_text([mpiexec, "--version"]).splitlines() or ["unknown"])[0]
    rev = git_revision(REPO_ROOT)
    if rev:
        info["git"] = rev
    return info


def fmt_int(v):
    return "n/a" if v is None else "{:,}".format(int(v))


# --------------------------------------------------------------------------------------------
# The runs


def planned_runs(args):
    """(camera, mode, ranks) of every run needed, each once."""
    plan = []
    for cam in args.camera_list:
        ranks = args.rank_list if cam in SCALING_CAMERAS else [r for r in args.rank_list if r in TABLE7_RANKS]
        for n in ranks:
            plan.extend((cam, m, n) for m in MODES)
    return plan


def run_name(cam, mode, n):
    return "%s-%s-%dr" % (cam, mode, n)


def run_command(args, binary, cam, mode, n, stats):
    cmd = [binary, "--dataset", "enzo", "--cells", str(args.cells), "--size", args.size,
           "--samples", str(args.samples), "--tf", args.tf, "--camera", cam, "--threads", "1",
           "--mode", mode]
    if mode == "hybrid":
        cmd += ["--threshold", args.threshold]
    return [args.mpiexec, "-n", str(n), "--oversubscribe"] + cmd + ["--stats", stats]


def stats_match(s, args, cam, mode, n):
    """Whether a stats JSON found by --reuse is one of this configuration."""
    w, h = (int(x) for x in args.size.split("x"))
    try:
        ok = (s.get("camera") == cam and int(s.get("ranks", -1)) == n
              and list(s.get("image", [])) == [w, h] and s.get("samples_per_ray") == args.samples
              and s.get("transfer_function") == args.tf and s.get("dataset") == "enzo"
              and s.get("threads") == 1 and isinstance(s.get("per_rank"), list)
              and s.get("mode") == mode)
        return ok
    except (TypeError, ValueError):
        return False


def execute(args, binary, outdir, cam, mode, n, env):
    name = run_name(cam, mode, n)
    stats = os.path.join(outdir, name + ".json")
    meta_file = os.path.join(outdir, name + ".run.json")
    cmd = run_command(args, binary, cam, mode, n, stats)
    r = {"name": name, "camera": cam, "mode": mode, "ranks": n, "command": shlex.join(cmd),
         "stats_file": stats, "ok": False, "error": None, "reused": False, "stderr_tail": []}

    if args.reuse and os.path.isfile(stats):
        try:
            with open(stats) as f:
                s = json.load(f)
        except (OSError, ValueError) as e:
            s = None
            print("   %s: existing %s unreadable (%s): running again" % (name, stats, e), flush=True)
        try:
            with open(meta_file) as f:
                meta = json.load(f)
        except (OSError, ValueError):
            meta = None
        same_cmd = meta is None or meta.get("command") == r["command"]
        if s is not None and same_cmd and stats_match(s, args, cam, mode, n):
            r.update(ok=True, reused=True, stats=s)
            r["wall_seconds"] = meta.get("wall_seconds") if meta else None
            print("== %s: reusing %s (frame %s s)%s" % (
                name, stats, fmt(s.get("total_seconds")),
                "" if meta else "; its command was not recorded, --cells not checked"), flush=True)
            return r
        if s is not None and not same_cmd:
            print("   %s: existing %s was made by another command: running again" % (name, stats),
                  flush=True)
            s = None
        if s is not None:
            print("   %s: existing %s is of another configuration: running again" % (name, stats),
                  flush=True)

    if os.path.exists(stats):  # a stale JSON must not pass for this run's output
        os.remove(stats)
    print("== %s: %s" % (name, r["command"]), flush=True)
    t0 = time.monotonic()
    out, err, rc, r["error"] = run_in_group(cmd, env, args.timeout)
    r["wall_seconds"] = time.monotonic() - t0
    r["returncode"] = rc
    with open(os.path.join(outdir, name + ".stdout.txt"), "w") as f:
        f.write(out or "")
    with open(os.path.join(outdir, name + ".stderr.txt"), "w") as f:
        f.write(err or "")
    if r["error"] is None and rc != 0:
        r["error"] = ("terminated by signal %d" % -rc) if rc < 0 else ("exit status %d" % rc)
    load_run_outputs(r, stats)
    if r["error"] is None and not isinstance(r["stats"].get("per_rank"), list):
        r["error"] = "stats JSON without per_rank"
    if r["error"] is None and int(r["stats"].get("ranks", -1)) != n:
        r["error"] = "stats JSON reports %s ranks, expected %d" % (r["stats"].get("ranks"), n)
    with open(meta_file, "w") as f:
        json.dump({"command": r["command"], "wall_seconds": r["wall_seconds"], "returncode": rc,
                   "error": r["error"]}, f, indent=2)
    if r["error"] is None:
        r["ok"] = True
        s = r["stats"]
        print("   ok: process wall %.2f s, frame (total_seconds) %s s, load imbalance %s, "
              "max busy %s s" % (r["wall_seconds"], fmt(s.get("total_seconds")),
                                 fmt(s.get("load_imbalance"), 3), fmt(max_busy(s))), flush=True)
    else:
        r["stderr_tail"] = tail_lines(err, 12) or tail_lines(out, 12) or ["(no output)"]
        print("   FAILED after %.2f s (%s); last output lines:" % (r["wall_seconds"], r["error"]),
              flush=True)
        for l in r["stderr_tail"]:
            print("     " + l, flush=True)
    return r


# --------------------------------------------------------------------------------------------
# Quantities from a stats JSON


def per_rank(s):
    return s.get("per_rank") or []


def max_busy(s):
    v = [pr.get("busy_seconds") for pr in per_rank(s) if pr.get("busy_seconds") is not None]
    return max(v) if v else None


def max_phase(s, *names):
    """Maximum over ranks of the sum of the named per-rank phases."""
    v = []
    for pr in per_rank(s):
        ph = pr.get("phases") or {}
        if any(n in ph for n in names):
            v.append(sum(ph.get(n, 0.0) for n in names))
    return max(v) if v else None


def sum_ranks(s, key):
    v = [pr.get(key) for pr in per_rank(s) if pr.get(key) is not None]
    return sum(v) if v else None


def exchange_seconds(s):
    return max_phase(s, *EXCHANGE_PHASES)


def sampling_seconds(s):
    return max_phase(s, *SAMPLING_PHASES)


def threshold_text(s):
    """The threshold the frame used: null in the JSON (object order, one rank, or chosen so)
    means that no cell was large."""
    t = s.get("threshold")
    return "none (no cell large)" if t is None else "%s est. samples/cell" % t


# --------------------------------------------------------------------------------------------
# Tables


class Runs:
    def __init__(self, results):
        self.by = {(r["camera"], r["mode"], r["ranks"]): r for r in results}

    def get(self, cam, mode, n):
        """The successful run's stats, else None."""
        r = self.by.get((cam, mode, n))
        return r["stats"] if r is not None and r["ok"] else None

    def status(self, cam, mode, n):
        r = self.by.get((cam, mode, n))
        if r is None:
            return "not run"
        return "ok" if r["ok"] else "FAILED: " + r["error"]


def cell(s, f, digits=4):
    return "failed" if s is None else fmt(f(s), digits)


def table3(runs):
    oo, hb = runs.get("zoom-in", "object-order", 2), runs.get("zoom-in", "hybrid", 2)
    if oo is None and hb is None:
        return None
    head = ["quantity (zoom-in, 2 ranks)", "object order (OO)", "hybrid (HB)", "HB / OO"]
    rows = []

    def add(label, f, digits=4, ratio=True, integer=False):
        a = f(oo) if oo is not None else None
        b = f(hb) if hb is not None else None
        sa = ("failed" if oo is None else fmt_int(a) if integer else fmt(a, digits))
        sb = ("failed" if hb is None else fmt_int(b) if integer else fmt(b, digits))
        rt = "%.2f" % (b / a) if ratio and a and b is not None else ""
        rows.append([label, sa, sb, rt])

    for label, names in TABLE3_PHASES:
        add("%s s (%s)" % (label, " + ".join(names)),
            lambda s, names=names: max_phase(s, *names))
    add("per-rank total s (max over ranks)", lambda s: max_phase(s, "total"))
    add("setup s (rank 0 only)", lambda s: (s.get("phases") or {}).get("setup"))
    add("statistics s (rank 0 only)", lambda s: (s.get("phases") or {}).get("statistics"))
    add("draw s (rank 0 only)", lambda s: (s.get("phases") or {}).get("draw"))
    add("total s (total_seconds, frame)", lambda s: s.get("total_seconds"))
    add("max busy s (over ranks)", max_busy)
    add("load imbalance", lambda s: s.get("load_imbalance"), 3)
    add("samples (total)", lambda s: s.get("samples"), integer=True)
    add("partials sent (sum over ranks)", lambda s: sum_ranks(s, "partials_sent"), integer=True)
    add("large cells sent (sum over ranks)", lambda s: sum_ranks(s, "large_cells_sent"), integer=True)
    add("bytes sent", lambda s: s.get("bytes_sent"), integer=True)
    rows.append(["threshold", "n/a" if oo is None else threshold_text(oo),
                 "n/a" if hb is None else threshold_text(hb), ""])
    return head, rows


def scaling_table(runs, cam, rank_list, nproc):
    if not any(runs.by.get((cam, m, n)) for m in MODES for n in rank_list):
        return None
    head = ["ranks", "OO time s", "OO speedup", "OO load imb.", "OO max busy s",
            "HB time s", "HB speedup", "HB load imb.", "HB max busy s"]
    rows = []
    for n in rank_list:
        label = "%d (oversubscribed)" % n if n > nproc else str(n)
        row = [label]
        for mode in MODES:
            s = runs.get(cam, mode, n)
            base = runs.get(cam, mode, 1)
            if s is None:
                st = runs.status(cam, mode, n)
                row += ["failed" if st.startswith("FAILED") else st, "", "", ""]
                continue
            t = s.get("total_seconds")
            bt = base.get("total_seconds") if base is not None else None
            row += [fmt(t), "%.2f" % (bt / t) if bt and t else "n/a",
                    fmt(s.get("load_imbalance"), 3), fmt(max_busy(s))]
        rows.append(row)
    return head, rows


def table7(runs, cams, n, nproc):
    if not any(runs.by.get((c, m, n)) for c in cams for m in MODES):
        return None
    head = ["camera", "mode", "exchange s", "sampling s", "total s", "load imb.", "max busy s"]
    rows = []
    for c in cams:
        for m in MODES:
            s = runs.get(c, m, n)
            if s is None:
                rows.append([c, SHORT[m], runs.status(c, m, n), "", "", "", ""])
                continue
            rows.append([c, SHORT[m], fmt(exchange_seconds(s)), fmt(sampling_seconds(s)),
                         fmt(s.get("total_seconds")), fmt(s.get("load_imbalance"), 3),
                         fmt(max_busy(s))])
    return head, rows


def breakdown(runs, cam, n=2):
    """Per-rank phases of the OO and HB runs of one camera (where the time goes)."""
    cols, stats = [], []
    for m in MODES:
        s = runs.get(cam, m, n)
        if s is None:
            continue
        for pr in per_rank(s):
            cols.append("%s r%s" % (SHORT[m], pr.get("rank")))
            stats.append((s, pr))
    if not cols:
        return None
    head = ["%s, %d ranks" % (cam, n)] + cols
    rows = []
    for p in STEPS + ("total",):
        rows.append([p + " s"] + [fmt((pr.get("phases") or {}).get(p)) for _, pr in stats])
    rows.append(["busy s"] + [fmt(pr.get("busy_seconds")) for _, pr in stats])
    rows.append(["setup+draw s (rank 0)"] + [
        fmt((s.get("phases") or {}).get("setup", 0) + (s.get("phases") or {}).get("draw", 0))
        if pr.get("rank") == 0 else "" for s, pr in stats])
    for key, label in (("samples", "samples"), ("partials_made", "partials made"),
                       ("partials_sent", "partials sent"), ("partials_received", "partials recv"),
                       ("large_cells_sent", "large cells sent"),
                       ("large_cells_received", "large cells recv"), ("bytes_sent", "bytes sent")):
        rows.append([label] + [fmt_int(pr.get(key)) for _, pr in stats])
    for key in ("total", "small", "large", "culled"):
        rows.append(["cells " + key] + [fmt_int((pr.get("cells") or {}).get(key)) for _, pr in stats])
    return head, rows


# --------------------------------------------------------------------------------------------
# Aims


def check_aims(runs, args):
    """[(id, passed or None, text, camera of the breakdown or None)]."""
    aims = []
    oo, hb = runs.get("zoom-in", "object-order", 2), runs.get("zoom-in", "hybrid", 2)
    if oo is None or hb is None:
        why = "not measured (zoom-in 2-rank run %s)" % ("missing or failed")
        aims.append(("a", False, "zoom-in, 2 ranks: load imbalance: " + why, None))
        aims.append(("b", False, "zoom-in, 2 ranks: HB total <= %.1f x OO total: %s" % (AIM_B_RATIO, why), None))
    else:
        lh, lo = hb.get("load_imbalance"), oo.get("load_imbalance")
        ok = lh is not None and lo is not None and lh <= AIM_A_HB_MAX and lo > AIM_A_OO_MIN
        aims.append(("a", ok, "zoom-in, 2 ranks: HB load imbalance %.3f (aim <= %.2f), OO load "
                     "imbalance %.3f (aim clearly > 1: > %.2f)" % (lh, AIM_A_HB_MAX, lo, AIM_A_OO_MIN),
                     "zoom-in"))
        th, to = hb.get("total_seconds"), oo.get("total_seconds")
        ok = th is not None and to and th <= AIM_B_RATIO * to
        aims.append(("b", ok, "zoom-in, 2 ranks: HB total %.4f s vs OO total %.4f s: HB/OO = %.3f "
                     "(aim <= %.2f)" % (th, to, th / to, AIM_B_RATIO), "zoom-in"))
    for cam in ("mid-zoom", "zoom-out"):
        o, h = runs.get(cam, "object-order", 2), runs.get(cam, "hybrid", 2)
        if o is None or h is None:
            aims.append(("c", False, "%s, 2 ranks: HB total <= %.2f x OO total: not measured "
                         "(run missing or failed)" % (cam, AIM_C_RATIO), None))
            continue
        th, to = h.get("total_seconds"), o.get("total_seconds")
        note = "" if args.threshold == "auto" else " [aim defined for --threshold auto; ran %s]" % args.threshold
        aims.append(("c", th <= AIM_C_RATIO * to,
                     "%s, 2 ranks: HB total %.4f s (threshold %s) vs OO total %.4f s: HB/OO = %.3f "
                     "(aim <= %.2f)%s" % (cam, th, threshold_text(h), to, th / to, AIM_C_RATIO, note),
                     cam))
    return aims


def aim_line(a):
    return "%s (%s) %s" % ("PASS" if a[1] else "MISS", a[0], a[2])


# --------------------------------------------------------------------------------------------
# Output


NOTE_OVERSUB = ("Ranks run with --threads 1. This machine has %d cores (nproc), so with more "
                "than %d ranks the ranks are oversubscribed: they time-share the cores and "
                "their wall times (time, total, exchange) are not meaningful; compare the "
                "per-rank busy seconds (waiting excluded) instead.")
NOTE_TIME = ("time / total = total_seconds of the stats JSON: rank 0's frame time, which equals "
             "the collective frame's wall time (it includes rank 0's setup, statistics and draw "
             "phases). Speed-up = 1-rank time / N-rank time of the same mode. Every run, 1 rank "
             "included, goes through mpiexec; on one rank no cell is large, so the OO and HB "
             "1-rank runs render the same frame and differ only by run-to-run noise. Max busy = "
             "maximum over ranks of busy_seconds (the rank's frame steps minus its time in "
             "communication calls, i.e. waiting excluded; rank 0's setup and draw are not in "
             "it). Load imbalance = slowest busy / average busy.")
NOTE_T7 = ("exchange = exchange_large_cells + exchange_partials, sampling = sample_small_cells + "
           "sample_large_cells, each the maximum over ranks of the per-rank sum. The exchange "
           "phases include the time a rank waits for the others.")


def report_sections(runs, args, nproc):
    """[(title, note or None, (head, rows) or None or str)] of all tables."""
    sec = []
    sec.append(("Table 3: per-phase seconds, zoom-in, 2 ranks (max over ranks)",
                "Per-rank phases are the maximum over ranks; setup, statistics and draw exist only "
                "in rank 0's frame phases (they are in total_seconds, not in the per-rank total). "
                "The exchange phases include the time a rank waits for the others.", table3(runs)))
    for cam in ("mid-zoom", "zoom-in"):
        if cam in args.camera_list:
            sec.append(("%s: %s, 1..%d ranks" % (SCALING_CAMERAS[cam], cam, max(args.rank_list)),
                        None, scaling_table(runs, cam, args.rank_list, nproc)))
    for n in TABLE7_RANKS:
        if n in args.rank_list:
            title = "Table 7: camera positions, %d ranks%s" % (n, " (oversubscribed)" if n > nproc else "")
            sec.append((title, NOTE_T7, table7(runs, args.camera_list, n, nproc)))
    return sec


def print_report(runs, args, nproc, aims, failed):
    print()
    print(NOTE_OVERSUB % (nproc, nproc))
    print(NOTE_TIME)
    for title, note, t in report_sections(runs, args, nproc):
        print()
        print(title + ":")
        print(text_table(*t) if t else "  (no successful runs)")
        if note:
            print("  " + note)
    print()
    print("Aims:")
    for a in aims:
        print(aim_line(a))
    shown = set()
    for a in aims:
        if not a[1] and a[3] and a[3] not in shown:
            shown.add(a[3])
            b = breakdown(runs, a[3])
            if b:
                print()
                print("Where the time goes (%s, 2 ranks, per rank; aim %s missed):" % (a[3], a[0]))
                print(text_table(*b))
    if failed:
        print()
        print("Failed runs:")
        for r in failed:
            print("  %s: %s" % (r["name"], r["error"]))
            print("    %s" % r["command"])
            for l in r["stderr_tail"]:
                print("      " + l)
    sys.stdout.flush()


def write_markdown(path, args, invocation, started, finished, machine, results, runs, nproc,
                   aims, load_start, load_end):
    L = []
    L.append("## Distributed benchmark results (paper's Tables 3, 4, 5 and 7)")
    L.append("")
    L.append("Date: %s (finished %s)." % (started.isoformat(timespec="seconds"),
                                          finished.isoformat(timespec="seconds")))
    L.append("")
    cells = next((r["stats"].get("input_cells") for r in results if r["ok"]), None)
    L.append("Configuration: generated Enzo-like mesh with `--cells %d` (%s cells), image %s, "
             "`--samples %d`, `--tf %s`, `--threads 1` per rank, hybrid mode with "
             "`--threshold %s`; ranks %s; cameras %s."
             % (args.cells, fmt_int(cells), args.size, args.samples, args.tf, args.threshold,
                ", ".join(map(str, args.rank_list)), ", ".join(args.camera_list)))
    L.append("")
    L.append(NOTE_OVERSUB % (nproc, nproc))
    L.append("")
    L.append(NOTE_TIME)
    L.append("")
    L.append("### Machine")
    L.append("")
    L.append("- CPUs (`nproc`): %s" % machine["nproc"])
    L.append("- CPU model: %s" % machine["cpu"])
    L.append("- Memory: %s" % machine["memory"])
    L.append("- Load average (1, 5, 15 min) at start: %s; at the end: %s" % (load_start, load_end))
    L.append("- OS: %s" % machine["os"])
    L.append("- ParaView %s; MPI: %s" % (machine["paraview"], machine["mpi"]))
    if "git" in machine:
        L.append("- Source revision: %s" % machine["git"])
    L.append("")
    L.append("### Commands")
    L.append("")
    L.append("Benchmark command (run in `%s`):" % os.getcwd())
    L.append("")
    L.append("```sh")
    L.append(invocation)
    L.append("```")
    L.append("")
    L.append("Runs (each once; all tables are derived from these). They run without the "
             "`OMPI_*`/`PMIX_*` variables of pvpython's own MPI singleton, and as root with "
             "`OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1`:")
    L.append("")
    L.append("```sh")
    for r in results:
        L.append(r["command"])
    L.append("```")
    L.append("")
    run_rows = []
    for r in results:
        st = "ok" + (" (reused)" if r["reused"] else "") if r["ok"] else "FAILED: " + r["error"]
        run_rows.append([r["name"], st, fmt(r.get("wall_seconds"), 2),
                         fmt(r["stats"].get("total_seconds")) if r["ok"] else ""])
    L.append(md_table(["run", "status", "process wall s", "frame s (total_seconds)"], run_rows))
    L.append("")
    for title, note, t in report_sections(runs, args, nproc):
        L.append("### " + title)
        L.append("")
        L.append(md_table(*t) if t else "No successful runs.")
        L.append("")
        if note:
            L.append(note)
            L.append("")
    L.append("### Aims")
    L.append("")
    for a in aims:
        L.append("- **%s** (%s) %s" % ("PASS" if a[1] else "MISS", a[0], a[2]))
    L.append("")
    shown = set()
    for a in aims:
        if not a[1] and a[3] and a[3] not in shown:
            shown.add(a[3])
            b = breakdown(runs, a[3])
            if b:
                L.append("#### Where the time goes: %s, 2 ranks (aim %s missed)" % (a[3], a[0]))
                L.append("")
                L.append(md_table(*b))
                L.append("")
    failed = [r for r in results if not r["ok"]]
    if failed:
        L.append("### Failed runs")
        L.append("")
        for r in failed:
            L.append("- **%s**: %s. `%s`. Last output lines:" % (r["name"], r["error"], r["command"]))
            L.append("")
            L.append("  ```")
            for l in r["stderr_tail"] or ["(empty)"]:
                L.append("  " + l)
            L.append("  ```")
        L.append("")
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(L))


# --------------------------------------------------------------------------------------------


def main(argv):
    args = parse_args(argv)
    invocation = invocation_command()
    started = datetime.datetime.now().astimezone()
    load_start = loadavg()

    plan = planned_runs(args)
    if not plan:
        print("benchmark_parallel.py: nothing to run: zoom-out is only run at %s ranks and "
              "--ranks %s has none of them" % (" and ".join(map(str, TABLE7_RANKS)), args.ranks),
              file=sys.stderr)
        return 2

    binary = args.binary
    if not os.path.isfile(binary) or not os.access(binary, os.X_OK):
        print("benchmark_parallel.py: --binary %s is not an executable file" % binary, file=sys.stderr)
        return 1
    if not os.environ.get("DISPLAY"):
        print("benchmark_parallel.py: warning: DISPLAY is not set; hybrid-render needs X (run "
              "under xvfb-run -a)", file=sys.stderr)
    binary = display_path(binary)
    if os.sep not in binary:
        binary = os.path.join(".", binary)
    outdir = display_path(args.outdir)
    os.makedirs(outdir, exist_ok=True)

    env = mpi_run_environment()

    machine = machine_info(args.mpiexec)
    nproc = nproc_int(machine)
    print("benchmark_parallel: %s" % invocation)
    print("machine: %s CPUs (nproc), %s, %s; %s" % (machine["nproc"], machine["cpu"],
                                                     machine["memory"], machine["mpi"]))
    print("date: %s; load average %s" % (started.isoformat(timespec="seconds"), load_start))
    print("%d runs (each (camera, mode, ranks) once, all through %s)" % (len(plan), args.mpiexec))
    if any(n > nproc for _, _, n in plan):
        print("note: runs with more than %d ranks are oversubscribed; compare their busy seconds, "
              "not their wall time" % nproc)
    print(flush=True)

    t_all = time.monotonic()
    results = [execute(args, binary, outdir, c, m, n, env) for c, m, n in plan]
    finished = datetime.datetime.now().astimezone()
    load_end = loadavg()
    print("all runs: %.1f s" % (time.monotonic() - t_all), flush=True)

    runs = Runs(results)
    aims = check_aims(runs, args)
    failed = [r for r in results if not r["ok"]]
    print_report(runs, args, nproc, aims, failed)

    summary = {"invocation": invocation, "started": started.isoformat(),
               "finished": finished.isoformat(), "machine": machine,
               "load_average": {"start": load_start, "end": load_end},
               "runs": [{k: v for k, v in r.items() if k != "stats"} for r in results],
               "aims": [{"id": a[0], "pass": bool(a[1]), "text": a[2]} for a in aims]}
    with open(os.path.join(outdir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    if args.markdown:
        write_markdown(args.markdown, args, invocation, started, finished, machine, results, runs,
                       nproc, aims, load_start, load_end)
        print()
        print("wrote %s" % args.markdown, flush=True)
    return 0 if any(r["ok"] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
