"""ArduCopter SITL (../shared/sitl/arducopter beside the repository, see its README) for tests:
one process per instance, in a scratch directory of its own, on loopback UDP ports of its own,
started with ArduPilot's copter.parm, the project's config/ardupilot/mavmpc.parm and any extra
parameters, and always stopped (a context manager). Real time (speedup 1)."""
import os
import shutil
import signal
import subprocess
import time

HOME = "-35.363261,149.165230,584,0"


def sitl_binary(source_dir):
    """The SITL binary beside the checkout (CI and developer machines), or None (a user's clone)."""
    path = os.path.abspath(os.path.join(source_dir, "..", "shared", "sitl", "arducopter"))
    return path if os.access(path, os.X_OK) else None


class Sitl:
    """One ArduCopter SITL instance sending MAVLink to udp 127.0.0.1:port (serial0)."""

    def __init__(self, binary, source_dir, work_dir, instance, port, extra_params=None):
        self.binary = os.path.abspath(binary)
        source_dir = os.path.abspath(source_dir)
        work_dir = os.path.abspath(work_dir)
        self.work_dir = work_dir
        self.instance = instance
        self.port = port
        # A fresh folder each time: a SITL killed mid-flight leaves its eeprom and logs behind,
        # and an instance started on them was seen never to send a heartbeat.
        shutil.rmtree(work_dir, ignore_errors=True)
        os.makedirs(work_dir, exist_ok=True)
        defaults = [os.path.join(os.path.dirname(self.binary), "copter.parm"),
                    os.path.join(source_dir, "config", "ardupilot", "mavmpc.parm")]
        if extra_params:
            extra = os.path.join(work_dir, "extra.parm")
            with open(extra, "w") as f:
                for k, v in extra_params.items():
                    f.write(f"{k} {v}\n")
            defaults.append(extra)
        self.cmd = [self.binary, "-w", "--model", "quad", "--speedup", "1", "--home", HOME,
                    "--instance", str(instance), "--defaults", ",".join(defaults),
                    "--serial0", f"udpclient:127.0.0.1:{port}", "--serial1", "none",
                    "--serial2", "none", "--serial5", "none", "--serial6", "none",
                    "--serial7", "none", "--serial8", "none"]
        self.proc = None
        self.log = None

    def start(self):
        self.log = open(os.path.join(self.work_dir, "sitl.log"), "w")
        self.proc = subprocess.Popen(self.cmd, cwd=self.work_dir, stdout=self.log,
                                     stderr=subprocess.STDOUT, start_new_session=True)
        self.started = time.monotonic()
        return self

    def kill(self):
        if self.proc and self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(timeout=10)

    def stop(self):
        if self.proc and self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.kill()
        if self.log:
            self.log.close()
            self.log = None

    def __enter__(self):
        return self if self.proc else self.start()

    def __exit__(self, *exc):
        self.stop()
        return False
