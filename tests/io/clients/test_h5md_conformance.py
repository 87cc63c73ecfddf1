#!/usr/bin/env python3
"""Every kind of run file the suite makes (a hopper, a periodic gas, a funnel
hopper, an interrupted .part) passes the H5MD 1.1 checker (h5md_check.RULES)
and the project's own rules below; the committed layout-2 file fails the
checker where that layout broke H5MD, so the checker can fail."""
import os
import tempfile
import unittest

import h5py

import h5md_check
import runs

HERE = os.path.dirname(os.path.abspath(__file__))
OLD_LAYOUT = os.path.join(HERE, "..", "..", "data", "layout2.h5")

# hopperflow's rules on top of H5MD: the unit of every dimensional quantity,
# image exactly for periodic runs, and the layout version.
UNITS = {
    "particles/hopper/box/edges": "d",
    "particles/hopper/radius": "d",
    "particles/hopper/position/value": "d",
    "particles/hopper/position/time": "t_g",
    "particles/hopper/velocity/value": "d t_g-1",
    "particles/hopper/collisions/time": "t_g",
    "observables/kinetic_energy/value": "m_d d+2 t_g-2",
    "observables/potential_energy/value": "m_d d+2 t_g-2",
    "observables/system_stress/value": "m_d t_g-2",
    "observables/field_vx/value": "d t_g-1",
    "observables/field_vy/value": "d t_g-1",
    "observables/field_sxx/value": "m_d t_g-2",
    "observables/field_sxy/value": "m_d t_g-2",
    "observables/field_syx/value": "m_d t_g-2",
    "observables/field_syy/value": "m_d t_g-2",
}
PROJECT_RULES = {
    "units": "every dimensional quantity carries its unit (UNITS), in the 'hopperflow' unit system",
    "image": "a run with a periodic axis stores particles/hopper/image; one without does not",
    "layout": "parameters/status says format = hopperflow-run, format_version = 3",
    "pairs": "pair counts live outside observables, in /hopperflow/pairs",
}


def project_violations(path):
    out = []
    with h5py.File(path, "r", locking=False) as f:
        if f["h5md/modules/units"].attrs["system"] != b"hopperflow" and \
                f["h5md/modules/units"].attrs["system"] != "hopperflow":
            out.append(("units", "h5md/modules/units", "system"))
        for p, u in UNITS.items():
            got = f[p].attrs.get("unit") if p in f else None
            got = got.decode() if isinstance(got, bytes) else got
            if got != u:
                out.append(("units", p, f"unit {got!r}, expected {u!r}"))
        periodic = any(b in (b"periodic", "periodic") for b in f["particles/hopper/box"].attrs["boundary"])
        if periodic != ("particles/hopper/image" in f):
            out.append(("image", "particles/hopper/image", f"periodic = {periodic}"))
        st = f["parameters/status"].attrs
        if int(st["format_version"]) != 3:
            out.append(("layout", "parameters/status", f"format_version {st['format_version']}"))
        if "hopperflow/pairs/offset" not in f or "observables/pairs" in f:
            out.append(("pairs", "hopperflow/pairs", "missing, or pairs still in observables"))
    return out


class Conformance(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.runs = {k: runs.make_run(cls.tmp.name, k, duration=1.0) for k in ("hopper", "periodic", "funnel", "part")}

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_rules_listed(self):
        print("\nH5MD rules checked:")
        for k, v in {**h5md_check.RULES, **{"project-" + k: v for k, v in PROJECT_RULES.items()}}.items():
            print(f"  [{k}] {v}")

    def test_every_kind_of_run_file_conforms(self):
        for kind, path in self.runs.items():
            with self.subTest(kind=kind):
                self.assertEqual(h5md_check.check(path), [])
                self.assertEqual(project_violations(path), [])

    def test_periodic_images_unwrap_the_trajectory(self):
        # Unwrapped positions (position + L * image) move by less than half a box between stored frames.
        import numpy as np
        with h5py.File(self.runs["periodic"], "r") as f:
            L = f["particles/hopper/box/edges"][()]
            img = f["particles/hopper/image/value"][()]
            pos = f["particles/hopper/position/value"][()].astype(float)
        self.assertGreater(np.abs(img).max(), 0, "no disk crossed an edge: the test shows nothing")
        unwrapped = pos + img * L
        self.assertLess(np.abs(np.diff(unwrapped, axis=0)).max(), L.min() / 2)

    def test_old_layout_is_caught(self):
        bad = {rule for rule, _, _ in h5md_check.check(OLD_LAYOUT)}
        self.assertIn("element", bad)              # /observables/pairs: step, offset, i, j, count
        self.assertIn("observables-groups", bad)   # /observables/fields: not a particle subset

    def test_old_layout_is_still_read(self):
        import json
        info = json.loads(runs.hopper("info", OLD_LAYOUT, "--json").stdout)
        self.assertEqual((info["frames"], info["particles"], info["complete"]), (10, 80, True))
        out = os.path.join(self.tmp.name, "old.gsd")
        self.assertEqual(json.loads(runs.hopper("export", OLD_LAYOUT, "-o", out, "--json").stdout)["frames"], 5)

    def test_author_from_option(self):
        out = os.path.join(self.tmp.name, "authored.h5")
        scene = os.path.join(self.tmp.name, "hopper.toml")
        runs.hopper("run", scene, "-o", out, "--quiet", "--set", "run.duration=0.2",
                    "--author", "Ada Lovelace <ada@example.org>")
        with h5py.File(out, "r") as f:
            a = f["h5md/author"].attrs
            self.assertEqual(a["name"], b"Ada Lovelace")
            self.assertEqual(a["email"], b"ada@example.org")
        self.assertEqual(h5md_check.check(out), [])


if __name__ == "__main__":
    unittest.main(verbosity=2)
