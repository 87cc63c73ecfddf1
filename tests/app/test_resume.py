#!/usr/bin/env python3
"""Checkpoint and resume, read with h5py: runs stopped by SIGTERM, by SIGKILL
at random moments and by SIGKILL in the middle of a checkpoint write, then
continued with `hopper run --resume` (or a repeated `--continue` command),
give a file equal in every dataset, bit for bit, to the uninterrupted run's;
a damaged, truncated or foreign checkpoint is refused with a clear message
and the .part is left as it was."""
import hashlib
import os
import random
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "io", "clients"))
import runs  # noqa: E402

HOPPER = runs.HOPPER

# A flowing hopper (exits, reflections, re-insertions) with checkpoints every
# 10 frames; trajectories every 3 and pairs every 2 frames, so that neither
# falls on the checkpoints' cadence.
HOPPER_SCENE = """version = 1
name = "resume"
[particles]
n = 72
[box]
width = 8
height = 16
[hopper]
opening = 4
[run]
duration = {duration}
tau = 0.05
seed = 5
checkpoint_every = 0.5
[output]
trajectory_every = 3
pairs_every = 2
"""

# Periodic in x (the writer counts images), sideways gravity, a closed floor.
PERIODIC_SCENE = """version = 1
name = "resume-periodic"
gravity = [0.3, -1.0]
[particles]
n = 60
[box]
width = 8
height = 12
periodic_x = true
[hopper]
base = "closed"
[run]
duration = {duration}
tau = 0.05
seed = 3
checkpoint_every = 0.25
[output]
trajectory_every = 2
"""


def hopper(*args, env=None):
    return subprocess.run([HOPPER, *map(str, args)], capture_output=True, text=True, env=env)


def datasets(path):
    """{name: (dtype, shape, bytes)} of every dataset in the file."""
    out = {}
    with h5py.File(path, "r", locking=False) as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                data = obj[()]
                out[name] = (str(obj.dtype), obj.shape, data.tobytes() if hasattr(data, "tobytes") else bytes(data))
        f.visititems(visit)
        status = dict(f["parameters/status"].attrs)
    return out, status


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def write_bytes(path, data):
    with open(path, "wb") as f:
        f.write(data)


def fnv1a(data):
    h = 0xcbf29ce484222325
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


class Resume(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name
        cls.scenes = {}
        # Long enough (about 1 s on a free core) that a signal sent up to 0.3 s after the first
        # checkpoint finds the run still going; shorter runs often ended first on an idle machine.
        for name, text, duration in (("hopper", HOPPER_SCENE, 15.0), ("periodic", PERIODIC_SCENE, 8.0)):
            scene = os.path.join(cls.dir, f"{name}.toml")
            with open(scene, "w") as f:
                f.write(text.format(duration=duration))
            ref = os.path.join(cls.dir, f"{name}-ref.h5")
            r = hopper("run", scene, "-o", ref, "--quiet")
            assert r.returncode == 0, r.stderr
            cls.scenes[name] = (scene, ref)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def out(self, name):
        d = os.path.join(self.dir, self.id().split(".")[-1])
        os.makedirs(d, exist_ok=True)
        return os.path.join(d, name)

    def expect_same_as_reference(self, kind, path):
        ref_sets, ref_status = datasets(self.scenes[kind][1])
        sets, status = datasets(path)
        self.assertEqual(sorted(sets), sorted(ref_sets))
        for name in ref_sets:
            self.assertEqual(sets[name][:2], ref_sets[name][:2], name)
            self.assertTrue(sets[name][2] == ref_sets[name][2], f"dataset {name} differs from the uninterrupted run's")
        for key in ("complete", "frames", "sim_time", "events", "collisions", "stop_reason"):
            self.assertEqual(status[key], ref_status[key], key)
        self.assertFalse(os.path.exists(path + ".part"))
        self.assertFalse(os.path.exists(path + ".part.ckpt"), "a complete run keeps no checkpoint")

    def start(self, kind, out, env=None):
        scene = self.scenes[kind][0]
        return subprocess.Popen([HOPPER, "run", scene, "-o", out, "--quiet"], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=env)

    def wait_for_checkpoint(self, proc, ckpt, after=0.0):
        """Waits until `ckpt` exists (and `after` seconds more); False if the run ended first."""
        while not os.path.exists(ckpt):
            if proc.poll() is not None:
                return False
            time.sleep(0.002)
        time.sleep(after)
        return proc.poll() is None

    def resume_to_end(self, part, env=None):
        r = hopper("run", "--resume", part, "--quiet", env=env)
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_sigterm_then_resume_is_the_uninterrupted_file(self):
        resumed = 0
        for kind in ("hopper", "periodic"):
            for delay in (0.0, 0.05, 0.2):
                with self.subTest(kind=kind, delay=delay):
                    out = self.out(f"{kind}-{delay}.h5")
                    p = self.start(kind, out)
                    running = self.wait_for_checkpoint(p, out + ".part.ckpt", delay)
                    if running:
                        p.send_signal(signal.SIGTERM)
                    _, err = p.communicate()
                    if not running:
                        continue  # finished before the signal: nothing to resume
                    self.assertEqual(p.returncode, 130, err)
                    self.assertIn("--resume", err)
                    self.resume_to_end(out + ".part")
                    self.expect_same_as_reference(kind, out)
                    resumed += 1
        self.assertGreaterEqual(resumed, 4, "the runs ended before the signals")

    def test_sigkill_at_random_moments_then_resume(self):
        rng = random.Random(19)
        resumed = 0
        for kind in ("hopper", "periodic"):
            for k in range(3):
                with self.subTest(kind=kind, attempt=k):
                    out = self.out(f"{kind}-kill{k}.h5")
                    p = self.start(kind, out)
                    if self.wait_for_checkpoint(p, out + ".part.ckpt", rng.uniform(0.0, 0.3)):
                        p.kill()
                    p.communicate()
                    if p.returncode == 0:
                        continue
                    self.assertEqual(p.returncode, -signal.SIGKILL)
                    self.resume_to_end(out + ".part")
                    self.expect_same_as_reference(kind, out)
                    resumed += 1
        self.assertGreaterEqual(resumed, 4, "the runs ended before the kills")

    def test_sigkill_during_a_checkpoint_write_keeps_the_previous_checkpoint(self):
        for kind in ("hopper", "periodic"):
            with self.subTest(kind=kind):
                out = self.out(f"{kind}-mid.h5")
                part = out + ".part"
                # Killed inside its 3rd checkpoint write: a half-written .tmp, the 2nd checkpoint whole.
                env = dict(os.environ, HOPPERFLOW_TEST_KILL_IN_CHECKPOINT="3")
                p = self.start(kind, out, env)
                p.communicate()
                self.assertEqual(p.returncode, -signal.SIGKILL)
                self.assertTrue(os.path.exists(part + ".ckpt.tmp"))
                # The continued run is killed in its own 2nd checkpoint write, then continued again.
                env["HOPPERFLOW_TEST_KILL_IN_CHECKPOINT"] = "2"
                r = hopper("run", "--resume", part, "--quiet", env=env)
                self.assertEqual(r.returncode, -signal.SIGKILL, r.stderr)
                self.resume_to_end(part)
                self.expect_same_as_reference(kind, out)

    def test_continue_makes_a_command_safe_to_repeat(self):
        scene = self.scenes["hopper"][0]
        out = self.out("again.h5")
        env = dict(os.environ, HOPPERFLOW_TEST_KILL_IN_CHECKPOINT="4")
        r = hopper("run", scene, "-o", out, "--continue", "--quiet", env=env)
        self.assertEqual(r.returncode, -signal.SIGKILL)
        # Without --continue an interrupted .part is refused, untouched.
        before = sha(out + ".part")
        r = hopper("run", scene, "-o", out)
        self.assertEqual(r.returncode, 1)
        self.assertTrue(r.stderr.startswith("hopper run: error:"), r.stderr)
        self.assertEqual(sha(out + ".part"), before)
        r = hopper("run", scene, "-o", out, "--continue")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("resuming", r.stderr)
        self.expect_same_as_reference("hopper", out)
        r = hopper("run", scene, "-o", out, "--continue")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("is complete: nothing to do", r.stderr)
        # Another scene's .part is not continued (with --force it is run again from the start).
        other = self.out("other.h5")
        r = hopper("run", scene, "-o", other, "--set", "run.seed=6", "--quiet", env=env)
        self.assertEqual(r.returncode, -signal.SIGKILL)
        r = hopper("run", scene, "-o", other, "--continue")
        self.assertEqual(r.returncode, 1)
        self.assertIn("another scene", r.stderr)
        r = hopper("run", scene, "-o", other, "--continue", "--force", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.expect_same_as_reference("hopper", other)

    def interrupted(self, name, seed=None):
        """A run of the hopper scene killed in its 3rd checkpoint write: (part, ckpt)."""
        out = self.out(name)
        env = dict(os.environ, HOPPERFLOW_TEST_KILL_IN_CHECKPOINT="3")
        args = ["run", self.scenes["hopper"][0], "-o", out, "--quiet"]
        if seed is not None:
            args += ["--set", f"run.seed={seed}"]
        r = hopper(*args, env=env)
        self.assertEqual(r.returncode, -signal.SIGKILL)
        return out + ".part", out + ".part.ckpt"

    def expect_refused(self, part, ckpt, words):
        before = (sha(part), sha(ckpt))
        r = hopper("run", "--resume", part)
        self.assertEqual(r.returncode, 1, r.stderr)
        first = r.stderr.splitlines()[0]
        self.assertTrue(first.startswith("hopper run: error: "), r.stderr)
        self.assertIn(os.path.basename(ckpt), first)
        for w in words:
            self.assertIn(w, first)
        self.assertEqual((sha(part), sha(ckpt)), before, "a refused resume changed the files")

    def test_damaged_truncated_and_foreign_checkpoints_are_refused(self):
        part, ckpt = self.interrupted("bad.h5")
        good = read_bytes(ckpt)
        # One flipped bit in the middle.
        damaged = bytearray(good)
        damaged[len(good) // 2] ^= 0x10
        write_bytes(ckpt, damaged)
        self.expect_refused(part, ckpt, ["damaged"])
        write_bytes(ckpt, good[: len(good) - 100])
        self.expect_refused(part, ckpt, ["truncated"])
        write_bytes(ckpt, b"not a checkpoint at all")
        self.expect_refused(part, ckpt, ["not a hopperflow checkpoint"])
        # Written by another version of the program (a valid file otherwise).
        head, payload = good[:20], good[20:-8]
        (n,) = struct.unpack_from("<Q", payload, 0)
        other = b"0.0.1+gdeadbeef"
        payload = struct.pack("<Q", len(other)) + other + payload[8 + n:]
        write_bytes(ckpt, head[:12] + struct.pack("<Q", len(payload)) + payload + struct.pack("<Q", fnv1a(payload)))
        self.expect_refused(part, ckpt, ["0.0.1+gdeadbeef", "another build"])
        # Another run's checkpoint (another seed) next to this .part.
        _, foreign = self.interrupted("foreign.h5", seed=9)
        shutil.copy(foreign, ckpt)
        self.expect_refused(part, ckpt, ["another run"])
        # The real one still continues to the uninterrupted file.
        write_bytes(ckpt, good)
        self.resume_to_end(part)
        self.expect_same_as_reference("hopper", part[: -len(".part")])

    def test_resume_refuses_what_it_cannot_continue(self):
        part, ckpt = self.interrupted("refuse.h5")
        r = hopper("run", "--resume", part[: -len(".part")])
        self.assertEqual(r.returncode, 1)
        self.assertIn("OUT.h5.part", r.stderr)
        r = hopper("run", "--resume", part, "--set", "run.seed=2")
        self.assertEqual(r.returncode, 2)  # a usage error
        self.assertIn("--resume: takes no scene", r.stderr)
        # A complete run is not resumed.
        self.resume_to_end(part)
        r = hopper("run", "--resume", part)
        self.assertEqual(r.returncode, 1)
        self.assertIn("no such file", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
