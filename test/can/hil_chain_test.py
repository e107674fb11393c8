#!/usr/bin/env python3
"""The complete HIL chain without hardware, on vcan (inside tools/vcan-vm):

    steerfeel-plant-node --vehicle-only   (the vehicle; writes the run and checks expectations)
    steerfeel-feel-node                   (the generator)
    steerfeel-can-gateway                 (LCM <-> CAN, safety stage)
    steerfeel-can-actuators               (the rig's FFb and rack actuators on the bus)

LCM over udpm on the VM's loopback; every process with --time-scale S (the emulated CPU cannot
hold the rig's 1 ms cadence: every period, timeout and ramp is stretched S times, the physics is
the same). The run must end PASS: the scenario's own expectations, checked by the plant node on
what came back over the bus, and no fault bit. Each process must exit 0; the gateway must have
dropped no frame it sent or received for a CRC or counter error.

usage: hil_chain_test.py FEEL PLANT GATEWAY ACTUATORS SCENARIO OUT TIME_SCALE"""
import json
import os
import signal
import subprocess
import sys
import time
import unittest

FEEL = PLANT = GATEWAY = ACTUATORS = SCENARIO = OUT = None
SCALE = 1.0
IFACE = "vhil0"
URL = "udpm://239.255.76.67:7667?ttl=0"


def sh(cmd, check=True):
    return subprocess.run(cmd, shell=True, check=check)


class HilChainOnVcan(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        sh("ip link del dev %s 2>/dev/null" % IFACE, check=False)
        sh("ip link add dev %s type vcan && ip link set up %s" % (IFACE, IFACE))
        sh("ip link set lo multicast on")
        sh("ip route add 224.0.0.0/4 dev lo 2>/dev/null", check=False)
        os.makedirs(OUT, exist_ok=True)
        cls.name = os.path.splitext(os.path.basename(SCENARIO))[0]
        scale = ["--time-scale", str(SCALE)]
        logs = {}

        def start(tag, args):
            f = open(os.path.join(OUT, tag + ".stderr"), "w")
            logs[tag] = f
            return subprocess.Popen(args, stderr=f, stdout=subprocess.DEVNULL)

        t0 = time.time()
        # The vehicle first: it waits for the rig's first state, then its clock starts.
        plant = start("plant", [PLANT, SCENARIO, "-o", OUT, "--lcm-url", URL, "--vehicle-only",
                                "--no-plots"] + scale)
        feel = start("feel", [FEEL, "--lcm-url", URL, "--scenario", SCENARIO] + scale)
        gw = start("gateway", [GATEWAY, "--iface", IFACE, "--lcm-url", URL, "--candump-log",
                               os.path.join(OUT, "hil_candump.log"), "--stats-json",
                               os.path.join(OUT, "gateway_stats.json")] + scale)
        time.sleep(1.0)
        act = start("actuators", [ACTUATORS, "--iface", IFACE, "--scenario", SCENARIO] + scale)
        procs = {"plant": plant, "feel": feel, "gateway": gw, "actuators": act}
        cls.rc = {}
        try:
            cls.rc["plant"] = plant.wait(timeout=120 + 40 * SCALE * 3)
            cls.rc["actuators"] = act.wait(timeout=60 * SCALE)
            for tag in ("gateway", "feel"):
                procs[tag].send_signal(signal.SIGTERM)
                cls.rc[tag] = procs[tag].wait(timeout=30)
        finally:
            for p in procs.values():
                if p.poll() is None:
                    p.kill()
            for f in logs.values():
                f.close()
        cls.wall_s = time.time() - t0
        cls.stderr = {}
        for tag in procs:
            with open(os.path.join(OUT, tag + ".stderr")) as f:
                cls.stderr[tag] = f.read()

    @classmethod
    def tearDownClass(cls):
        sh("ip link del dev %s" % IFACE, check=False)

    def summary(self):
        with open(os.path.join(OUT, self.name, "summary.json")) as f:
            return json.load(f)

    def test_every_process_exits_zero(self):
        for tag, rc in self.rc.items():
            self.assertEqual(rc, 0, "%s exited %s:\n%s" % (tag, rc, self.stderr[tag][-3000:]))

    def test_the_run_passes_its_expectations_with_no_fault(self):
        s = self.summary()
        print("\nHIL chain %s at %gx: %s in %.0f s wall; summary %s" % (
            self.name, SCALE, "PASS" if s["passed"] else "FAIL", self.wall_s,
            json.dumps({k: s[k] for k in ("fault", "expectations", "health", "pacer")
                        if k in s})[:4000]))
        self.assertTrue(s["checked"], s)
        self.assertFalse(s["interrupted"], s)
        self.assertTrue(s["passed"], json.dumps(s, indent=1)[:6000])
        self.assertEqual(s.get("fault", ""), "", s)  # summary.json has "fault" only when one latched

    def test_no_frame_was_dropped_for_crc_or_counter(self):
        with open(os.path.join(OUT, "gateway_stats.json")) as f:
            st = json.load(f)
        for stream in ("ffb", "rack"):
            self.assertEqual(st["safety"][stream]["crc_errors"], 0, st)
            self.assertEqual(st["safety"][stream]["counter_errors"], 0, st)
        self.assertEqual(st["gateway"]["foreign"], 0, st)
        self.assertEqual(st["bus"]["rx_dropped"], 0, st)  # the kernel lost nothing for us
        self.assertGreater(st["gateway"]["sensor_frames"], 1000, st)


if __name__ == "__main__":
    FEEL, PLANT, GATEWAY, ACTUATORS, SCENARIO, OUT = sys.argv[1:7]
    SCALE = float(sys.argv[7])
    del sys.argv[1:8]
    unittest.main(verbosity=2)
