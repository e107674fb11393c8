#!/usr/bin/env python3
"""Worst-case CAN bus load of the rig's cyclic frames, from the CAN database.

Each classic CAN frame with n data bytes takes at most (worst-case bit stuffing; Davis,
Burns, Bril, Lukkien, "Controller Area Network (CAN) schedulability analysis", 2007)
    11-bit ID:  8n + 47 + floor((34 + 8n - 1) / 4) bits   (n = 8: 135)
    29-bit ID:  8n + 67 + floor((54 + 8n - 1) / 4) bits   (n = 8: 160)
including the 3-bit interframe space. The load is the sum over cyclic messages of
bits / cycle time, divided by the bitrate. Messages without GenMsgCycleTime are event frames
and are listed, not counted.

usage: can_busload.py [DBC] [--bitrate BPS ...] [--cycle NAME=MS ...] [--max-load FRACTION]
                      [--markdown]
With --max-load the exit status is 1 if the load at any of the bitrates exceeds it.
"""
import argparse
import os
import sys

DEFAULT_DBC = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "config", "can",
                           "steerfeel_rig.dbc")
DEFAULT_BITRATES = (1_000_000, 500_000)


def frame_bits(dlc, extended=False):
    """Worst-case length in bits of a classic data frame with `dlc` data bytes."""
    if not 0 <= dlc <= 8:
        raise ValueError(f"dlc {dlc}: a classic CAN frame has 0..8 data bytes")
    if extended:
        return 8 * dlc + 67 + (54 + 8 * dlc - 1) // 4
    return 8 * dlc + 47 + (34 + 8 * dlc - 1) // 4


def busload(db, cycle_overrides=None):
    """Rows (name, frame_id, extended, dlc, cycle_ms, bits, bits_per_s) of the cyclic messages
    and the names of the event (non-cyclic) ones. cycle_overrides: {name: ms}."""
    cycle_overrides = dict(cycle_overrides or {})
    rows, events = [], []
    for m in db.messages:
        cycle = cycle_overrides.pop(m.name, m.cycle_time)
        if not cycle:
            events.append(m.name)
            continue
        if cycle <= 0:
            raise ValueError(f"{m.name}: cycle time {cycle} ms must be > 0")
        bits = frame_bits(m.length, m.is_extended_frame)
        rows.append((m.name, m.frame_id, m.is_extended_frame, m.length, cycle, bits,
                     bits * 1000.0 / cycle))
    if cycle_overrides:
        raise ValueError(f"--cycle: no such message(s) {sorted(cycle_overrides)}")
    return rows, events


def table(rows, bitrates, markdown=False):
    head = ["message", "ID", "DLC", "cycle ms", "bits", "bit/s"] + [
        f"load @ {b / 1e6:g} Mbit/s" if b >= 1e6 else f"load @ {b / 1e3:g} kbit/s"
        for b in bitrates]
    body = []
    for name, fid, ext, dlc, cycle, bits, bps in rows:
        body.append([name, f"0x{fid:03X}" + (" (ext)" if ext else ""), str(dlc), f"{cycle:g}",
                     str(bits), f"{bps:.0f}"] + [f"{100 * bps / b:.2f} %" for b in bitrates])
    total = sum(r[6] for r in rows)
    body.append(["total", "", "", "", "", f"{total:.0f}"] +
                [f"{100 * total / b:.2f} %" for b in bitrates])
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
        lines += ["| " + " | ".join(r) + " |" for r in body]
        return "\n".join(lines)
    widths = [max(len(r[i]) for r in [head] + body) for i in range(len(head))]
    fmt = lambda r: "  ".join(c.rjust(w) if i else c.ljust(w)  # noqa: E731
                              for i, (c, w) in enumerate(zip(r, widths)))
    return "\n".join([fmt(head), fmt(["-" * w for w in widths])] + [fmt(r) for r in body])


def parse_cycle(text):
    name, sep, ms = text.partition("=")
    if not sep:
        raise argparse.ArgumentTypeError(f"--cycle {text!r}: expected NAME=MS")
    try:
        return name, float(ms)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--cycle {text!r}: {ms!r} is not a number") from None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dbc", nargs="?", default=DEFAULT_DBC,
                    help="CAN database (default: %(default)s)")
    ap.add_argument("--bitrate", type=int, action="append",
                    help="bit/s (repeatable; default 1000000 and 500000)")
    ap.add_argument("--cycle", type=parse_cycle, action="append", default=[],
                    help="override a message's cycle time, NAME=MS (repeatable)")
    ap.add_argument("--max-load", type=float,
                    help="fail (exit 1) if the load exceeds this fraction")
    ap.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = ap.parse_args(argv)

    import cantools  # here, so that --help works without the venv

    db = cantools.database.load_file(args.dbc, strict=True)
    bitrates = args.bitrate or list(DEFAULT_BITRATES)
    try:
        rows, events = busload(db, dict(args.cycle))
    except ValueError as e:
        print(f"can_busload: {e}", file=sys.stderr)
        return 2
    print(table(rows, bitrates, args.markdown))
    if events:
        print(f"event frames (not counted): {', '.join(events)}")
    total = sum(r[6] for r in rows)
    status = 0
    if args.max_load is not None:
        for b in bitrates:
            load = total / b
            verdict = "over" if load > args.max_load else "within"
            print(f"{load * 100:.2f} % at {b} bit/s: {verdict} the limit {args.max_load * 100:g} %")
            if load > args.max_load:
                status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
