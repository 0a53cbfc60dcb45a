"""Helpers shared by scripts/benchmark.py, scripts/benchmark_parallel.py,
scripts/compare_paraview_volume.py and scripts/benchmark_speed.py."""
import argparse
import json
import os
import platform
import re
import shlex
import signal
import subprocess
import sys
import time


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


# --------------------------------------------------------------------------------------------
# Child processes

MPI_ENV_PREFIXES = ("OMPI_", "PMIX_", "OPAL_", "ORTE_", "PRTE_", "PMI_", "HYDRA_", "MPIR_")
MPI_ENV_NAMES = ("MPI_LOCALNRANKS", "MPI_LOCALRANKID")


def child_environment():
    """This process's environment without the MPI variables of pvpython's own MPI singleton.

    pvpython initializes MPI as a singleton and exports OMPI_*/PMIX_* variables. Inherited, they
    make a child mpiexec fail (exit 1, no output), make a plain hybrid-render believe it was
    launched by mpiexec (it tests PMIX_RANK) and join pvpython's singleton, and make a plain
    pvbatch join pvpython's singleton.
    """
    return {k: v for k, v in os.environ.items()
            if not k.startswith(MPI_ENV_PREFIXES) and k not in MPI_ENV_NAMES}


def mpi_run_environment():
    """child_environment(), and as root OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM)=1: the environment of the
    runs, for Open MPI's mpiexec refuses to run as root without them."""
    env = child_environment()
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
        env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    return env


def group_alive(pgid):
    """Whether the process group pgid still has a process this script may signal."""
    try:
        os.killpg(pgid, 0)
        return True
    except (ProcessLookupError, PermissionError):
        return False


def kill_group(proc):
    """Ends the process group of a run this script started (mpiexec, pvbatch or hybrid-render
    and its ranks): SIGTERM, then SIGKILL when the group outlives it by 5 s."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(proc.pid, sig)
        except (ProcessLookupError, PermissionError):
            return
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            continue
        deadline = time.monotonic() + 5
        while group_alive(proc.pid) and time.monotonic() < deadline:
            time.sleep(0.1)
        if not group_alive(proc.pid):
            return


def run_in_group(cmd, env, timeout, timeout_error="killed after the --timeout of %g s"):
    """Runs cmd in a process group of its own, capturing its output (text, undecodable bytes
    replaced), and ends the whole group (mpiexec's ranks too) after timeout seconds (0 = none).

    Returns (stdout, stderr, returncode, error): returncode None and error timeout_error % timeout
    after a timeout, error "could not start ..." when cmd does not start, else error None.
    """
    out, err, rc, error = "", "", None, None
    try:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                universal_newlines=True, errors="replace", env=env,
                                start_new_session=True)
        try:
            out, err = proc.communicate(timeout=timeout if timeout > 0 else None)
            rc = proc.returncode
        except subprocess.TimeoutExpired:
            kill_group(proc)
            out, err = proc.communicate()
            error = timeout_error % timeout
    except OSError as e:
        error = "could not start %s: %s" % (cmd[0], e)
    return out, err, rc, error


# --------------------------------------------------------------------------------------------
# GNU time

TIME_BIN = "/usr/bin/time"


def parse_elapsed(text):
    """GNU time's "h:mm:ss" or "m:ss.ss" to seconds."""
    try:
        parts = [float(x) for x in text.strip().split(":")]
    except ValueError:
        return None
    s = 0.0
    for x in parts:
        s = s * 60 + x
    return s


def split_time_output(stderr):
    """Separates /usr/bin/time -v's report (at the end of stderr) from the program's stderr."""
    lines = stderr.splitlines()
    for i in range(len(lines) - 1, -1, -1):
        if lines[i].lstrip().startswith("Command being timed:"):
            start = i
            # "Command exited with non-zero status N" / "Command terminated by signal N" precede it.
            if start > 0 and lines[start - 1].startswith("Command "):
                start -= 1
            return "\n".join(lines[:start]), "\n".join(lines[start:])
    return stderr, ""


TIME_FIELDS = (  # (key, pattern, type) of /usr/bin/time -v's report
    ("max_rss_kib", r"Maximum resident set size \(kbytes\):\s*(\d+)", int),
    # "Elapsed (wall clock) time (h:mm:ss or m:ss): 0:01.23": the value is the last field.
    ("wall_seconds", r"Elapsed \(wall clock\) time.*?:\s*([0-9]+(?::[0-9]+)*(?:\.[0-9]+)?)\s*$",
     parse_elapsed),
    ("exit_status", r"Exit status:\s*(-?\d+)", int),
    ("signal", r"Command terminated by signal (\d+)", int),
    ("user_seconds", r"User time \(seconds\):\s*([0-9.]+)", float),
    ("system_seconds", r"System time \(seconds\):\s*([0-9.]+)", float),
    ("cpu_percent", r"Percent of CPU this job got:\s*([0-9]+)%", int),
    ("minor_faults", r"Minor \(reclaiming a frame\) page faults:\s*(\d+)", int),
    ("major_faults", r"Major \(requiring I/O\) page faults:\s*(\d+)", int),
)


def parse_time_report(report):
    out = {}
    for key, pattern, kind in TIME_FIELDS:
        m = re.search(pattern, report, re.M)
        if m:
            out[key] = kind(m.group(1))
    return out


def run_timed(cmd, env, timeout, timeout_error="killed after the --timeout of %g s"):
    """run_in_group of `/usr/bin/time -v cmd`: (stdout, stderr without time's report,
    returncode, error, usage), usage parse_time_report()'s dict (max_rss_kib, minor_faults, ...;
    empty without a report). returncode is cmd's: its exit status, or -N when signal N ended it.

    Why GNU time and not os.wait4 or RUSAGE_CHILDREN of this process: a child's ru_maxrss
    counts the pages of the process it was forked from, until its exec (measured: a
    hybrid-render run of 158 MiB by time -v gave 418 MiB by os.wait4 when forked from a
    pvpython of 600 MiB); time's child is forked from time, which is small.
    """
    out, err, rc, error = run_in_group([TIME_BIN, "-v"] + list(cmd), env, timeout, timeout_error)
    prog_err, report = split_time_output(err or "")
    usage = parse_time_report(report)
    if "signal" in usage:
        rc = -usage["signal"]
    elif rc is not None and "exit_status" in usage:
        rc = usage["exit_status"]
    return out, prog_err, rc, error, usage


ANSI_ESCAPE = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


def clean_lines(text):
    """The non-blank lines of a run's output, without ANSI escapes and trailing blanks."""
    return [l for l in (ANSI_ESCAPE.sub("", x).rstrip() for x in (text or "").splitlines()) if l.strip()]


def tail_lines(text, n):
    """The last n of clean_lines(text)."""
    return clean_lines(text)[-n:]


# --------------------------------------------------------------------------------------------
# Machine


def machine_busy_seconds():
    """CPU seconds all processes of the machine have used (user, nice, system, irq, steal) so far."""
    try:
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:]]
    except (OSError, ValueError):
        return None
    busy = v[0] + v[1] + v[2] + (v[5] if len(v) > 5 else 0) + (v[6] if len(v) > 6 else 0) + (
        v[7] if len(v) > 7 else 0)
    return busy / float(os.sysconf("SC_CLK_TCK"))


def wait_quiet(max_wait, threshold=0.25, window=2.0):
    """Waits (at most max_wait s) until the machine is nearly idle: under threshold cores busy
    over a window. Returns (seconds waited, busy cores of the last window or None)."""
    t0 = time.monotonic()
    busy = None
    while True:
        b0 = machine_busy_seconds()
        time.sleep(window)
        b1 = machine_busy_seconds()
        if b0 is None or b1 is None:
            return time.monotonic() - t0, None
        busy = (b1 - b0) / window
        if busy < threshold or time.monotonic() - t0 >= max_wait:
            return time.monotonic() - t0, busy
        time.sleep(1.0)


def run_text(cmd, stderr=subprocess.STDOUT, env=None):
    """A command's output, stripped; "" when it cannot run or takes over 30 s.

    stderr=subprocess.STDOUT puts the command's error output into the text, subprocess.DEVNULL
    drops it; env None is this process's environment.
    """
    try:
        return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=stderr,
                              universal_newlines=True, timeout=30, env=env).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def loadavg():
    """The 1, 5 and 15 minute load averages of /proc/loadavg, or "unknown"."""
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "unknown"


def cpu_models():
    """The "model name" of every logical CPU in /proc/cpuinfo ([] where unreadable)."""
    try:
        with open("/proc/cpuinfo") as f:
            return [l.split(":", 1)[1].strip() for l in f if l.lower().startswith("model name")]
    except OSError:
        return []


def memory_total():
    """MemTotal of /proc/meminfo as "N.N GiB (N kB)", or "unknown"."""
    try:
        with open("/proc/meminfo") as f:
            for l in f:
                if l.startswith("MemTotal:"):
                    kib = int(l.split()[1])
                    return "%.1f GiB (%d kB)" % (kib / 1048576.0, kib)
    except (OSError, ValueError):
        pass
    return "unknown"


def base_machine_info(run=run_text):
    """The machine facts every script reports: nproc, cpu, memory, os and paraview (the Debian
    package's version), "unknown" where not found; run runs the commands (see run_text). The
    scripts add their own facts (VTK, MPI, OpenGL, git revision) to it."""
    models = cpu_models()
    return {"nproc": run(["nproc"]) or str(os.cpu_count()),
            "cpu": models[0] if models else "unknown",
            "memory": memory_total(),
            "os": platform.platform(),
            "paraview": run(["dpkg-query", "-W", "-f", "${Version}", "paraview"]) or "unknown"}


def git_revision(repo_root, dirty_note=" (with uncommitted changes)", run=run_text):
    """HEAD's short hash of repo_root, plus dirty_note when tracked files have uncommitted
    changes; None outside a git checkout."""
    rev = run(["git", "-C", repo_root, "rev-parse", "--short", "HEAD"])
    if not rev:
        return None
    dirty = run(["git", "-C", repo_root, "status", "--porcelain", "--untracked-files=no"])
    return rev + (dirty_note if dirty else "")


def nproc_int(machine):
    """machine["nproc"] as an integer (os.cpu_count() when missing or not a number)."""
    try:
        return int(machine["nproc"])
    except (KeyError, ValueError):
        return os.cpu_count() or 1


def add_hybrid_render_options(parser, binary, samples_help="samples per ray"):
    """The hybrid-render executable and the generated mesh and image options that the
    benchmarks share (--binary, --cells, --size, --samples)."""
    parser.add_argument("--binary", default=binary, help="hybrid-render executable")
    parser.add_argument("--cells", type=positive_int, default=1000000,
                        help="approximate number of tetrahedra of the generated Enzo-like mesh")
    parser.add_argument("--size", type=parse_size, default="1024x1024", help="image size WxH")
    parser.add_argument("--samples", type=positive_int, default=1000, help=samples_help)


def load_run_outputs(r, stats, image=None, missing_image=None):
    """After a run that exited 0 (r["error"] is None): reads its statistics JSON into
    r["stats"] and, when given, checks that its image exists; else sets r["error"]."""
    if r["error"] is None:
        try:
            with open(stats) as f:
                r["stats"] = json.load(f)
        except (OSError, ValueError) as e:
            r["error"] = "exit status 0 but no readable stats JSON (%s)" % e
    if r["error"] is None and image and not os.path.isfile(image):
        r["error"] = missing_image
