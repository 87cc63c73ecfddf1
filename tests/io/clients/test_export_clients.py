#!/usr/bin/env python3
"""`hopper export` read back by independent clients:
GSD by python3-gsd (gsd.hoomd), extended XYZ by a strict parser of the format
whose comment line goes through ASE's extxyz key=value parser, and the XDMF
sidecar by the XDMF library's reader (xdmf_probe, libxdmf). Every value is
compared with the run file as h5py reads it."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

import runs

XDMF_PROBE = os.environ.get("XDMF_PROBE")


def export(run, out, *extra):
    r = runs.hopper("export", run, "-o", out, "--json", *extra)
    return json.loads(r.stdout)


class RunData:
    """What the run file holds, read with h5py (not with hopperflow's reader)."""

    def __init__(self, path):
        with h5py.File(path, "r", locking=False) as f:
            p = f["particles/hopper"]
            self.box = p["box/edges"][()]
            self.pos_step = p["position/step"][()]
            self.pos = p["position/value"][()]
            self.vel = p["velocity/value"][()]
            self.coll = p["collisions/value"][()]
            self.times = p["collisions/time"][()]
            self.radius = p["radius"][()]
            self.species = p["species"][()]
            scene = f["parameters/scene"].attrs
            self.tau = float(scene["run.tau"])
            self.diameters = list(scene["particles.diameters"])
            self.fields = {k: f[fp][()] for k, fp in field_paths(f).items()}
            self.nx, self.ny = self.fields["vy"].shape[2], self.fields["vy"].shape[1]
            self.field_box = float(scene["fields.box"])

    def row(self, frame):
        return int(np.searchsorted(self.pos_step, frame))


def field_paths(f):
    """Paths of the box-field value datasets, in either layout."""
    out = {}
    for name in ["count", "vx", "vy", "phi", "sxx", "sxy", "syx", "syy", "ncoll"]:
        for p in (f"observables/fields/{name}/value", f"observables/field_{name}/value", f"fields/{name}/value"):
            if p in f:
                out[name] = p
                break
    return out


class ExportClients(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name
        cls.run_file = runs.make_run(cls.dir, "hopper", duration=2.0)
        cls.data = RunData(cls.run_file)
        cls.W, cls.H = cls.data.box

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_gsd_read_by_gsd_hoomd(self):
        import gsd.hoomd
        out = os.path.join(self.dir, "all.gsd")
        summary = export(self.run_file, out)
        d = self.data
        self.assertEqual(summary["frames"], len(d.pos_step))
        with gsd.hoomd.open(out, "rb") as traj:
            self.assertEqual(len(traj), len(d.pos_step))
            for k, frame in enumerate(traj):
                f = int(d.pos_step[k])
                self.assertEqual(frame.configuration.step, f)
                self.assertEqual(frame.configuration.dimensions, 2)
                np.testing.assert_array_equal(frame.configuration.box, np.float32([self.W, self.H, 1, 0, 0, 0]))
                self.assertEqual(frame.particles.N, len(d.radius))
                self.assertEqual(list(frame.particles.types), [f"d{x:g}" for x in d.diameters])
                np.testing.assert_array_equal(frame.particles.typeid, d.species)
                np.testing.assert_array_equal(frame.particles.diameter, np.float32(2 * d.radius))
                # HOOMD's box is centred on the origin: positions shift by half the box, exact in float32.
                want = np.zeros((len(d.radius), 3), np.float32)
                want[:, 0] = np.float32(d.pos[k][:, 0].astype(np.float64) - self.W / 2)
                want[:, 1] = np.float32(d.pos[k][:, 1].astype(np.float64) - self.H / 2)
                np.testing.assert_array_equal(frame.particles.position, want)
                np.testing.assert_array_equal(frame.particles.velocity[:, :2], d.vel[k])
                np.testing.assert_array_equal(frame.particles.velocity[:, 2], 0)
                self.assertTrue(np.all(np.abs(frame.particles.position[:, 0]) <= self.W / 2 + 1e-4))
                np.testing.assert_array_equal(frame.log["particles/collision_frequency"],
                                              np.float32(d.coll[f] / d.tau))
                self.assertAlmostEqual(float(frame.log["time"][0]), d.times[f], places=12)

    def test_gsd_periodic_images(self):
        import gsd.hoomd
        run = runs.make_run(os.path.join(self.dir, "periodic"), "periodic", duration=2.0)
        out = os.path.join(self.dir, "periodic.gsd")
        export(run, out)
        with h5py.File(run, "r", locking=False) as f:
            box = f["particles/hopper/box/edges"][()]
            image = f["particles/hopper/image/value"][()]
            steps = list(f["particles/hopper/image/step"][()])
        with gsd.hoomd.open(out, "rb") as traj:
            frames = list(traj)
        self.assertEqual([int(fr.configuration.step) for fr in frames], steps)
        self.assertGreater(np.abs(image[-1]).sum(), 0, "no disk crossed a periodic edge: the test shows nothing")
        L = np.float32(box)
        unwrapped = []
        for k, fr in enumerate(frames):
            want = np.zeros((image.shape[1], 3), np.int32)
            want[:, :2] = image[k]
            np.testing.assert_array_equal(fr.particles.image, want)
            self.assertTrue(np.all(np.abs(fr.particles.position[:, :2]) <= L / 2 + 1e-4))
            unwrapped.append(fr.particles.position[:, :2] + fr.particles.image[:, :2] * L)
        # Unwrapped trajectories are continuous: no disk moves half a box between stored frames.
        jumps = np.abs(np.diff(np.array(unwrapped), axis=0))
        self.assertTrue(np.all(jumps < L / 4), f"largest unwrapped step {jumps.max(axis=(0, 1))} of box {L}")
        # Without periodic axes there is no image chunk: HOOMD's default, 0.
        walls = os.path.join(self.dir, "walls.gsd")
        export(self.run_file, walls)
        with gsd.hoomd.open(walls, "rb") as traj:
            self.assertFalse(np.any(traj[-1].particles.image))

    def test_frame_selection(self):
        import gsd.hoomd
        out = os.path.join(self.dir, "sel.gsd")
        summary = export(self.run_file, out, "--t0", "0.5", "--t1", "1.5", "--every", "3")
        d = self.data
        in_range = [int(s) for s in d.pos_step if 0.5 <= d.times[s] <= 1.5]
        want = in_range[::3]
        self.assertGreater(len(want), 2)
        self.assertEqual(summary["run_frames"], want)
        with gsd.hoomd.open(out, "rb") as traj:
            self.assertEqual([int(fr.configuration.step) for fr in traj], want)

    def test_existing_output_is_not_overwritten(self):
        out = os.path.join(self.dir, "keep.xyz")
        with open(out, "w") as f:
            f.write("precious\n")
        r = runs.hopper("export", self.run_file, "-o", out, check=False)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("exists", r.stderr)
        with open(out) as f:
            self.assertEqual(f.read(), "precious\n")
        runs.hopper("export", self.run_file, "-o", out, "--force")
        with open(out) as f:
            self.assertNotEqual(f.read(), "precious\n")

    def test_extxyz_strict_parse(self):
        from ase.io.extxyz import key_val_str_to_dict
        out = os.path.join(self.dir, "all.xyz")
        export(self.run_file, out, "--force")
        d = self.data
        n = len(d.radius)
        names = [f"d{x:g}" for x in d.diameters]
        with open(out) as f:
            lines = f.read().split("\n")
        self.assertEqual(lines[-1], "")  # ends with a newline
        lines = lines[:-1]
        self.assertEqual(len(lines), len(d.pos_step) * (n + 2))
        for k in range(len(d.pos_step)):
            block = lines[k * (n + 2):(k + 1) * (n + 2)]
            self.assertEqual(block[0], str(n))
            info = key_val_str_to_dict(block[1])
            lattice = np.array(info["Lattice"], float).reshape(-1)
            np.testing.assert_allclose(lattice, [self.W, 0, 0, 0, self.H, 0, 0, 0, 1])
            f = int(d.pos_step[k])
            self.assertEqual(int(info["Step"]), f)
            self.assertAlmostEqual(float(info["Time"]), d.times[f], places=12)
            self.assertEqual(info["pbc"].tolist() if hasattr(info["pbc"], "tolist") else info["pbc"],
                             [False, False, False])
            # Properties=name:type:columns triples, the standard column names OVITO and ASE map.
            fields = info["Properties"].split(":")
            self.assertEqual(len(fields) % 3, 0)
            props = [(fields[i], fields[i + 1], int(fields[i + 2])) for i in range(0, len(fields), 3)]
            self.assertEqual(props, [("species", "S", 1), ("pos", "R", 3), ("radius", "R", 1),
                                     ("collision_frequency", "R", 1), ("vel", "R", 3)])
            ncols = sum(c for _, _, c in props)
            for i, line in enumerate(block[2:]):
                cols = line.split()
                self.assertEqual(len(cols), ncols, line)
                self.assertEqual(cols[0], names[d.species[i]])
                x, y, z, r, cf, vx, vy, vz = map(float, cols[1:])
                self.assertEqual(np.float32(x), d.pos[k][i, 0])
                self.assertEqual(np.float32(y), d.pos[k][i, 1])
                self.assertEqual(z, 0.0)
                self.assertEqual(r, d.radius[i])
                self.assertAlmostEqual(cf, d.coll[f][i] / d.tau, places=6)
                self.assertEqual(np.float32(vx), d.vel[k][i, 0])
                self.assertEqual(np.float32(vy), d.vel[k][i, 1])
                self.assertEqual(vz, 0.0)

    @unittest.skipUnless(XDMF_PROBE, "no XDMF reader (libxdmf) was built")
    def test_xdmf_loaded_by_xdmf_library(self):
        # The sidecar lives in another directory: it must name the run file relative to itself.
        out = os.path.join(self.dir, "views", "run.xdmf")
        summary = export(self.run_file, out, "--every", "2")
        with open(out) as f:
            text = f.read()
        self.assertIn("../hopper.h5:", text)
        self.assertLess(os.path.getsize(out), 200_000)  # light data only: nothing copied
        r = subprocess.run([XDMF_PROBE, out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        seen = json.loads(r.stdout)
        cols = {c["name"]: c for c in seen["collections"]}
        self.assertEqual(set(cols), {"disks", "fields"})
        d = self.data
        n = len(d.radius)
        frames = summary["run_frames"]
        disks, fields = cols["disks"]["grids"], cols["fields"]["grids"]
        self.assertEqual(cols["disks"]["type"], "Temporal")
        self.assertEqual(len(disks), len(frames))
        self.assertEqual(len(fields), len(frames))
        for g, f in zip(disks, frames):
            k = d.row(f)
            self.assertEqual(g["topology"], "Polyvertex")
            self.assertEqual(g["points"], n)
            self.assertEqual(g["elements"], n)
            self.assertAlmostEqual(g["time"], d.times[f], places=12)
            np.testing.assert_allclose(np.reshape(g["xy"], (n, 2)), d.pos[k], rtol=1e-7)
            a = g["attributes"]
            np.testing.assert_allclose(np.reshape(a["velocity"]["values"], (n, 2)), d.vel[k], rtol=1e-7)
            np.testing.assert_array_equal(a["collisions"]["values"], d.coll[f])
            np.testing.assert_allclose(a["radius"]["values"], d.radius, rtol=1e-9)
            np.testing.assert_array_equal(a["species"]["values"], d.species)
        for g, f in zip(fields, frames):
            # Edges per axis as the library reports them (x first): nx + 1 and ny + 1; one value per box.
            self.assertEqual([int(v) for v in g["dimensions"]], [d.nx + 1, d.ny + 1])
            self.assertEqual(g["cells"], d.nx * d.ny)
            np.testing.assert_allclose(g["x"], np.minimum(np.arange(d.nx + 1) * d.field_box, self.W))
            np.testing.assert_allclose(g["y"], np.minimum(np.arange(d.ny + 1) * d.field_box, self.H))
            self.assertEqual(set(g["attributes"]), set(d.fields))
            for name, a in g["attributes"].items():
                self.assertEqual(a["center"], "Cell")
                np.testing.assert_allclose(a["values"], d.fields[name][f].reshape(-1), rtol=1e-7, atol=1e-30)

    def test_unknown_format_is_a_usage_error(self):
        r = runs.hopper("export", self.run_file, "-o", os.path.join(self.dir, "x.pdb"), check=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("unknown export format '.pdb'", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
