#!/usr/bin/env python3
"""Acceptance study of automatic samples per ray (issue 10; results in docs/AUTO-SAMPLES.md).

    python3 scripts/study_auto_samples.py --build build --out auto-study.json \
        [--large-cells large-cells.vtu] [--cells 100000,1000000] [--size 256]

For every scene (each mesh x camera x transfer function) it runs
`hybrid-render --accuracy-study exact,auto,S...` once (the mesh is loaded once per scene) and
reads the rows: each configuration's fastest frame time and its error against the exact
integration, in float. A scene passes when auto meets the target error (0.5/255 by default)
in at least 95% of the covered pixels and costs at most 1.5x the smallest fixed S of the sweep
that meets it (frames that repeat a view reuse the automatic choice: "repeat" is the cost of
such a frame, "first" of the frame that ran the pilots; the verdict is on "repeat").
Prints one line per scene and a summary; writes every row to --out.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

SWEEP = [16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512, 768, 1024, 1536, 2048, 3072, 4096]
TFS = ["most-dense", "dense", "medium", "light", "most-light", "steep"]
CAMERAS = ["zoom-out", "mid-zoom", "zoom-in"]


def run_scene(args, data, camera, tf):
    here = os.path.dirname(os.path.abspath(__file__))
    tf_args = ["--colormap", os.path.join(here, "data", "steep-colormap.json")] if tf == "steep" \
        else ["--tf", tf]
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "s.json")
        cmd = [os.path.join(args.build, "bin", "hybrid-render")] + data + tf_args + [
            "--camera", camera, "--size", "%dx%d" % (args.size, args.size),
            "--threads", str(args.threads), "--samples", "512", "--target-error", str(args.target),
            "--frames", str(args.frames), "--stats", stats, "--accuracy-study",
            ",".join(["auto"] + [str(s) for s in SWEEP])]
        subprocess.run(["bash", os.path.join(here, "with-display.sh")] + cmd, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return json.load(open(stats))["accuracy_study"]


def verdict(rows, quota):
    auto = rows[0]
    fixed = [r for r in rows[1:] if r["within_target"] >= quota]
    smallest = fixed[0] if fixed else None
    ok_error = auto["within_target"] >= quota
    ratio = auto["seconds"] / smallest["seconds"] if smallest else float("nan")
    first = auto["first_seconds"] / smallest["seconds"] if smallest else float("nan")
    return auto, smallest, ok_error, ratio, first


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default="build")
    p.add_argument("--out", required=True)
    p.add_argument("--cells", default="100000,1000000", help="Enzo-like sizes")
    p.add_argument("--large-cells", help="a mesh of large cells (scripts/make_large_cell_mesh.py)")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--frames", type=int, default=2, help="frames per configuration (fastest kept)")
    p.add_argument("--target", default="0.5/255")
    p.add_argument("--quota", type=float, default=0.95)
    p.add_argument("--cost", type=float, default=1.5)
    p.add_argument("--tfs", default=",".join(TFS))
    p.add_argument("--cameras", default=",".join(CAMERAS))
    args = p.parse_args()
    meshes = [("enzo-%s" % n, ["--dataset", "enzo", "--cells", n]) for n in args.cells.split(",") if n]
    if args.large_cells:
        meshes.append(("large-cells", ["--input", args.large_cells, "--array", "field"]))
    results, failures = [], 0
    print("%-12s %-9s %-10s | %5s %-12s %7s | %8s %7s | %6s %6s %s" % (
        "mesh", "camera", "tf", "auto", "bound", "within", "smallest", "within", "repeat", "first",
        "verdict"))
    for name, data in meshes:
        for camera in args.cameras.split(","):
            for tf in args.tfs.split(","):
                rows = run_scene(args, data, camera, tf)
                auto, smallest, ok_error, ratio, first = verdict(rows, args.quota)
                ok = ok_error and smallest is not None and ratio <= args.cost
                failures += 0 if ok else 1
                print("%-12s %-9s %-10s | %5d %-12s %6.2f%% | %8s %6.2f%% | %6.2f %6.2f %s" % (
                    name, camera, tf, auto["samples_per_ray"], auto["bound"], 100 * auto["within_target"],
                    smallest["samples_per_ray"] if smallest else "-",
                    100 * smallest["within_target"] if smallest else 0, ratio, first,
                    "ok" if ok else ("FAIL error" if not ok_error else "FAIL cost")), flush=True)
                results.append({"mesh": name, "camera": camera, "tf": tf, "rows": rows, "ok": ok,
                                "cost_ratio": ratio, "first_frame_cost_ratio": first})
    json.dump({"size": args.size, "target": args.target, "quota": args.quota, "scenes": results},
              open(args.out, "w"), indent=1)
    print("%d of %d scenes pass" % (len(results) - failures, len(results)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
