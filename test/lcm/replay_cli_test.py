"""steerfeel-replay end to end: a log steerfeel-sim --lcm-log wrote is replayed open loop; with
the same scenario the controller (deterministic) reproduces the recorded tau_ref bitwise, with
another feel parameter it does not; bad logs and bad usage are refused with messages.

Run by ctest: python replay_cli_test.py STEERFEEL_REPLAY STEERFEEL_SIM SOURCE_DIR
(PYTHONPATH: lcm-gen's Python modules, for the hand-made logs).
"""
import csv
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import unittest

EXE = sys.argv[1] if len(sys.argv) > 1 else "steerfeel-replay"
SIM = sys.argv[2] if len(sys.argv) > 2 else "steerfeel-sim"
SRC = sys.argv[3] if len(sys.argv) > 3 else "."
sys.path.insert(0, os.path.join(SRC, "test", "apps"))
import common_cli  # noqa: E402

SCENARIO = os.path.join(SRC, "scenarios", "thesis", "ramp_steer_60kmh.yaml")
PARAMS = os.path.join(SRC, "config", "feel", "thesis.yaml")
FEATURES = "base_torque,friction,understeer,end_stop"  # the scenario's feel.features
NAME = "ramp_steer_60kmh"
# run.csv columns a log does not carry (the replay writes NaN)
NOT_IN_LOG = ("driver_torque_Nm", "actuator_torque_Nm", "cogging_torque_Nm", "rack_load_Nm",
              "sideslip_rad", "slip_front_rad", "x_m", "y_m", "heading_rad",
              "aligning_torque_Nm", "driver_phase")


def columns(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        rows = list(r)
    return header, {h: [float(row[i]) for row in rows] for i, h in enumerate(header)}


def load_json(path):
    with open(path) as f:
        return json.load(f)


def replay(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


def event_starts(data):
    """Byte offsets of the events of an LCM log (its header read here, independently)."""
    starts, at = [], 0
    while at + 28 <= len(data):
        sync, _, _, clen, dlen = struct.unpack(">IqqiI", data[at:at + 28])
        assert sync == 0xEDA1DA01
        starts.append(at)
        at += 28 + clen + dlen
    return starts


class ReplayTool(common_cli.CommonCli, unittest.TestCase):
    EXE, SRC, PROGRAM = EXE, SRC, "steerfeel-replay"
    VALUE_OPTION = "--name"  # given last, without its value

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.log = os.path.join(cls.tmp.name, "ramp.lcm")
        cls.sim_out = os.path.join(cls.tmp.name, "sim")
        r = subprocess.run([SIM, SCENARIO, "-o", cls.sim_out, "--no-plots", "--lcm-log", cls.log],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        self.t = tempfile.TemporaryDirectory()
        self.d = self.t.name

    def tearDown(self):
        self.t.cleanup()

    @property
    def VALID_ARGS(self):
        return (self.log, "-o", os.path.join(self.d, "out"), "--scenario", SCENARIO, "--no-plots")

    def run_dir(self, name=NAME + "_replay"):
        return os.path.join(self.d, "out", name)

    def replay_ok(self, *args):
        r = replay(self.log, "-o", os.path.join(self.d, "out"), *args)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return r

    def test_same_scenario_reproduces_the_recorded_tau_ref_bitwise(self):
        self.replay_ok("--scenario", SCENARIO, "--no-plots")
        header, run = columns(os.path.join(self.run_dir(), "run.csv"))
        sim_header, sim = columns(os.path.join(self.sim_out, NAME, "run.csv"))
        self.assertEqual(header, sim_header + ["recorded_ref_torque_Nm"])
        n = len(run["time_s"])
        self.assertEqual(n, 17000)  # 17 s at 1 ms: one row per rig state
        for i in range(n):
            self.assertEqual(run["ref_torque_Nm"][i], run["recorded_ref_torque_Nm"][i], i)
        # Independently of the log's commands: the new tau_ref at state T is what the closed
        # loop held in the step after T (sim row i + 1, rows at T + 1 ms).
        for i in range(n - 1):
            self.assertEqual(run["ref_torque_Nm"][i], sim["ref_torque_Nm"][i], i)
            self.assertEqual(run["pinion_ref_rad"][i], sim["pinion_ref_rad"][i], i)
        self.assertGreater(max(run["ref_torque_Nm"]), 4.5)  # not a run of zeros
        s = load_json(os.path.join(self.run_dir(), "summary.json"))
        self.assertEqual(s["metrics"]["max_abs(ref_torque_Nm - recorded_ref_torque_Nm)"], 0.0)
        self.assertEqual(s["replay"]["states_replayed"], 17000)
        self.assertEqual(s["replay"]["states_with_recorded_command"], 17000)
        self.assertEqual(s["replay"]["states_without_vehicle_state"], 0)
        self.assertIs(s["checked"], False)
        self.assertEqual(s["expectations"], [])

    def test_another_feel_value_changes_tau_ref(self):
        # Friction amplitude 1 -> 0.5 N m: tau_ref falls by 0.5 tanh(5 rate) (eq. 4.5); the
        # encoder rate stays below 0.3 rad/s, so at most 0.5 tanh(1.5) = 0.45 N m.
        r = self.replay_ok("--scenario", SCENARIO, "--no-plots", "--set",
                           "feel.set.friction.amplitude_Nm=0.5")
        _, run = columns(os.path.join(self.run_dir(), "run.csv"))
        diff = [a - b for a, b in zip(run["recorded_ref_torque_Nm"], run["ref_torque_Nm"])]
        self.assertGreater(max(diff), 0.3)
        self.assertLessEqual(max(diff), 0.5 * math.tanh(1.5))
        self.assertGreaterEqual(min(diff), 0.0)
        s = load_json(os.path.join(self.run_dir(), "summary.json"))
        self.assertAlmostEqual(s["metrics"]["max_abs(ref_torque_Nm - recorded_ref_torque_Nm)"],
                               max(diff), places=12)
        self.assertIn("max |new - recorded tau_ref| = 0.4", r.stdout)

    def test_params_mode_takes_the_period_from_the_log_and_reproduces_too(self):
        self.replay_ok("--params", PARAMS, "--features", FEATURES, "--no-plots", "--name", "p")
        _, run = columns(os.path.join(self.run_dir("p"), "run.csv"))
        self.assertEqual(run["ref_torque_Nm"], run["recorded_ref_torque_Nm"])
        s = load_json(os.path.join(self.run_dir("p"), "summary.json"))
        self.assertAlmostEqual(s["replay"]["controller_period_s"], 0.001, places=12)
        self.assertEqual(s["features"], FEATURES)
        # feel.KEY and the scenario's feel.set.KEY spelling both set the file's key
        for key in ("feel.friction.amplitude_Nm=0.5", "feel.set.friction.amplitude_Nm=0.5"):
            self.replay_ok("--params", PARAMS, "--features", FEATURES, "--no-plots", "--name", "q",
                           "--set", key, "--period-s", "0.001")
            _, run = columns(os.path.join(self.run_dir("q"), "run.csv"))
            self.assertNotEqual(run["ref_torque_Nm"], run["recorded_ref_torque_Nm"])

    def test_columns_the_log_cannot_give_are_nan_and_their_metrics_null(self):
        self.replay_ok("--scenario", SCENARIO, "--no-plots")
        _, run = columns(os.path.join(self.run_dir(), "run.csv"))
        for c in NOT_IN_LOG:
            self.assertTrue(all(math.isnan(v) for v in run[c]), c)
        # the wheel columns are the encoder's
        self.assertEqual(run["wheel_rate_rads"], run["encoder_rate_rads"])
        s = load_json(os.path.join(self.run_dir(), "summary.json"))
        self.assertIsNone(s["metrics"]["max_abs(driver_torque_Nm)"])
        self.assertIsNone(s["metrics"]["max_abs(rack_load_Nm)"])
        self.assertGreater(s["metrics"]["max_abs(ref_torque_Nm)"], 4.5)

    def test_plots_and_report_as_steerfeel_sim_draws_them(self):
        r = self.replay_ok("--scenario", SCENARIO)
        for f in ("torque_vs_angle.png", "time_series.png", "summary.json", "run.csv"):
            self.assertTrue(os.path.exists(os.path.join(self.run_dir(), f)), f)
        self.assertTrue(os.path.exists(os.path.join(self.d, "out", "index.html")))
        self.assertIn("report:", r.stdout)
        self.assertEqual(load_json(os.path.join(self.d, "out", "runs.json")),
                         {"runs": [NAME + "_replay"]})

    def test_a_delayed_run_replays_too_and_its_last_states_have_no_recorded_command(self):
        log = os.path.join(self.d, "delayed.lcm")
        r = subprocess.run([SIM, SCENARIO, "-o", os.path.join(self.d, "sim"), "--no-plots",
                            "--lcm-log", log, "--set", "link.delay_s=0.003"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        r = replay(log, "-o", os.path.join(self.d, "out"), "--scenario", SCENARIO, "--no-plots",
                   "--set", "link.delay_s=0.003")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        _, run = columns(os.path.join(self.run_dir(), "run.csv"))
        self.assertEqual(len(run["time_s"]), 17000)
        rec = run["recorded_ref_torque_Nm"]
        self.assertTrue(all(math.isnan(v) for v in rec[-6:]))  # 2 N = 6 answers still in flight
        self.assertEqual(run["ref_torque_Nm"][:-6], rec[:-6])

    def test_a_truncated_log_is_exit_1_naming_file_and_offset(self):
        with open(self.log, "rb") as f:
            data = f.read(100000)
        cut = os.path.join(self.d, "cut.lcm")
        with open(cut, "wb") as f:
            f.write(data[:5000])
        last = max(s for s in event_starts(data) if s < 5000)
        r = replay(cut, "-o", os.path.join(self.d, "out"), "--scenario", SCENARIO, "--no-plots")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn(f"steerfeel-replay: {cut}: byte {last}: truncated event", r.stderr)
        self.assertFalse(os.path.exists(self.run_dir()))

    def test_not_a_log_is_exit_1_at_byte_0(self):
        p = os.path.join(self.d, "run.csv")
        with open(p, "w") as f:
            f.write("time_s,speed_mps\n" + "0,1\n" * 20)
        r = replay(p, "-o", os.path.join(self.d, "out"), "--scenario", SCENARIO, "--no-plots")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn(f"{p}: byte 0: not an LCM log event", r.stderr)

    def test_a_missing_log_is_exit_1_naming_it(self):
        p = os.path.join(self.d, "nope.lcm")
        r = replay(p, "-o", os.path.join(self.d, "out"), "--scenario", SCENARIO, "--no-plots")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn(p, r.stderr)

    def test_a_message_that_does_not_decode_is_exit_1_naming_event_offset_and_channel(self):
        import lcm
        from steerfeel.vehicle_state_t import vehicle_state_t
        p = os.path.join(self.d, "bad.lcm")
        w = lcm.EventLog(p, "w")
        w.write_event(0, "STEERFEEL_VEHICLE_STATE", vehicle_state_t().encode())
        w.write_event(0, "STEERFEEL_RIG_STATE", vehicle_state_t().encode())
        w.close()
        r = replay(p, "-o", os.path.join(self.d, "out"), "--scenario", SCENARIO, "--no-plots")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        with open(p, "rb") as f:
            starts = event_starts(f.read())
        self.assertIn(f"{p}: byte {starts[1]}: event 1 on STEERFEEL_RIG_STATE: not one whole "
                      "rig_state_t", r.stderr)

    def test_a_rig_state_without_a_vehicle_state_is_skipped_and_counted(self):
        import lcm
        from steerfeel.rig_state_t import rig_state_t
        from steerfeel.vehicle_state_t import vehicle_state_t
        p = os.path.join(self.d, "unpaired.lcm")
        w = lcm.EventLog(p, "w")
        rig = rig_state_t()
        rig.sequence = 1
        w.write_event(0, "STEERFEEL_RIG_STATE", rig.encode())  # no vehicle state yet
        veh = vehicle_state_t()
        veh.time_s = 0.001
        w.write_event(1000, "STEERFEEL_VEHICLE_STATE", veh.encode())
        rig.time_s, rig.sequence = 0.001, 2
        w.write_event(1000, "STEERFEEL_RIG_STATE", rig.encode())
        w.close()
        r = replay(p, "-o", os.path.join(self.d, "out"), "--params", PARAMS, "--period-s",
                   "0.001", "--no-plots", "--name", "u")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("1 of 2 rig states have no vehicle state at or before them", r.stderr)
        s = load_json(os.path.join(self.run_dir("u"), "summary.json"))
        self.assertEqual(s["replay"]["states_without_vehicle_state"], 1)
        self.assertEqual(s["replay"]["states_replayed"], 1)
        self.assertIsNone(s["metrics"]["max_abs(ref_torque_Nm - recorded_ref_torque_Nm)"])

    def test_a_run_folder_that_is_a_symbolic_link_is_refused(self):
        out = os.path.join(self.d, "out")
        os.makedirs(os.path.join(self.d, "elsewhere"))
        os.makedirs(out)
        os.symlink(os.path.join(self.d, "elsewhere"), os.path.join(out, "x"))
        r = replay(self.log, "-o", out, "--scenario", SCENARIO, "--no-plots", "--name", "x")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("is a symbolic link", r.stderr)
        self.assertEqual(os.listdir(os.path.join(self.d, "elsewhere")), [])

    def test_usage_errors_exit_2(self):
        out = os.path.join(self.d, "out")
        for args, what in (((), "exactly one of --scenario"),
                           (("--scenario", SCENARIO, "--params", PARAMS), "excludes"),
                           (("--scenario", SCENARIO, "--features", "all"), "requires"),
                           (("--scenario", SCENARIO, "--period-s", "0.001"), "requires"),
                           (("--params", PARAMS, "--period-s", "0"), "--period-s"),
                           (("--scenario", SCENARIO, "--name", "../x"), "--name"),
                           (("--params", PARAMS, "--set", "rig.x=1"), "only feel.*")):
            r = replay(self.log, "-o", out, "--no-plots", *args)
            self.assertEqual(r.returncode, 2, (args, r.stdout + r.stderr))
            self.assertIn(what, r.stderr, args)
            self.assertTrue(r.stderr.startswith("steerfeel-replay: "), r.stderr)

    def test_a_bad_feel_value_names_the_field(self):
        r = replay(self.log, "-o", os.path.join(self.d, "out"), "--scenario", SCENARIO,
                   "--no-plots", "--set", "feel.set.friction.amplitude_Nm=abc")
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("amplitude_Nm", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
