"""Run files for the client tests, made by the built `hopper` (path in $HOPPER):
a small hopper, a periodic gas, a funnel hopper and an interrupted run (.part)."""
import os
import signal
import subprocess
import time

HOPPER = os.environ.get("HOPPER", "hopper")

# A small hopper (72 disks in 8 x 16) whose disks reach the outlet within the first time unit.
TINY = """version = 1
name = "small"
[hopper]
opening = 3
{hopper_extra}
[box]
width = 8
height = 16
[particles]
n = 72
[run]
duration = {duration}
tau = 0.05
seed = 5
[output]
trajectory_every = 2
[analysis]
discard = 1
region_y = [3, 12]
wall_margin = 1
"""

GAS = """version = 1
name = "gas"
[particles]
n = 60
[box]
width = 12
height = 12
periodic_x = true
periodic_y = true
[hopper]
base = "closed"
[init]
kind = "random"
[run]
duration = {duration}
tau = 0.05
seed = 3
[output]
trajectory_every = 2
"""


def hopper(*args, check=True):
    r = subprocess.run([HOPPER, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise RuntimeError(f"hopper {' '.join(map(str, args))} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r


def flushed_frames(part):
    import h5py
    try:
        with h5py.File(part, "r", locking=False) as f:
            return int(f["parameters/status"].attrs["frames"])
    except (OSError, KeyError):
        return 0


def make_run(workdir, kind, duration=2.0):
    """Returns the path of a run file of `kind` (hopper, periodic, funnel, part) in workdir."""
    os.makedirs(workdir, exist_ok=True)
    text = {"hopper": TINY.format(hopper_extra="", duration=duration),
            "periodic": GAS.format(duration=duration),
            "funnel": TINY.format(hopper_extra="funnel_angle = 20", duration=duration),
            "part": TINY.format(hopper_extra="", duration=100000.0)}[kind]
    scene = os.path.join(workdir, f"{kind}.toml")
    with open(scene, "w") as f:
        f.write(text)
    out = os.path.join(workdir, f"{kind}.h5")
    if kind != "part":
        hopper("run", scene, "-o", out, "--quiet")
        return out
    # Interrupted: SIGINT once the first flush (50 frames) is on disk.
    proc = subprocess.Popen([HOPPER, "run", scene, "-o", out, "--quiet"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    part = out + ".part"
    deadline = time.time() + 120
    while time.time() < deadline and flushed_frames(part) < 50:
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    if proc.returncode != 130 or not os.path.exists(part):
        raise RuntimeError(f"interrupted run: exit {proc.returncode}, {part} exists: {os.path.exists(part)}\n{err}")
    return part
