"""What every steerfeel app must do the same way: --version, --help, and exit code 2 with a
message naming a bad option. Mixed into each app's test case (which sets EXE and SRC):

    class CurveTool(common_cli.CommonCli, unittest.TestCase):
        EXE, SRC, PROGRAM = EXE, SRC, "steerfeel-curve"
"""
import os
import re
import shutil
import subprocess


def project_version(src):
    """project(steerfeel VERSION x.y.z ...) in SRC/CMakeLists.txt, read independently of CMake."""
    with open(os.path.join(src, "CMakeLists.txt")) as f:
        m = re.search(r"project\(\s*steerfeel\s+VERSION\s+([0-9][0-9.]*)", f.read())
    assert m, "no project(steerfeel VERSION ...) in CMakeLists.txt"
    return m.group(1)


def git(src, *args):
    """git's output in SRC, or None without git or outside a git checkout of SRC itself."""
    if shutil.which("git") is None:
        return None
    top = subprocess.run(["git", "-C", src, "rev-parse", "--show-toplevel"],
                         capture_output=True, text=True)
    if top.returncode != 0 or os.path.realpath(top.stdout.strip()) != os.path.realpath(src):
        return None
    r = subprocess.run(["git", "-C", src, *args], capture_output=True, text=True, check=True)
    return r.stdout.strip()


class CommonCli:
    EXE = SRC = PROGRAM = None

    def cli(self, *args):
        return subprocess.run([self.EXE, *args], capture_output=True, text=True)

    def test_version(self):
        r = self.cli("--version")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr, "")
        m = re.fullmatch(re.escape(self.PROGRAM) + r" (\S+) \(commit ([0-9a-f]+|unknown)(, dirty)?\)\n",
                         r.stdout)
        self.assertIsNotNone(m, f"--version printed {r.stdout!r}")
        self.assertEqual(m.group(1), project_version(self.SRC))
        head = git(self.SRC, "rev-parse", "--short", "HEAD")
        if head is None:
            self.assertEqual(m.group(2), "unknown")
            self.assertIsNone(m.group(3))
        else:
            # The build regenerates the commit; a stale build (HEAD moved since) fails here.
            self.assertEqual(m.group(2), head,
                             f"{self.EXE} was built from {m.group(2)} but HEAD is {head}: rebuild")

    def test_version_fails_when_stdout_cannot_be_written(self):
        if not os.path.exists("/dev/full"):
            self.skipTest("no /dev/full")
        with open("/dev/full", "w") as full:
            r = subprocess.run([self.EXE, "--version"], stdout=full, stderr=subprocess.PIPE,
                               text=True)
        self.assertEqual(r.returncode, 1)
        self.assertIn("cannot write", r.stderr)

    def test_help(self):
        r = self.cli("--help")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("--version", r.stdout)
        self.assertIn("Exit status", r.stdout)

    def test_bad_option_exits_2_naming_it(self):
        r = self.cli(*self.VALID_ARGS, "--no-such-option")
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("--no-such-option", r.stderr)
        self.assertTrue(r.stderr.startswith(self.PROGRAM + ": "), r.stderr)
        self.assertEqual(r.stdout, "")

    def test_bad_value_exits_2(self):
        r = self.cli(*self.VALID_ARGS, self.VALUE_OPTION)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(self.VALUE_OPTION, r.stderr)
