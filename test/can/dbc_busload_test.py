#!/usr/bin/env python3
"""can.busload: the rig's default cycle times stay <= 50 % of a 1 Mbit/s bus (worst case).

Also checks tools/can_busload.py itself against numbers worked out by hand, so the gate can
fail: frame lengths from the worst-case stuffing formula (published: 135 bits for an 8-byte
standard frame, 160 for an extended one), the default total, and the exit status over a limit.

usage: dbc_busload_test.py TOOLS/CAN_BUSLOAD.PY DBC
"""
import importlib.util
import subprocess
import sys

import cantools


def main():
    tool, dbc = sys.argv[1], sys.argv[2]
    spec = importlib.util.spec_from_file_location("can_busload", tool)
    bl = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bl)
    failures = []

    def expect(what, got, want):
        if got != want:
            failures.append(f"{what}: got {got!r}, want {want!r}")

    # why: 8n + 47 + floor((34 + 8n - 1)/4): n=8: 64+47+24; n=4: 32+47+16; n=0: 47+8.
    expect("bits, 8 bytes, 11-bit", bl.frame_bits(8), 135)
    expect("bits, 4 bytes, 11-bit", bl.frame_bits(4), 95)
    expect("bits, 0 bytes, 11-bit", bl.frame_bits(0), 55)
    # why: 8n + 67 + floor((54 + 8n - 1)/4): n=8: 64+67+29; n=0: 67+13.
    expect("bits, 8 bytes, 29-bit", bl.frame_bits(8, extended=True), 160)
    expect("bits, 0 bytes, 29-bit", bl.frame_bits(0, extended=True), 80)

    db = cantools.database.load_file(dbc, strict=True)
    rows, events = bl.busload(db)
    total = sum(r[6] for r in rows)
    # why: 2 x 135 bits at 1 kHz + 2 x 135 at 500 Hz + 95 at 100 Hz
    #      = 270000 + 135000 + 9500 = 414500 bit/s (41.45 % of 1 Mbit/s, 82.9 % of 500 kbit/s).
    expect("default total bit/s", round(total), 414500)
    expect("event frames", events, [])
    rows, _ = bl.busload(db, {"FFB_TorqueCmd": 2, "FFB_Status": 2, "RACK_PosCmd": 4,
                              "RACK_Status": 4})
    # why: 135000 (FFb pair at 500 Hz) + 67500 (rack pair at 250 Hz) + 9500 = 212000.
    expect("500 kbit/s plan bit/s", round(sum(r[6] for r in rows)), 212000)

    def run(*args):
        return subprocess.run([sys.executable, tool, dbc, *args], capture_output=True,
                              text=True).returncode

    # The gate itself: defaults within 50 % at 1 Mbit/s.
    expect("exit, defaults, 50 % at 1 Mbit/s", run("--max-load", "0.5", "--bitrate", "1000000"), 0)
    # ... and it fails when over: 41.45 % > 40 %, 82.9 % > 50 % at 500 kbit/s.
    expect("exit, defaults, 40 % at 1 Mbit/s", run("--max-load", "0.4", "--bitrate", "1000000"), 1)
    expect("exit, defaults, 50 % at 500 kbit/s", run("--max-load", "0.5", "--bitrate", "500000"), 1)
    expect("exit, unknown --cycle message", run("--cycle", "NO_SUCH=1"), 2)

    for f in failures:
        print("FAIL", f)
    if failures:
        return 1
    print(f"worst case {total:.0f} bit/s = {100 * total / 1e6:.2f} % of 1 Mbit/s: within 50 %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
