#!/usr/bin/env python3
"""`hopper`'s command-line conventions (docs/cli.md): for a table of command
lines, the exit status (0 ok, 1 runtime error, 2 usage error, 70 internal
error through HOPPER_INTERNAL_ERROR) and that every
error line on stderr starts "hopper <command>: error:"; results go to stdout
(--json output parses), progress and errors to stderr. (130 on SIGINT is
checked where the suite interrupts a run: tests/io/clients/runs.py.)"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "io", "clients"))
import runs  # noqa: E402

HOPPER = runs.HOPPER


def hopper(*args, env=None):
    return subprocess.run([HOPPER, *map(str, args)], capture_output=True, text=True,
                          env=None if env is None else {**os.environ, **env})


class Conventions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.dir = cls.tmp.name
        cls.run_file = runs.make_run(d, "hopper", duration=0.5)
        cls.scene = os.path.join(d, "hopper.toml")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def table(self):
        d, run, scene = self.dir, self.run_file, self.scene
        missing = os.path.join(d, "missing.h5")
        return [
            # (command line, exit status, first stderr line starts with)
            ([], 2, "hopper: error: no command given"),
            (["bogus"], 2, "hopper: error: unknown command 'bogus'"),
            (["--bogus"], 2, "hopper: error:"),
            (["run"], 2, "hopper run: error:"),
            (["run", scene], 2, "hopper run: error:"),
            (["run", scene, "-o"], 2, "hopper run: error:"),
            (["run", scene, "-o", os.path.join(d, "a.h5"), "--frobnicate"], 2, "hopper run: error:"),
            (["run", scene, "-o", os.path.join(d, "a.h5"), "--author", "<x@y.z>"], 2, "hopper run: error:"),
            (["run", os.path.join(d, "nope.toml"), "-o", os.path.join(d, "a.h5")], 1, "hopper run: error:"),
            (["run", scene, "-o", os.path.join(d, "a.h5"), "--set", "hopper.openng=3"], 1, "hopper run: error:"),
            (["info"], 2, "hopper info: error:"),
            (["info", missing], 1, f"hopper info: error: {missing}: no such file"),
            (["info", scene], 1, "hopper info: error:"),
            (["analyze", missing], 2, "hopper analyze: error:"),
            (["analyze", missing, "-o", os.path.join(d, "t")], 1, "hopper analyze: error:"),
            (["figures", missing, "-o", os.path.join(d, "f")], 1, "hopper figures: error:"),
            (["render", missing, "-o", os.path.join(d, "m.mp4")], 1, "hopper render: error:"),
            (["export", missing, "-o", os.path.join(d, "x.gsd")], 1, "hopper export: error:"),
            (["export", run, "-o", os.path.join(d, "x.pdb")], 2, "hopper export: error:"),
            (["export", run, "-o", os.path.join(d, "x.gsd"), "--every", "0"], 2, "hopper export: error:"),
            (["export", run, "-o", os.path.join(d, "x.gsd"), "--t0", "9", "--t1", "1"], 1, "hopper export: error:"),
            (["bench", "--no-such-option"], 2, "hopper bench: error:"),
        ]

    def test_bad_command_lines(self):
        for args, code, prefix in self.table():
            with self.subTest(args=args):
                r = hopper(*args)
                self.assertEqual(r.returncode, code, f"{args}: {r.stderr}")
                err = r.stderr.splitlines()
                self.assertTrue(err and err[0].startswith(prefix), f"{args}: stderr {r.stderr!r}")
                self.assertEqual(r.stdout, "", f"{args}: errors go to stderr, stdout {r.stdout!r}")

    def test_internal_error_is_70(self):
        # HOPPER_INTERNAL_ERROR makes a command line that parses fail as a bug would (docs/cli.md).
        bug = {"HOPPER_INTERNAL_ERROR": "1"}
        out, gsd = os.path.join(self.dir, "never.h5"), os.path.join(self.dir, "never.gsd")
        for args, code, prefix in [
            (["info", self.run_file], 70, "hopper info: error: internal error: HOPPER_INTERNAL_ERROR=1"),
            (["run", self.scene, "-o", out], 70, "hopper run: error: internal error:"),
            (["export", self.run_file, "-o", gsd], 70, "hopper export: error: internal error:"),
            (["run", self.scene], 2, "hopper run: error:"),  # a usage error stays a usage error
        ]:
            with self.subTest(args=args):
                r = hopper(*args, env=bug)
                self.assertEqual(r.returncode, code, r.stderr)
                self.assertTrue(r.stderr.startswith(prefix), r.stderr)
                self.assertEqual(r.stdout, "")
        for f in (out, out + ".part", gsd):
            self.assertFalse(os.path.exists(f), f"{f}: the command must not have run")
        self.assertEqual(hopper("--version", env=bug).returncode, 0)
        self.assertEqual(hopper("info", self.run_file, env={"HOPPER_INTERNAL_ERROR": ""}).returncode, 0)

    def test_help_and_version_are_results(self):
        for args in (["--help"], ["--version"], ["run", "--help"], ["export", "--help"]):
            with self.subTest(args=args):
                r = hopper(*args)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertNotEqual(r.stdout, "")
        self.assertIn("Exit status", hopper("--help").stdout)

    def test_json_summaries_on_stdout(self):
        d = self.dir
        cases = {
            "info": ["info", self.run_file, "--json"],
            "export": ["export", self.run_file, "-o", os.path.join(d, "j.gsd"), "--json"],
            "run": ["run", self.scene, "-o", os.path.join(d, "j.h5"), "--set", "run.duration=0.3", "--json"],
        }
        for name, args in cases.items():
            with self.subTest(command=name):
                r = hopper(*args)
                self.assertEqual(r.returncode, 0, r.stderr)
                j = json.loads(r.stdout)  # nothing but the JSON on stdout
                self.assertIsInstance(j, dict)
        self.assertEqual(json.loads(hopper("info", os.path.join(d, "j.h5"), "--json").stdout)["frames"], 6)

    def json_of(self, *args, code=0):
        r = hopper(*args)
        self.assertEqual(r.returncode, code, f"{args}: {r.stderr}")
        return json.loads(r.stdout)  # nothing but the JSON on stdout, although children print summaries

    def test_reproduce_analyze_figures_json(self):
        sweep = os.path.join(self.dir, "sweep")
        spec = ["--scene", self.scene, "--openings", "3", "--seeds", "1,2", "--duration", "2", "-q", "-o", sweep]
        plan = self.json_of("reproduce", *spec, "--plan", "--print-commands", "--json")
        self.assertEqual(plan["plan"], os.path.join(sweep, "plan.json"))
        self.assertEqual([(r["index"], r["seed"], r["state"]) for r in plan["runs"]], [(0, 1, "missing"), (1, 2, "missing")])
        self.assertTrue(plan["runs"][0]["command"].split()[1:3] == ["run", self.scene], plan["runs"][0]["command"])
        task = self.json_of("reproduce", "--task", "1", "-q", "-o", sweep, "--json")
        self.assertEqual(task["task"], 1)
        self.assertEqual([r["state"] for r in task["runs"]], ["missing", "complete"])
        self.assertEqual(task["finished"], 1)
        full = self.json_of("reproduce", *spec, "--json")
        self.assertEqual([r["state"] for r in full["runs"]], ["complete", "complete"])
        self.assertEqual(full["finished"], 2)
        self.assertEqual((full["analyze_status"], full["figures_status"]), (0, 0))
        for key in ("report", "plan"):
            self.assertTrue(os.path.isfile(full[key]), key)
        self.assertTrue(os.path.isfile(os.path.join(full["tables"], "summary.json")))
        self.assertTrue(os.path.isdir(full["figures"]))
        self.assertRegex(full["runs"][0]["commit"], "^([0-9a-f]{40}|unknown)$")
        merged = self.json_of("reproduce", "--merge", "-o", sweep, "--json")
        self.assertEqual(merged["runs"], full["runs"])
        # A merge with nothing finished: the error on stderr, the summary still on stdout.
        empty = os.path.join(self.dir, "empty")
        self.json_of("reproduce", *spec[:-1], empty, "--plan", "--json")
        failed = self.json_of("reproduce", "--merge", "-o", empty, "--json", code=1)
        self.assertEqual((failed["finished"], failed["analyze_status"]), (0, -1))

        run = full["runs"][0]["output"]
        analyzed = self.json_of("analyze", run, "-o", os.path.join(self.dir, "tables"), "--json", "-q")
        self.assertEqual((analyzed["files"], analyzed["failed"]), ([run], {}))
        self.assertIsInstance(analyzed["summary"], dict)
        figures = self.json_of("figures", run, "-o", os.path.join(self.dir, "figures"), "--json", "-q")
        self.assertGreater(len(figures["figures"]), 0)
        for fig in figures["figures"]:
            self.assertTrue(os.path.isfile(fig["file"]), fig)


if __name__ == "__main__":
    unittest.main(verbosity=2)
