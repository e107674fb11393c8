"""steerfeel-sim end to end: exit codes, outputs, --set, the report with plots, and errors.

Run by ctest: python sim_cli_test.py PATH/TO/steerfeel-sim SOURCE_DIR
"""
import datetime
import json
import os
import shlex
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common_cli  # noqa: E402

EXE = sys.argv[1] if len(sys.argv) > 1 else "steerfeel-sim"
SRC = sys.argv[2] if len(sys.argv) > 2 else "."

SCENARIO = """name: {name}
duration_s: 2
vehicle: {{speed_kmh: 30}}
driver:
  - {{type: ramp, target_angle_rad: 1.0, rate_rads: 1.0}}
expect:
  - {{metric: "max(wheel_angle_rad)", {op}: 0.5}}
"""


def load_json(path):
    with open(path) as f:
        return json.load(f)


def read_text(path):
    with open(path) as f:
        return f.read()


def run(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


class SimTool(common_cli.CommonCli, unittest.TestCase):
    EXE, SRC, PROGRAM = EXE, SRC, "steerfeel-sim"
    VALUE_OPTION = "--jobs"  # given last, without its value

    @property
    def VALID_ARGS(self):
        ok = self.write("ok.yaml", SCENARIO.format(name="ok", op="above"))
        return (ok, "-o", os.path.join(self.d, "out"), "--no-plots")

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.d = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, text):
        p = os.path.join(self.d, name)
        with open(p, "w") as f:
            f.write(text)
        return p

    def test_pass_fail_and_outputs(self):
        ok = self.write("ok.yaml", SCENARIO.format(name="ok", op="above"))
        bad = self.write("bad.yaml", SCENARIO.format(name="bad", op="below"))
        out = os.path.join(self.d, "out")
        r = run(ok, "-o", out, "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1 passed, 0 failed", r.stdout)
        s = load_json(os.path.join(out, "ok", "summary.json"))
        self.assertTrue(s["passed"])
        self.assertEqual(s["steps"], 2000)
        self.assertGreater(s["real_time_factor"], 0)
        self.assertEqual(s["expectations"][0]["op"], ">")
        r = run(ok, bad, "-o", out, "--no-plots", "--jobs", "2")
        self.assertEqual(r.returncode, 1)
        self.assertIn("1 passed, 1 failed", r.stdout)
        self.assertRegex(r.stdout, r"bad\s+FAIL")

    def test_provenance(self):
        ok = self.write("ok.yaml", SCENARIO.format(name="ok", op="above"))
        out = os.path.join(self.d, "out dir")  # a space: must be quoted in command_line
        override = "driver=[{type: ramp, target_angle_rad: 1.0, rate_rads: 1.0}]"
        before = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
        r = run(ok, "-o", out, "--no-plots", "--set", override, "-j", "1")
        after = datetime.datetime.now(datetime.timezone.utc)
        self.assertEqual(r.returncode, 0, r.stderr)
        p = load_json(os.path.join(out, "ok", "summary.json"))["provenance"]
        self.assertEqual(set(p), {"command_line", "version", "commit", "dirty", "date", "host"})
        # The command line as a shell would split it back: exactly the arguments given.
        self.assertEqual(shlex.split(p["command_line"]),
                         [EXE, ok, "-o", out, "--no-plots", "--set", override, "-j", "1"])
        self.assertTrue(p["date"].endswith("Z"), p["date"])
        date = datetime.datetime.strptime(p["date"], "%Y-%m-%dT%H:%M:%SZ").replace(
            tzinfo=datetime.timezone.utc)
        self.assertLessEqual(before, date)
        self.assertLessEqual(date, after)
        self.assertEqual(p["host"], socket.gethostname())
        self.assertEqual(p["version"], common_cli.project_version(SRC))
        head = common_cli.git(SRC, "rev-parse", "--short", "HEAD")
        if head is None:
            self.assertIsNone(p["commit"])
            self.assertIsNone(p["dirty"])
        else:
            self.assertEqual(p["commit"], head)
            self.assertIsInstance(p["dirty"], bool)
        # The same facts as --version.
        version = run("--version").stdout
        self.assertIn(f" {p['version']} (commit {p['commit'] or 'unknown'}", version)
        self.assertEqual(p["dirty"] is True, ", dirty)" in version)

    def test_realtime_pacing(self):
        # 0.5 s simulated at a 5 ms controller period in real time cannot finish in less than
        # 0.5 s of wall time; as fast as possible it takes a few milliseconds.
        sc = self.write("rt.yaml", "name: rt\nduration_s: 0.5\ncontroller_period_s: 0.005\n"
                                   "vehicle: {speed_kmh: 30}\n"
                                   "driver: [{type: hold, angle_rad: 0.2, duration_s: 1}]\n")
        out = os.path.join(self.d, "out")
        t0 = time.monotonic()
        r = run(sc, "-o", out, "--no-plots", "--realtime")
        wall = time.monotonic() - t0
        self.assertIn(r.returncode, (0, 1), r.stderr)
        self.assertGreaterEqual(wall, 0.5)
        s = load_json(os.path.join(out, "rt", "summary.json"))
        self.assertEqual(s["pacer"]["ticks"], 100)  # 0.5 s / 5 ms controller ticks
        for k in ("overruns", "period_error_p50_us", "period_error_p99_us", "period_error_max_us"):
            self.assertIn(k, s["pacer"])
        self.assertLessEqual(s["pacer"]["period_error_p50_us"], s["pacer"]["period_error_max_us"] + 1)
        self.assertEqual(s["link"]["controller_period_s"], 0.005)
        # An overrun is a fault: a run with one cannot pass.
        if s["pacer"]["overruns"] > 0:
            self.assertFalse(s["passed"])
            self.assertGreater(s["health"]["pacer_overrun"], 0)
        else:
            self.assertTrue(s["passed"], s)
        r = run(sc, "-o", out, "--no-plots")
        self.assertNotIn("pacer", load_json(os.path.join(out, "rt", "summary.json")))

    def test_set_overrides_the_scenario(self):
        ok = self.write("ok.yaml", SCENARIO.format(name="ok", op="above"))
        out = os.path.join(self.d, "out")
        # With a ramp target of 0.2 rad the expectation max > 0.5 fails.
        r = run(ok, "-o", out, "--no-plots", "--set", "driver=[{type: ramp, target_angle_rad: 0.2}]")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        r = run(ok, "-o", out, "--no-plots", "--set", "vehicle.speed_kmh=60")
        self.assertEqual(r.returncode, 0)
        s = load_json(os.path.join(out, "ok", "summary.json"))
        self.assertGreater(s["metrics"]["final(wheel_angle_rad)"], 0.5)

    def test_report_with_plots(self):
        ok = self.write("ok.yaml", SCENARIO.format(name="ok", op="above"))
        out = os.path.join(self.d, "out")
        r = run(ok, "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        for f in ("index.html", "ok/torque_vs_angle.png", "ok/time_series.png", "ok/run.csv"):
            self.assertTrue(os.path.exists(os.path.join(out, f)), f)
        html = read_text(os.path.join(out, "index.html"))
        self.assertIn("ok", html)
        self.assertIn("PASS", html)

    def test_bad_scenario_names_file_line_and_field(self):
        p = self.write("broken.yaml", "duration_s: 2\nvehicle:\n  sped_kmh: 30\n")
        r = run(p, "-o", os.path.join(self.d, "out"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("broken.yaml:3", r.stderr)
        self.assertIn("vehicle.sped_kmh", r.stderr)
        self.assertIn("unknown key", r.stderr)

    def test_usage_errors(self):
        self.assertEqual(run("-o", self.d).returncode, 2)
        self.assertEqual(run(os.path.join(self.d, "nope.yaml"), "-o", self.d).returncode, 2)
        f = self.write("afile", "")
        ok = self.write("ok.yaml", SCENARIO.format(name="ok", op="above"))
        r = run(ok, "-o", f)
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot create the output folder", r.stderr)
        for jobs in ("0", "257", "two"):
            r = run(ok, "-o", self.d, "--jobs", jobs)
            self.assertEqual(r.returncode, 2, jobs)
            self.assertIn("--jobs", r.stderr)


    def test_filesystem_errors_are_messages_with_exit_2(self):
        # A symlink loop given directly, and one inside a folder of scenarios.
        loop = os.path.join(self.d, "loop.yaml")
        os.symlink(loop, loop)
        r = run(loop, "-o", os.path.join(self.d, "out"), "--no-plots")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("loop.yaml", r.stderr)
        self.assertNotIn("terminate", r.stderr)
        folder = os.path.join(self.d, "suite")
        os.mkdir(folder)
        with open(os.path.join(folder, "ok.yaml"), "w") as f:
            f.write(SCENARIO.format(name="ok", op="above"))
        inner = os.path.join(folder, "bad.yaml")
        os.symlink(inner, inner)
        r = run(folder, "-o", os.path.join(self.d, "out"), "--no-plots")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("bad.yaml", r.stderr)
        self.assertNotIn("terminate", r.stderr)
        # A folder given as a scenario's params file, and a device.
        p = self.write("dev.yaml", "duration_s: 1\nvehicle: {params: /dev/zero}\n")
        r = run(p, "-o", os.path.join(self.d, "out"), "--no-plots")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("/dev/zero: is not a regular file", r.stderr)

    def test_unreadable_folder_is_a_message_with_exit_2(self):
        # Root reads any folder: run as nobody then (setpriv), or skip.
        prefix = []
        if os.geteuid() == 0:
            setpriv = shutil.which("setpriv")
            if not setpriv:
                self.skipTest("root reads any folder and there is no setpriv")
            prefix = [setpriv, "--reuid=65534", "--regid=65534", "--clear-groups"]
            os.chmod(self.d, 0o755)
        folder = os.path.join(self.d, "locked")
        os.mkdir(folder)
        os.chmod(folder, 0)
        try:
            r = subprocess.run([*prefix, EXE, folder, "-o", os.path.join(self.d, "out"),
                                "--no-plots"], capture_output=True, text=True)
        finally:
            os.chmod(folder, 0o700)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("locked", r.stderr)
        self.assertNotIn("terminate", r.stderr)

    def test_bad_metric_is_a_load_error_with_exit_2(self):
        p = self.write("metric.yaml", SCENARIO.format(name="m", op="above").replace(
            "max(wheel_angle_rad)", "max(wheel_angle_rad) junk"))
        r = run(p, "-o", os.path.join(self.d, "out"), "--no-plots")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("metric.yaml:7", r.stderr)
        self.assertIn("expect[0].metric", r.stderr)
        self.assertIn("max(wheel_angle_rad) junk", r.stderr)

if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
