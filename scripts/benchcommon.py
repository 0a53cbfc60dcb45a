"""Helpers shared by scripts/benchmark.py and scripts/benchmark_parallel.py."""
import argparse
import os
import re
import shlex
import sys


def parse_size(text):
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if not m or int(m.group(1)) <= 0 or int(m.group(2)) <= 0:
        raise argparse.ArgumentTypeError("expected WxH with positive integers, got %r" % text)
    return "%dx%d" % (int(m.group(1)), int(m.group(2)))


def positive_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError("expected an integer, got %r" % text)
    if v <= 0:
        raise argparse.ArgumentTypeError("expected a positive integer, got %r" % text)
    return v


def display_path(path):
    """path relative to the current directory when it lies below it, else absolute."""
    ap = os.path.abspath(path)
    rel = os.path.relpath(ap)
    return rel if not rel.startswith("..") else ap


def invocation_command():
    """The command line that started this script, as exactly as it can be recovered.

    Under `xvfb-run -a pvpython scripts/benchmark.py ...` the parent process is the shell
    running xvfb-run; its argv (without the shell) is the command that was typed.
    """
    own = ["pvpython"] + sys.argv
    try:
        with open("/proc/%d/cmdline" % os.getppid(), "rb") as f:
            parent = [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
        for i, a in enumerate(parent):
            if os.path.basename(a) == "xvfb-run":
                tail = parent[i + 1:]
                # Check that the parent really is the one that ran this script.
                if sys.argv[0] in tail or os.path.basename(sys.argv[0]) in map(os.path.basename, tail):
                    return shlex.join(["xvfb-run"] + tail)
                break
    except OSError:
        pass
    return shlex.join(own)


def fmt(v, digits=4):
    return "n/a" if v is None else "%.*f" % (digits, v)


def text_table(head, rows):
    widths = [max(len(str(x)) for x in col) for col in zip(head, *rows)] if rows else [len(h) for h in head]
    line = lambda cells: "  ".join(str(c).ljust(w) for c, w in zip(cells, widths)).rstrip()
    out = [line(head), line(["-" * w for w in widths])]
    out += [line(r) for r in rows]
    return "\n".join(out)


def md_table(head, rows):
    esc = lambda c: str(c).replace("|", "\\|")
    out = ["| " + " | ".join(esc(h) for h in head) + " |",
           "|" + "|".join("---" for _ in head) + "|"]
    out += ["| " + " | ".join(esc(c) for c in r) + " |" for r in rows]
    return "\n".join(out)

