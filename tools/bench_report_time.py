#!/usr/bin/env python3
"""Measure the end-to-end time of the thesis suite with its report, and of report.py alone.

For each of --repeat rounds: the simulation alone (`steerfeel-sim scenarios/thesis -o TMP
--no-plots`), `steerfeel-sim scenarios/thesis -o TMP` (simulation, then report.py
--plots, as a user runs it) and then `report.py TMP --plots` alone after
deleting the PNGs, each as wall time and CPU time (user + sys of all its processes,
less sensitive to other load). With --compare DIR each round also runs both with the
tools in DIR (STEERFEEL_TOOLS_DIR; e.g. an older tools/ from `git archive`),
interleaved, so that a machine loaded by others affects both alike. Prints every
figure and the medians.

  .venv/bin/python tools/bench_report_time.py --repeat 3 [--compare /tmp/old/tools]
"""

import argparse
import glob
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cpu_of_children():
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def timed(cmd, env):
    """(wall s, CPU s: user + sys of cmd and all the processes it waited for)."""
    cpu = cpu_of_children()
    start = time.monotonic()
    r = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                       text=True)
    elapsed = time.monotonic() - start
    if r.returncode != 0:
        sys.exit(f"bench_report_time: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    return elapsed, cpu_of_children() - cpu


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--sim", default=os.path.join(REPO, "build", "apps", "steerfeel-sim"))
    p.add_argument("--scenarios", default=os.path.join(REPO, "scenarios", "thesis"))
    p.add_argument("--compare", metavar="TOOLS_DIR", help="other tools/ folder to time too")
    p.add_argument("--jobs", type=int, help="report.py --jobs (default: its own)")
    args = p.parse_args(argv)
    variants = [("this", os.path.join(REPO, "tools"))]
    if args.compare:
        variants.append(("compare", os.path.abspath(args.compare)))
    times = {(v, k): [] for v, _ in variants for k in ("suite", "report")}
    py = sys.executable
    times[("sim", "alone")] = []
    for i in range(args.repeat):
        out = tempfile.mkdtemp(prefix="steerfeel-bench-")
        try:
            t_sim = timed([args.sim, args.scenarios, "-o", out, "--no-plots"], dict(os.environ))
        finally:
            shutil.rmtree(out, ignore_errors=True)
        times[("sim", "alone")].append(t_sim)
        print(f"round {i + 1} steerfeel-sim --no-plots {t_sim[0]:6.1f} s (CPU {t_sim[1]:5.1f} s)",
              flush=True)
        for name, tools in variants:
            env = dict(os.environ, STEERFEEL_TOOLS_DIR=tools, STEERFEEL_PYTHON=py)
            out = tempfile.mkdtemp(prefix="steerfeel-bench-")
            try:
                t_suite = timed([args.sim, args.scenarios, "-o", out], env)
                for png in glob.glob(os.path.join(out, "**", "*.png"), recursive=True):
                    os.unlink(png)
                cmd = [py, os.path.join(tools, "report.py"), out, "--plots"]
                if args.jobs and name == "this":
                    cmd += ["--jobs", str(args.jobs)]
                t_report = timed(cmd, env)
            finally:
                shutil.rmtree(out, ignore_errors=True)
            times[(name, "suite")].append(t_suite)
            times[(name, "report")].append(t_report)
            print(f"round {i + 1} {name:8s} suite {t_suite[0]:6.1f} s (CPU {t_suite[1]:5.1f} s)"
                  f"   report.py alone {t_report[0]:6.1f} s (CPU {t_report[1]:5.1f} s)",
                  flush=True)
    for (name, kind), ts in times.items():
        wall = [w for w, _ in ts]
        cpu = [c for _, c in ts]
        print(f"median {name:8s} {kind:6s} wall {statistics.median(wall):6.1f} s "
              f"(min {min(wall):.1f}, max {max(wall):.1f}), CPU {statistics.median(cpu):5.1f} s, "
              f"n={len(ts)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
