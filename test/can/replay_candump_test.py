#!/usr/bin/env python3
"""steerfeel-replay on a candump log (host; no CAN needed): a log written here, frame by frame,
with python cantools from the DBC and this file's own CRC-8/SAE-J1850, in candump -L's text
format. The replay's run.csv must carry the angles, speeds and recorded torques those frames
mean, worked out here by hand from the DBC's scaling and the rig's 4096 counts/rev, 1:9.

usage: replay_candump_test.py REPLAY DBC SRC"""
import csv
import math
import os
import subprocess
import sys
import tempfile
import unittest

import cantools

REPLAY, DBC, SRC = sys.argv[1:4]
del sys.argv[1:4]


def crc8(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


class ReplayOfACandumpLog(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        db = cantools.database.load_file(DBC, strict=True)
        cls.tmp = tempfile.TemporaryDirectory()
        log = os.path.join(cls.tmp.name, "bus.log")

        def frame(name, sig, counter):
            m = db.get_message_by_name(name)
            sig = dict(sig, **{name + "_CRC": 0, name + "_Counter": counter % 16})
            b = bytearray(m.encode(sig, strict=True))
            d = int(m.dbc.attributes["E2E_DataID"].value)
            b[0] = crc8(bytes([d & 0xFF, d >> 8]) + bytes(b[1:]))
            return "%03X#%s" % (m.frame_id, b.hex().upper())

        cls.n = 200
        lines = []
        t0 = 1700000000.0
        for k in range(cls.n):
            t = t0 + k * 0.001
            if k % 10 == 0:
                lines.append((t, frame("VEH_Speed", {"VEH_Speed": 8.33}, k // 10)))
            counts = 100 * k - 5000  # rotor counts, a ramp through 0
            lines.append((t + 0.0001, frame("FFB_Status", {
                "FFB_Faults": 0, "FFB_RotorPosition": counts, "FFB_Speed": 0.25,
                "FFB_TorqueEstimate": -0.5}, k)))
            if k % 2 == 0:
                lines.append((t + 0.0002, frame("RACK_Status", {
                    "RACK_Faults": 0, "RACK_PinionAngle": 0.001 * k, "RACK_PinionRate": 1.0,
                    "RACK_Load": 0.0}, k // 2)))
            lines.append((t + 0.0005, frame("FFB_TorqueCmd", {
                "FFB_Enable": 1, "FFB_Mode": 1, "FFB_TorqueSetpoint": 0.002 * k}, k)))
        lines.append((t0 + 0.5, "7AB#0102"))  # foreign: counted, ignored
        with open(log, "w") as f:
            for t, fr in lines:
                f.write("(%.6f) vcan0 %s\n" % (t, fr))
        out = os.path.join(cls.tmp.name, "out")
        r = subprocess.run([REPLAY, log, "-o", out, "--scenario",
                            os.path.join(SRC, "scenarios", "thesis", "ramp_steer_30kmh.yaml"),
                            "--no-plots", "--name", "bus"], capture_output=True, text=True)
        cls.r = r
        cls.rows = []
        if r.returncode == 0:
            with open(os.path.join(out, "bus", "run.csv")) as f:
                cls.rows = list(csv.DictReader(f))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_replays_every_ffb_status_after_the_first_speed(self):
        self.assertEqual(self.r.returncode, 0, self.r.stderr)
        self.assertEqual(len(self.rows), self.n)

    def test_angles_speeds_and_torques_are_what_the_frames_mean(self):
        self.assertEqual(self.r.returncode, 0, self.r.stderr)
        for k, row in enumerate(self.rows):
            counts = 100 * k - 5000
            # 4096 counts per rotor turn, rotor = 9 x wheel (config/rig/thesis_rig.yaml).
            self.assertAlmostEqual(float(row["wheel_angle_rad"]),
                                   counts * 2 * math.pi / (4096 * 9), places=12)
            self.assertAlmostEqual(float(row["wheel_rate_rads"]), 0.25, places=12)
            self.assertAlmostEqual(float(row["speed_mps"]), 8.33, places=9)
            # The rack's newest status before this FFb status (written 0.1 ms after it, every
            # second k): that of k - 2 for an even k, k - 1 for an odd one; none (0) at k = 0.
            newest = max(0, k - 2) if k % 2 == 0 else k - 1
            self.assertAlmostEqual(float(row["pinion_angle_rad"]), 0.001 * newest, places=9)
            # The torque the gateway sent right after this status.
            self.assertAlmostEqual(float(row["recorded_ref_torque_Nm"]), 0.002 * k, places=9)
            self.assertAlmostEqual(float(row["time_s"]), k * 0.001 + 0.0001, places=6)


if __name__ == "__main__":
    unittest.main(verbosity=2)
