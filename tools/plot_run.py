#!/usr/bin/env python3
"""Plot one simulation run: torque vs pinion angle and time series.

Reads RUN_DIR/run.csv, looking its columns up by name (order and further
columns do not matter): time_s, wheel_angle_rad, wheel_rate_rads,
pinion_angle_rad (and pinion_ref_rad if present, preferred for the torque plot),
driver_torque_Nm, ref_torque_Nm, and the estimated torque: estimated_torque_Nm
if present, else actuator_torque_Nm + cogging_torque_Nm; speed_mps is used for
the title if present. A trace whose column is missing is left out with a note
(printed as a warning); only a run.csv with nothing to draw is an error.
Optionally reads RUN_DIR/curve.csv (steerfeel-curve format: drawn as a thin grey
"generator curve") and RUN_DIR/summary.json (field "scenario" for the title).

Writes RUN_DIR/torque_vs_angle.png (thesis Fig. 6.1 style: reference solid,
estimated dashed) and RUN_DIR/time_series.png (angles [rad]; wheel rate
[rad/s]; driver, reference and estimated torque [N·m]), each under a temporary
name first. run.csv is read in batches of lines, only the columns above, and
decimated while reading to a min/max envelope of at most 2000 buckets of rows
per trace (every bucket's exact extremes are kept), so memory stays bounded for
runs of any length.
"""

import argparse
import json
import math
import os
import sys
from collections import namedtuple

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from steerfeel_plots import (CURVE_COLUMNS, MAX_BUCKETS, ColumnReader, CsvError,  # noqa: E402
                             Envelope, count_lines, curve_groups, curve_label, new_figure,
                             read_csv, save_figure, torque_axes)

OUTPUTS = ("torque_vs_angle.png", "time_series.png")
EST = "estimated torque"  # name of the derived column in the decimated data

PlotResult = namedtuple("PlotResult", "outputs notes")

# time series: (axes row, column, style, colour, label)
TIME_TRACES = (
    (0, "wheel_angle_rad", "-", "C0", "wheel angle"),
    (0, "pinion_angle_rad", "--", "C1", "pinion angle"),
    (1, "wheel_rate_rads", "-", "C2", "wheel rate"),
    (2, "driver_torque_Nm", "-", "C4", "driver"),
    (2, "ref_torque_Nm", "-", "C0", "reference τ_ref"),
    (2, EST, "--", "C3", "estimated"),
)


class _Stats:
    """Running figures over all rows: finite min/max of some columns, and the sums for the
    correlation of two columns (shifted by their first finite values, against cancellation)."""

    def __init__(self):
        self.lo, self.hi = {}, {}
        self.shift = None
        self.n = 0
        self.s = np.zeros(5)  # sum x, y, xx, yy, xy

    def range(self, name, v):
        v = v[np.isfinite(v)]
        if v.size:
            self.lo[name] = min(self.lo.get(name, math.inf), float(v.min()))
            self.hi[name] = max(self.hi.get(name, -math.inf), float(v.max()))

    def pair(self, x, y):
        ok = np.isfinite(x) & np.isfinite(y)
        x, y = x[ok], y[ok]
        if not x.size:
            return
        if self.shift is None:
            self.shift = (float(x[0]), float(y[0]))
        x, y = x - self.shift[0], y - self.shift[1]
        self.n += x.size
        self.s += [x.sum(), y.sum(), (x * x).sum(), (y * y).sum(), (x * y).sum()]

    def corr(self):
        """Pearson correlation, or None with <= 10 pairs or a constant column."""
        if self.n <= 10:
            return None
        n, (sx, sy, sxx, syy, sxy) = self.n, self.s
        vx, vy = n * sxx - sx * sx, n * syy - sy * sy
        if vx <= 0 or vy <= 0:
            return None
        return (n * sxy - sx * sy) / math.sqrt(vx * vy)


def run_title(run_dir, notes):
    scenario = None
    summary = os.path.join(run_dir, "summary.json")
    if os.path.exists(summary):
        try:
            with open(summary, encoding="utf-8") as f:
                scenario = json.load(f).get("scenario")
        except (OSError, ValueError, AttributeError) as e:
            notes.append(f"{summary}: ignored ({e})")
    return str(scenario) if scenario else os.path.basename(os.path.abspath(run_dir))


def speed_suffix(stats):
    if "speed_mps" not in stats.lo:
        return ""
    lo, hi = stats.lo["speed_mps"] * 3.6, stats.hi["speed_mps"] * 3.6
    return f" ({lo:.3g} km/h)" if hi - lo < 0.1 else f" ({lo:.3g}–{hi:.3g} km/h)"


def load_run(path, buckets=MAX_BUCKETS, chunk_bytes=None):
    """Read run.csv at path in batches and decimate it.

    Returns (series, stats, notes, reader): series maps trace names ("time:<column>" and
    "angle:<column>", <column> being EST for the estimated torque) to decimated (x, y);
    traces whose columns are missing are left out with a note naming them.
    """
    reader = ColumnReader(path) if chunk_bytes is None else ColumnReader(path, chunk_bytes)
    notes = []
    where = f"{reader.path}:{reader.header_line}"

    def missing(what, consequence):
        notes.append(f"{where}: missing column {what}: {consequence}")

    base = ("wheel_angle_rad", "pinion_angle_rad", "wheel_rate_rads", "driver_torque_Nm",
            "ref_torque_Nm")
    for col in base:
        if col not in reader:
            missing(repr(col), "its traces are left out")
    est_cols = None
    if "estimated_torque_Nm" in reader:
        est_cols = ("estimated_torque_Nm",)
    elif "actuator_torque_Nm" in reader and "cogging_torque_Nm" in reader:
        est_cols = ("actuator_torque_Nm", "cogging_torque_Nm")
    else:
        missing("'estimated_torque_Nm' (or both 'actuator_torque_Nm' and "
                "'cogging_torque_Nm')", "the estimated torque is left out")
    present = {c for c in base if c in reader} | ({EST} if est_cols else set())

    env = Envelope(count_lines(reader.path), buckets)
    if "time_s" in reader:
        for _, col, *_ in TIME_TRACES:
            if col in present:
                env.add_trace("time:" + col, "time_s", col)
    else:
        missing("'time_s'", "no time series plot")
    angle_col = "pinion_ref_rad" if "pinion_ref_rad" in reader else "pinion_angle_rad"
    if angle_col in reader:
        for col in ("ref_torque_Nm", EST):
            if col in present:
                env.add_trace("angle:" + col, angle_col, col, keys=(angle_col, col))
    else:
        missing("'pinion_ref_rad' or 'pinion_angle_rad'", "no torque vs angle plot")
    if not env.traces:
        raise CsvError(reader.path, reader.header_line, "nothing to plot: " +
                       "; ".join(n.split(": ", 1)[1] for n in notes))

    stats = _Stats()
    wanted = [c for c in env.columns() if c != EST] + list(est_cols or ())
    if "speed_mps" in reader:
        wanted.append("speed_mps")
    for chunk in reader.chunks(wanted):
        if est_cols:
            chunk[EST] = (chunk[est_cols[0]] if len(est_cols) == 1
                          else chunk[est_cols[0]] + chunk[est_cols[1]])
        if "speed_mps" in chunk:
            stats.range("speed_mps", chunk["speed_mps"])
        if angle_col in chunk:
            stats.range(angle_col, chunk[angle_col])
        if est_cols and "ref_torque_Nm" in chunk:
            stats.pair(chunk["ref_torque_Nm"], chunk[EST])
        env.feed(chunk)
    series = env.finish()
    corr = stats.corr()
    if corr is not None and corr < -0.5:
        notes.append(f"estimated torque ({' + '.join(est_cols)}) is anti-correlated with "
                     "ref_torque_Nm: check its sign convention (τ_ref resists a positive angle)")
    stats.angle_col = angle_col
    return series, stats, notes, reader


def plot_run(run_dir, buckets=MAX_BUCKETS):
    """Write the PNGs of run_dir; return PlotResult(outputs, notes). Raises CsvError/OSError."""
    series, stats, notes, _ = load_run(os.path.join(run_dir, "run.csv"), buckets)
    curve = None
    curve_path = os.path.join(run_dir, "curve.csv")
    if os.path.exists(curve_path):
        curve = read_csv(curve_path, required=CURVE_COLUMNS)
    title = run_title(run_dir, notes) + speed_suffix(stats)
    outs = []

    # torque vs pinion angle: the reference pinion angle (wheel angle / steering ratio) the
    # generator works on, when the run has it; the rack's pinion stops at an end-stop or a curb
    # while the wheel goes on, which would draw the torque rise as a vertical line.
    angle_traces = [(n, series[n]) for n in ("angle:ref_torque_Nm", "angle:" + EST)
                    if n in series]
    if angle_traces:
        fig, ax = new_figure(figsize=(8, 5))
        if curve is not None:
            # only the stretch of the curve the run covers (plus a margin), so that a
            # +-10 rad end-stop map does not squash a small-angle run
            lo = stats.lo.get(stats.angle_col, -np.inf)
            hi = stats.hi.get(stats.angle_col, np.inf)
            pad = max(0.15 * (hi - lo), 0.2) if math.isfinite(hi - lo) else 0.2
            groups = curve_groups(curve)
            with_rate = len({r for _, r, _ in groups}) > 1
            for speed, rate, rows in groups:
                a = curve["angle_rad"][rows]
                keep = (a >= lo - pad) & (a <= hi + pad)
                label = "generator curve"
                if len(groups) > 1:
                    label += f" ({curve_label(speed, rate, with_rate)})"
                ax.plot(np.where(keep, a, np.nan), curve["torque_Nm"][rows], color="0.55",
                        linewidth=0.8, label=label, zorder=1)
        for name, (x, y) in angle_traces:
            if name.endswith(EST):
                ax.plot(x, y, "--", color="C3", linewidth=1.2, label="estimated", zorder=2)
            else:
                ax.plot(x, y, "-", color="C0", linewidth=1.4, label="reference τ_ref",
                        zorder=3)
        torque_axes(ax, f"{title}: torque vs pinion angle", "torque [N·m]")
        ax.legend(loc="best", fontsize="small")
        outs.append(save_figure(fig, os.path.join(run_dir, OUTPUTS[0])))

    # time series
    time_traces = [tr for tr in TIME_TRACES if "time:" + tr[1] in series]
    if time_traces:
        fig, axes = new_figure(figsize=(9, 8), nrows=3, sharex=True)
        for row, col, style, colour, label in time_traces:
            t, y = series["time:" + col]
            axes[row].plot(t, y, style, color=colour, linewidth=1.0, label=label)
        axes[0].set_ylabel("angle [rad]")
        axes[1].set_ylabel("rate [rad/s]")
        axes[2].set_ylabel("torque [N·m]")
        axes[2].set_xlabel("time [s]")
        for ax in axes:
            ax.grid(True, alpha=0.4)
            if ax.get_lines():
                ax.legend(loc="upper right", fontsize="small")
        axes[0].set_title(f"{title}: time series")
        outs.append(save_figure(fig, os.path.join(run_dir, OUTPUTS[1])))
    return PlotResult(outs, notes)


def main(argv=None):
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir", metavar="RUN_DIR", help="folder holding run.csv")
    args = p.parse_args(argv)
    try:
        result = plot_run(args.run_dir)
    except (CsvError, OSError) as e:
        print(f"plot_run: error: {e}", file=sys.stderr)
        return 1
    for note in result.notes:
        print(f"plot_run: warning: {note}", file=sys.stderr)
    print("\n".join(result.outputs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
