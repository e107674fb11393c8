#!/usr/bin/env python3
"""Peak resident memory of the report step on a one-hour run recorded at 1 kHz.

Writes, in a temporary folder, a synthetic run.csv of --rows rows (default 3.6 million:
one hour at 1 kHz, every step recorded) with the real column header of steerfeel-sim's
run.csv (the one below, taken from a run of scenarios/thesis; or --header-from a real
run.csv), plus the 'health' column being added and padding columns up to --columns
(default 50). Values are printed with 10 significant digits like steerfeel-sim's, so the
file has about the size of a real one (~1.7 GB). It holds a one-sample spike in ref_torque_Nm.

Then runs `report.py DIR --plots` under /usr/bin/time -v (or, without it, reads the
child's own rusage) and prints the maximum resident set size, the wall time, and
whether the spike made it into the decimated trace (checked with plot_run.load_run in
this process, after the measurement). The folder is removed at the end unless --keep.

  .venv/bin/python tools/bench_report_memory.py [--rows 3600000] [--keep]
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

TOOLS = os.path.dirname(os.path.abspath(__file__))

# header of build/apps/steerfeel-sim's run.csv (scenarios/thesis, December 2026)
REAL_HEADER = (
    "time_s,speed_mps,wheel_angle_rad,wheel_rate_rads,pinion_ref_rad,pinion_angle_rad,"
    "road_wheel_angle_rad,driver_torque_Nm,ref_torque_Nm,actuator_torque_Nm,cogging_torque_Nm,"
    "yaw_rate_rads,lat_accel_mps2,rack_load_Nm,feel_base_torque_Nm,feel_friction_Nm,"
    "feel_zero_speed_Nm,feel_understeer_Nm,feel_end_stop_Nm,feel_obstacle_Nm,"
    "feel_on_centre_damping_Nm,feel_end_stop_damping_Nm,feel_displacement_Nm,"
    "feel_return_friction_comp_Nm,feel_return_integrator_Nm,feel_velocity_limiter_pi_Nm,"
    "feel_velocity_limiter_damper_Nm,feel_friction_hysteresis_Nm,feel_stationary_capture_Nm,"
    "feel_obstacle_rate_model_Nm,feel_velocity_limiter_safe_Nm,feel_speed_blend_Nm,"
    "estimated_torque_Nm,curve_torque_Nm,encoder_rate_rads,pinion_rate_rads,sideslip_rad,"
    "slip_front_rad,x_m,y_m,heading_rad,aligning_torque_Nm,zero_torque_shift_rad,"
    "stationary_centre_rad,feel_status,driver_phase")
PERIOD = 60000  # rows of one pattern (60 s); rows repeat with a new time stamp
SPIKE = 42.125


def header(args):
    if args.header_from:
        with open(args.header_from, encoding="utf-8") as f:
            names = f.readline().strip().split(",")
    else:
        names = REAL_HEADER.split(",")
    if "health" not in names:
        names.append("health")
    i = 0
    while len(names) < args.columns:
        i += 1
        names.append(f"extra_{i}")
    return names


def write_run(folder, names, rows):
    """run.csv + summary.json; returns (path, spike row)."""
    t = np.arange(PERIOD) * 1e-3
    cols = []
    for j, name in enumerate(names[1:], 1):
        if name in ("feel_status", "health", "driver_phase"):
            cols.append(np.full(PERIOD, float(j % 3)))
        elif name.startswith("feel_") and j % 2:
            cols.append(np.zeros(PERIOD))  # features that are off, as in most real runs
        else:
            cols.append((1 + j % 7) * np.sin(2 * np.pi * (0.05 + 0.01 * j) * t + j))
    block = np.column_stack(cols)
    with tempfile.SpooledTemporaryFile(mode="w+") as buf:
        np.savetxt(buf, block, delimiter=",", fmt="%.10g")
        buf.seek(0)
        rest = buf.read().splitlines()
    spike_row = rows // 2 + 12345
    ref = names.index("ref_torque_Nm") - 1  # in `rest`, which has no time column
    path = os.path.join(folder, "run.csv")
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(",".join(names) + "\n")
        for start in range(0, rows, PERIOD):
            stop = min(rows, start + PERIOD)
            lines = [f"{i * 1e-3:.10g},{rest[i - start]}" for i in range(start, stop)]
            if start <= spike_row < stop:
                fields = rest[spike_row - start].split(",")
                fields[ref] = repr(SPIKE)
                lines[spike_row - start] = f"{spike_row * 1e-3:.10g}," + ",".join(fields)
            f.write("\n".join(lines))
            f.write("\n")
    os.replace(tmp, path)
    with open(os.path.join(folder, "summary.json"), "w", encoding="utf-8") as f:
        json.dump({"scenario": "synthetic_one_hour_1kHz", "duration_s": rows * 1e-3,
                   "steps": rows}, f)
    return path, spike_row


def peak_rss_kb(cmd):
    """(max RSS in KiB, wall s, stderr) of cmd."""
    start = time.monotonic()
    if os.path.exists("/usr/bin/time"):
        r = subprocess.run(["/usr/bin/time", "-v", *cmd], stdout=subprocess.DEVNULL,
                           stderr=subprocess.PIPE, text=True)
        wall = time.monotonic() - start
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
        if r.returncode != 0 or not m:
            sys.exit(f"bench_report_memory: {' '.join(cmd)} failed:\n{r.stderr}")
        return int(m.group(1)), wall, "/usr/bin/time -v"
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.monotonic() - start
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"bench_report_memory: {' '.join(cmd)} failed")
    return usage.ru_maxrss, wall, "os.wait4 rusage"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--rows", type=int, default=3_600_000)
    p.add_argument("--columns", type=int, default=50)
    p.add_argument("--header-from", metavar="RUN.csv", help="take the header from this file")
    p.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = p.parse_args(argv)
    names = header(args)
    folder = tempfile.mkdtemp(prefix="steerfeel-memory-")
    try:
        start = time.monotonic()
        path, spike_row = write_run(folder, names, args.rows)
        size = os.path.getsize(path)
        print(f"wrote {path}: {args.rows} rows x {len(names)} columns, {size / 1e6:.0f} MB "
              f"in {time.monotonic() - start:.0f} s", flush=True)
        rss, wall, how = peak_rss_kb([sys.executable, os.path.join(TOOLS, "report.py"),
                                      folder, "--plots"])
        pngs = sorted(n for n in os.listdir(folder) if n.endswith(".png"))
        print(f"report.py --plots: peak RSS {rss / 1024:.0f} MiB ({how}), wall {wall:.0f} s, "
              f"wrote {', '.join(pngs) or 'no PNG'}")
        sys.path.insert(0, TOOLS)
        import plot_run
        series, *_ = plot_run.load_run(path)
        t, y = series["time:ref_torque_Nm"]
        kept = float(y.max()) == SPIKE and abs(float(t[np.argmax(y)]) - spike_row * 1e-3) < 1e-9
        print(f"decimated ref_torque_Nm: {len(t)} points; one-sample spike at row "
              f"{spike_row} kept exactly: {'yes' if kept else 'NO'}")
        return 0 if kept and len(pngs) == 2 else 1
    finally:
        if args.keep:
            print(f"kept {folder}")
        else:
            shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
