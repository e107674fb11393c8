"""steerfeel-curve end to end: its CSV against the thesis's equations evaluated here
independently (eqs. 4.1-4.4, 3.12, 4.7, 4.9), and its errors.

Run by ctest: python curve_cli_test.py PATH/TO/steerfeel-curve SOURCE_DIR
"""
import csv
import io
import math
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common_cli  # noqa: E402

EXE = sys.argv[1] if len(sys.argv) > 1 else "steerfeel-curve"
SRC = sys.argv[2] if len(sys.argv) > 2 else "."


def y2_Nm(v_kmh):
    return (-0.0633 * v_kmh**2 + 44.1664 * v_kmh + 400.0816) / 1000.0


def k2_Nm(v_kmh):
    return (0.0680 * v_kmh**2 + 18.1468 * v_kmh) / 1000.0


def base(x, v_kmh):
    y2, k2, x2 = y2_Nm(v_kmh), k2_Nm(v_kmh), 0.5
    a1 = -(y2 - k2 * x2) / x2**2
    b1 = (2 * y2 - k2 * x2) / x2
    m2 = y2 - k2 * x2
    u = abs(x)
    y = a1 * u * u + b1 * u if u <= x2 else k2 * u + m2
    return math.copysign(y, x) if x != 0 else 0.0


def static_profile(x, v_kmh):
    """base + understeer + end-stop with the thesis's parameters, rate 0."""
    v = v_kmh / 3.6
    xss = 15.0 * 1.0 * 9.81 * 2.872 / v**2
    xse = 1.5 * xss

    def moving(p):
        u = abs(p)
        if u <= xss:
            return base(p, v_kmh)
        s = math.copysign(1.0, p)
        yss = s * base(s * xss, v_kmh)
        if u >= xse:
            return 0.0
        return s * yss * (1 - ((u - xss) / (xse - xss)) ** 2)

    u = abs(x)
    if u <= 9.0:
        return moving(x)
    s = math.copysign(1.0, x)
    ye = s * moving(s * 9.0)
    ym = max(8.0, ye)
    if u >= 9.5:
        return s * ym
    return s * (ye + (ym - ye) * ((u - 9.0) / 0.5) ** 2)


def run(*args, check=True, cwd=None):
    r = subprocess.run([EXE, *args], capture_output=True, text=True, cwd=cwd)
    if check and r.returncode != 0:
        raise AssertionError(f"exit {r.returncode}: {r.stderr}")
    return r


class CurveTool(common_cli.CommonCli, unittest.TestCase):
    EXE, SRC, PROGRAM = EXE, SRC, "steerfeel-curve"
    VALID_ARGS = ("--speeds-kmh", "30", "--angles-rad", "0:1:1")
    VALUE_OPTION = "--rate-rads"  # given last, without its value

    def rows(self, *args):
        out = run(*args).stdout
        return list(csv.DictReader(io.StringIO(out)))

    def test_header_and_feature_columns(self):
        out = run("--speeds-kmh", "30", "--angles-rad", "0:1:0.5").stdout
        header = out.splitlines()[0].split(",")
        self.assertEqual(header[:4], ["speed_kmh", "angle_rad", "rate_rads", "torque_Nm"])
        self.assertIn("base_torque_Nm", header)
        self.assertIn("speed_blend_Nm", header)
        self.assertEqual(len(header), 4 + 18)

    def test_base_understeer_endstop_match_the_equations(self):
        rows = self.rows("--features", "base_torque,understeer,end_stop",
                         "--speeds-kmh", "3.6,30,45,60,80,100", "--angles-rad", "-10:10:0.05")
        self.assertEqual(len(rows), 6 * 401)
        for r in rows:
            v, x = float(r["speed_kmh"]), float(r["angle_rad"])
            self.assertAlmostEqual(float(r["torque_Nm"]), static_profile(x, v), places=6,
                                   msg=f"{v} km/h, {x} rad")

    def test_default_features_with_rate_add_friction_and_damping(self):
        rows = self.rows("--speeds-kmh", "80", "--angles-rad", "0:0:1", "--rate-rads", "0.2")
        r = rows[0]
        self.assertAlmostEqual(float(r["friction_Nm"]), math.tanh(5 * 0.2), places=6)
        self.assertAlmostEqual(float(r["on_centre_damping_Nm"]), 0.5 * 0.2, places=9)
        self.assertAlmostEqual(float(r["torque_Nm"]), math.tanh(1.0) + 0.1, places=6)

    def test_params_file_is_used(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "p.yaml")
            with open(p, "w") as f:
                f.write("features: [end_stop]\nend_stop:\n  y_max_Nm: 5.0\n")
            rows = self.rows("--params", p, "--speeds-kmh", "30", "--angles-rad", "10:10:1")
            self.assertAlmostEqual(float(rows[0]["torque_Nm"]), 5.0, places=9)

    def test_plot_writes_a_png(self):
        with tempfile.TemporaryDirectory() as d:
            png = os.path.join(d, "map.png")
            run("--speeds-kmh", "10,30,60", "--angles-rad", "-10:10:0.1", "--plot", png)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_plot_path_reaches_no_shell(self):
        # Issue 10: the plot is drawn without a shell, so $(...) in the path runs nothing.
        with tempfile.TemporaryDirectory() as d:
            png = os.path.join(d, 'map$(touch PWNED)`touch PWNED2`".png')
            run("--speeds-kmh", "30", "--angles-rad", "-1:1:0.1", "--plot", png, cwd=d)
            self.assertEqual(sorted(os.listdir(d)), [os.path.basename(png)])

    def test_errors(self):
        r = run("--speeds-kmh", "30", "--angles-rad", "1:0:0.1", check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("STOP must be >= START", r.stderr)
        r = run("--speeds-kmh", "30", "--angles-rad", "0:1:0.1", "--features", "nope", check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn("unknown feature 'nope'", r.stderr)
        r = run("--params", "/nonexistent.yaml", "--speeds-kmh", "30", "--angles-rad", "0:1:1",
                check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn("/nonexistent.yaml: cannot open", r.stderr)
        r = run("--speeds-kmh", "thirty", "--angles-rad", "0:1:1", check=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("'thirty' is not a finite number", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
