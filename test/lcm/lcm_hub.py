"""LCM's TCP hub for the tests that cross processes: `java -cp lcm.jar lcm.lcm.TCPService PORT`
on a free port of 127.0.0.1; clients use tcpq://127.0.0.1:PORT (never UDP multicast).

    with LcmHub(lcm_jar) as hub:
        url = hub.url
"""
import os
import socket
import subprocess
import time


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LcmHub:
    def __init__(self, lcm_jar, java="java", start_timeout_s=30.0, nodelay_so=None):
        """nodelay_so: the LD_PRELOAD shim giving the hub TCP_NODELAY (tools/lcm-hub says why);
        default $STEERFEEL_TCP_NODELAY_SO; None or "" runs the hub as Debian ships it."""
        if not lcm_jar or not os.path.exists(lcm_jar):
            raise RuntimeError(f"lcm.jar not found ({lcm_jar!r}): install liblcm-java")
        self.lcm_jar, self.java, self.start_timeout_s = lcm_jar, java, start_timeout_s
        self.proc = None
        self.port = None
        if nodelay_so is None:
            nodelay_so = os.environ.get("STEERFEEL_TCP_NODELAY_SO", "")
        self.env = dict(os.environ)
        if nodelay_so:
            if not os.path.exists(nodelay_so):
                raise RuntimeError(f"{nodelay_so}: the TCP_NODELAY shim is missing (build it)")
            self.env["LD_PRELOAD"] = nodelay_so

    @property
    def url(self):
        return f"tcpq://127.0.0.1:{self.port}"

    def start(self):
        # A port taken between free_port() and the hub's bind makes the hub exit: try again.
        for _ in range(5):
            self.port = free_port()
            self.proc = subprocess.Popen(
                [self.java, "-cp", self.lcm_jar, "lcm.lcm.TCPService", str(self.port)],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=self.env)
            deadline = time.monotonic() + self.start_timeout_s
            while time.monotonic() < deadline:
                if self.proc.poll() is not None:
                    break
                try:
                    with socket.create_connection(("127.0.0.1", self.port), timeout=0.5):
                        return self
                except OSError:
                    time.sleep(0.05)
            self.stop()
        raise RuntimeError("LCM TCP hub did not start")

    def stop(self):
        if self.proc is not None:
            if self.proc.poll() is None:
                self.proc.terminate()
                try:
                    self.proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait()
            self.proc = None

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
