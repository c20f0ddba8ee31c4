"""The Python binding against the command line: the same runs give the same numbers.

Each test runs a command with --json / --csv and the binding's function with the same
options, and compares: JSON dicts for equality (both come from the library's JSON writer,
numbers in their shortest round-trip form, so equal means bit-equal), CSV columns against
the binding's arrays formatted with the CSV's digits (the CSV's only rounding), or written
with 17 digits and compared exactly.
Environment: LIFTVIB_CLI (the liftvib binary), LIFTVIB_SOURCE_DIR, LIFTVIB_SCRATCH.
"""
import csv
import json
import os
import subprocess
import threading
import unittest
import warnings

import numpy as np

import liftvib

CLI = os.environ["LIFTVIB_CLI"]
SRC = os.environ["LIFTVIB_SOURCE_DIR"]
SCRATCH = os.environ["LIFTVIB_SCRATCH"]
EX = os.path.join(SRC, "examples")


def run(*args, expect=0):
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    if p.returncode != expect:
        raise AssertionError("liftvib %s: exit %d, stderr %s" % (" ".join(args), p.returncode,
                                                                p.stderr))
    return p


def cli_json(*args):
    return json.loads(run(*args).stdout)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [list(c) for c in zip(*rows[1:])]


def scratch(name):
    return os.path.join(SCRATCH, name)


class Common(unittest.TestCase):
    def assert_columns_text(self, path, cols, digits):
        """CSV at `path` against the arrays, formatted as the CSV formats them."""
        names, text = read_csv(path)
        self.assertEqual(names, list(cols))
        for name, field in zip(names, text):
            mine = ["%.*g" % (digits, v) for v in cols[name]]
            self.assertEqual(mine, field, name)


class Modes(Common):
    def test_default_car_rope(self):
        self.assertEqual(liftvib.modes(liftvib.default(), car_rope=6.6, full=True),
                         cli_json("modes", "--car-rope", "6.6", "--json"))
        got = liftvib.modes(liftvib.default(), car_rope=6.6)
        self.assertEqual(round(got[1]["frequency_hz"], 4), 9.2499)  # docs/interfaces.md

    def test_2to1_lpm_counterweight_rope(self):
        f = os.path.join(EX, "lab-2to1.yaml")
        inst = liftvib.load(f)
        self.assertEqual(
            liftvib.modes(inst, counterweight_rope=3.0, model="lpm", lpm_masses=3, count=8,
                          full=True),
            cli_json("modes", f, "--counterweight-rope", "3", "--model", "lpm",
                     "--lpm-masses", "3", "--count", "8", "--json"))

    def test_fmax(self):
        self.assertEqual(
            liftvib.modes(liftvib.default(), car_rope=2.5, model="fe", count=None, fmax=300,
                          full=True),
            cli_json("modes", "--car-rope", "2.5", "--model", "fe", "--fmax", "300", "--json"))


class Sweep(Common):
    def test_columns(self):
        out = scratch("sweep.csv")
        run("sweep", "--points", "7", "--model", "dpm,fe", "--lpm-masses", "4", "--count",
            "4", "--csv", out)
        cols = liftvib.sweep(liftvib.default(), points=7, models=("dpm", "fe"), lpm_masses=4,
                             count=4)
        self.assert_columns_text(out, cols, 12)  # sweep writes 12 digits


class Simulate(Common):
    @classmethod
    def setUpClass(cls):
        cls.csv, cls.json = scratch("sim.csv"), scratch("sim.json")
        run("simulate", "--digits", "17", "--csv", cls.csv, "--json", cls.json)
        cls.cols, cls.summary = liftvib.simulate(liftvib.default())

    def test_summary(self):
        with open(self.json) as f:
            self.assertEqual(self.summary, json.load(f))
        self.assertIsNotNone(self.summary["ride"])

    def test_columns_exact(self):
        names, text = read_csv(self.csv)
        self.assertEqual(names, list(self.cols))
        for name, field in zip(names, text):
            self.assertTrue(np.array_equal(np.array(field, dtype=float), self.cols[name]), name)
            self.assertEqual(self.cols[name].dtype, np.float64)

    def test_options_and_duration(self):
        out, js = scratch("sim_dpm.csv"), scratch("sim_dpm.json")
        run("simulate", "--model", "dpm", "--modes", "3", "--duration", "2", "--rate", "1000",
            "--csv", out, "--json", js)
        cols, summary = liftvib.simulate(liftvib.default(), model="dpm", modes=3, duration=2,
                                         rate=1000)
        with open(js) as f:
            self.assertEqual(summary, json.load(f))
        self.assertIsNone(summary["ride"])  # cut short: the JSON says why
        self.assert_columns_text(out, cols, 10)


class Analysis(Common):
    """psd, spectrogram and ride on the simulated CSV: from the file and from the arrays."""

    @classmethod
    def setUpClass(cls):
        cls.sim = scratch("ana.csv")
        run("simulate", "--digits", "17", "--csv", cls.sim)
        cls.cols = liftvib.read(cls.sim)

    def test_read(self):
        names, text = read_csv(self.sim)
        self.assertEqual(list(self.cols), names)
        self.assertTrue(np.array_equal(self.cols["a_car"], np.array(text[names.index("a_car")], float)))

    def test_psd(self):
        out = scratch("psd.csv")
        run("psd", self.sim, "--column", "a_car", "--fmax", "100", "--csv", out)
        for src in (self.sim, self.cols):
            cols, info = liftvib.psd(src, "a_car", fmax=100)
            self.assert_columns_text(out, cols, 10)
            self.assertEqual(info["bins"], len(cols["f"]))
        out = scratch("psd_burg.csv")
        run("psd", self.sim, "--column", "a_cw", "--method", "burg", "--order", "40",
            "--nfft", "2048", "--csv", out)
        cols, info = liftvib.psd(self.cols, "a_cw", method="burg", order=40, nfft=2048)
        self.assert_columns_text(out, cols, 10)
        self.assertEqual(info["method"], "burg")

    def test_psd_fs(self):
        out = scratch("psd_fs.csv")
        run("psd", self.sim, "--column", "torque", "--fs", "1000", "--segment", "1024",
            "--window", "blackman", "--csv", out)
        cols, _ = liftvib.psd({"torque": self.cols["torque"]}, "torque", fs=1000, segment=1024,
                              window="blackman")
        self.assert_columns_text(out, cols, 10)

    def test_spectrogram(self):
        out = scratch("spec.csv")
        run("spectrogram", self.sim, "--column", "a_car", "--fmax", "64", "--block", "128",
            "--order", "60", "--csv", out)
        cols, info = liftvib.spectrogram(self.sim, "a_car", fmax=64, block=128, order=60)
        self.assert_columns_text(out, cols, 10)
        self.assertEqual(len(cols["t"]), info["n_times"] * info["n_frequencies"])
        grid = cols["psd"].reshape(info["n_times"], info["n_frequencies"])
        self.assertTrue(np.array_equal(grid[:, 0], cols["psd"][::info["n_frequencies"]]))

    def test_ride(self):
        js = cli_json("ride", self.sim, "--json")
        cols, summary = liftvib.ride(self.sim)
        self.assertEqual(summary, js)
        _, from_arrays = liftvib.ride(self.cols)
        self.assertEqual(from_arrays["vibration_max_pk_pk"], js["vibration_max_pk_pk"])
        self.assertEqual(set(cols), {"t", "weighted", "acc_lp", "jerk", "speed"})
        # the speed the ride evaluation integrates peaks at its speed_max
        self.assertAlmostEqual(float(np.max(np.abs(cols["speed"]))), js["speed_max"], places=12)

    def test_ride_options(self):
        js = cli_json("ride", self.sim, "--json", "--no-offset", "--constant-fraction", "0.9",
                      "--hysteresis", "0.01")
        _, summary = liftvib.ride(self.sim, remove_offset=False, constant_fraction=0.9,
                                  hysteresis=0.01)
        self.assertEqual(summary, js)


class Resonance(Common):
    def test_json_and_columns(self):
        f = os.path.join(EX, "passenger-1to1.yaml")
        js = cli_json("resonance", f, "--json", "--closest", "2", "--points", "150")
        cols, summary = liftvib.resonance(liftvib.load(f), closest=2, points=150)
        self.assertEqual(summary, js)
        res = js["resonances"]
        self.assertEqual(list(cols["time"]), [r["time"] for r in res])
        self.assertEqual(list(cols["natural_hz"]), [r["natural_hz"] for r in res])


LAB = {  # examples/lab-1to1.yaml as a dict
    "name": "Laboratory rig, 1:1 roping", "roping": "1:1", "gravity": 9.81,
    "rope": {"linear_density": 0.095, "axial_stiffness": 1.0e6, "length": 8.6},
    "car": {"mass": 70.5}, "counterweight": {"mass": 33.0},
    "sheave": {"radius": 0.065, "inertia": 0.3385},
    "damping": {"modal_ratio": 0.036, "car_guides": 148, "counterweight_guides": 148,
                "sheave": 3.0},
    "motor": {"pole_pairs": 6, "slots": 72, "resistance": 0.33, "inductance_d": 8.5e-3,
              "inductance_q": 11.7e-3, "torque_constant": 10.44, "flux_linkage_rms": 0.83,
              "dc_link_voltage": 540},
    "control": {"speed_bandwidth": 5.0, "current_bandwidth": 500.0, "sample_rate": 0},
    "ripple": [{"order": 1, "reference": "mechanical", "amplitude": 2.0},
               {"order": 1, "reference": "electrical", "amplitude": 0.3},
               {"order": 2, "reference": "electrical", "amplitude": 3.5},
               {"order": 6, "reference": "electrical", "amplitude": 0.3},
               {"order": 12, "reference": "electrical", "amplitude": 0.5}],
    "travel": {"from_car_rope": 6.6, "to_car_rope": 2.1, "speed": 0.4, "acceleration": 0.5,
               "jerk": 1.0, "dwell": 0.5},
}


class Load(Common):
    def test_dict_equals_file(self):
        a = liftvib.load(LAB)
        b = liftvib.load(os.path.join(EX, "lab-1to1.yaml"))
        self.assertEqual(a.yaml(), b.yaml())
        self.assertEqual(a.yaml(), liftvib.default().yaml())
        self.assertEqual(liftvib.modes(a, car_rope=4.0, full=True),
                         liftvib.modes(b, car_rope=4.0, full=True))

    def test_numpy_scalars(self):
        d = json.loads(json.dumps(LAB))
        d["car"]["mass"] = np.float64(70.5)
        d["motor"]["pole_pairs"] = np.int64(6)
        self.assertEqual(liftvib.load(d).yaml(), liftvib.default().yaml())

    def test_pathlike(self):
        import pathlib
        inst = liftvib.load(pathlib.Path(EX) / "mrl-2to1.yaml")
        self.assertEqual(liftvib.modes(inst, car_rope=10.0, full=True)["roping"], "2:1")


class Errors(Common):
    def bad_file(self, text):
        path = scratch("bad.yaml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_file_line_key(self):
        with open(os.path.join(EX, "lab-1to1.yaml")) as f:
            lines = f.read().splitlines()
        n = next(i for i, s in enumerate(lines) if s.startswith("  mass: 70.5"))
        lines[n] = "  mass: -70.5"
        path = self.bad_file("\n".join(lines) + "\n")
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.load(path)
        e = cm.exception
        self.assertEqual((e.file, e.line, e.key, e.status), (path, n + 1, "car.mass", "input"))
        cli = run("check", path, expect=2)
        self.assertIn(e.message, cli.stderr)  # the CLI prints the same message
        self.assertEqual(str(e), e.message)

    def test_dict_error(self):
        bad = json.loads(json.dumps(LAB))
        bad["rope"]["length"] = "long"
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.load(bad)
        self.assertEqual((cm.exception.file, cm.exception.key), ("<dict>", "rope.length"))

    def test_missing_file(self):
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.load(scratch("no-such.yaml"))
        self.assertEqual(cm.exception.status, "input")
        self.assertIn("no-such.yaml", cm.exception.message)

    def test_options(self):
        inst = liftvib.default()
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.modes(inst)  # neither rope
        self.assertEqual(cm.exception.status, "input")
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.modes(inst, car_rope=3, model="bem")
        self.assertEqual(cm.exception.key, "model")
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.modes(inst, car_rope=30)  # beyond the rope
        self.assertIn("car", cm.exception.message)
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.simulate(inst, modes=3)  # modes goes with model dpm
        self.assertEqual(cm.exception.key, "modes")
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.sweep(inst, models=("dpm", "dpm"))
        self.assertEqual(cm.exception.key, "models")
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.psd({"t": np.arange(100.0), "x": np.zeros(100)}, "y")
        self.assertIn("no column 'y'", cm.exception.message)
        with self.assertRaises(liftvib.Error) as cm:  # constant: a zero PSD
            liftvib.psd({"t": np.arange(100.0), "x": np.ones(100)}, "x")
        self.assertIn("constant", cm.exception.message)
        with self.assertRaises(liftvib.Error):
            liftvib.psd({"t": np.arange(10.0), "x": np.ones(9)}, "x")
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.psd({"t": np.arange(10.0), "x": ["a"] * 10}, "x")
        self.assertEqual(cm.exception.key, "columns")
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.modes("lab.yaml", car_rope=3)  # a path, not an installation
        self.assertEqual(cm.exception.key, "inst")
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.load({"car": {"mass": float("nan")}})
        self.assertEqual(cm.exception.file, "<dict>")
        t = np.arange(100.0)
        t[50] += 0.5
        with self.assertRaises(liftvib.Error) as cm:
            liftvib.spectrogram({"t": t, "x": np.sin(t)}, "x")
        self.assertIn("not uniformly sampled", cm.exception.message)


class Threads(Common):
    def test_concurrent_modes(self):
        """Calls from several threads give the results of one thread (ctypes releases the
        GIL: the library runs them at the same time)."""
        inst = liftvib.default()
        ropes = [1.0 + 0.5 * k for k in range(8)]
        want = [liftvib.modes(inst, car_rope=c, model="fe", lpm_masses=60) for c in ropes]
        got = [None] * len(ropes)

        def work(k):
            got[k] = liftvib.modes(inst, car_rope=ropes[k], model="fe", lpm_masses=60)
        th = [threading.Thread(target=work, args=(k,)) for k in range(len(ropes))]
        for t in th:
            t.start()
        for t in th:
            t.join()
        self.assertEqual(got, want)

    def test_concurrent_spectra(self):
        """FFT planning from several threads at once (the library serialises FFTW's planner)."""
        rng = np.random.default_rng(7)
        data = {"t": np.arange(20000) / 1000.0, "x": rng.standard_normal(20000)}
        jobs = [lambda k=k: liftvib.psd(data, "x", segment=256 + 64 * k, method="welch")
                for k in range(6)]
        jobs += [lambda k=k: liftvib.spectrogram(data, "x", block=100 + 20 * k, order=40,
                                                 nfft=512 + 128 * k) for k in range(6)]
        want = [j() for j in jobs]
        got = [None] * len(jobs)

        def work(k):
            for _ in range(3):
                got[k] = jobs[k]()
        th = [threading.Thread(target=work, args=(k,)) for k in range(len(jobs))]
        for t in th:
            t.start()
        for t in th:
            t.join()
        for (wc, ws), (gc, gs) in zip(want, got):
            self.assertEqual(ws, gs)
            for name in wc:
                self.assertTrue(np.array_equal(wc[name], gc[name]), name)


if __name__ == "__main__":
    warnings.simplefilter("default")
    unittest.main()
