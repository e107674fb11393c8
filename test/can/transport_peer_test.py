#!/usr/bin/env python3
"""The SocketCAN transport against can-utils as an independent peer, on vcan (inside
tools/vcan-vm). candump records what the transport sends; the transport receives what cansend
sends, including an error frame it must count and not return.

usage: transport_peer_test.py PATH/TO/can_transport_peer"""
import subprocess
import sys
import time
import unittest

PEER = None
IFACE = "vpeer0"

FRAMES = [
    "123#DEADBEEF",
    "000#",
    "7FF#0011223344556677",
    "1ABCDEF0#0102030405060708",
    "5A1#R",
    # FD: flags nibble 5 = BRS | FDF; candump on Linux >= 5.14 shows FDF on every FD frame
    "321##5" + "".join("%02X" % (i * 3 % 256) for i in range(64)),
    "042##4AA",
]


def sh(cmd):
    subprocess.run(cmd, shell=True, check=True)


class TransportAgainstCanUtils(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        subprocess.run("ip link del dev %s 2>/dev/null" % IFACE, shell=True)
        sh("ip link add dev %s type vcan && ip link set up %s" % (IFACE, IFACE))

    @classmethod
    def tearDownClass(cls):
        subprocess.run("ip link del dev %s" % IFACE, shell=True)

    def test_candump_records_exactly_what_the_transport_sent(self):
        dump = subprocess.Popen(["candump", "-L", IFACE], stdout=subprocess.PIPE, text=True)
        try:
            time.sleep(0.5)  # candump has no ready signal: give it time to bind
            subprocess.run([PEER, "send", IFACE] + FRAMES, check=True, timeout=30)
            time.sleep(0.3)
        finally:
            dump.terminate()
        out, _ = dump.communicate(timeout=10)
        lines = [l.split() for l in out.splitlines() if l.strip()]
        self.assertEqual([l[2] for l in lines], FRAMES, out)
        for l in lines:
            self.assertEqual(l[1], IFACE)
            self.assertRegex(l[0], r"^\(\d{10}\.\d{6}\)$")

    def test_the_transport_receives_what_cansend_sent_and_counts_error_frames(self):
        peer = subprocess.Popen([PEER, "recv", IFACE, str(len(FRAMES)), "5"],
                                stdout=subprocess.PIPE, text=True)
        try:
            self.assertEqual(peer.stdout.readline().strip(), "ready")
            # cansend: 8 id digits with CAN_ERR_FLAG (0x20000000) = an error frame; 0x40 bus-off
            subprocess.run(["cansend", IFACE, "20000040#0000000000000000"], check=True)
            for f in FRAMES:
                subprocess.run(["cansend", IFACE, f], check=True, timeout=10)
            out, _ = peer.communicate(timeout=30)
        finally:
            if peer.poll() is None:
                peer.kill()
        self.assertEqual(peer.returncode, 0, out)
        got = out.splitlines()
        self.assertEqual(got[:len(FRAMES)], FRAMES)
        self.assertEqual(got[len(FRAMES)],
                         "stats rx_frames=%d error_frames=1 bus_off=1 controller_problems=0"
                         % len(FRAMES))


if __name__ == "__main__":
    PEER = sys.argv.pop(1)
    unittest.main(verbosity=2)
