"""python/millsim_io.py on the outputs of a real (short) millsim run.

Usage: python3 tests/python/test_millsim_io.py [--millsim PATH] [unittest options]
The millsim binary is --millsim PATH, else $MILLSIM_BINARY, else build/millsim. Exits 77 (ctest's
SKIP_RETURN_CODE) when numpy cannot be imported by this interpreter.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "python"))
sys.dont_write_bytecode = True

try:
    import numpy as np
except ImportError:
    print(f"SKIP: numpy cannot be imported by {sys.executable} (Debian: apt-get install python3-numpy)")
    sys.exit(77)

import millsim_io as mio  # noqa: E402

MILLSIM = os.environ.get("MILLSIM_BINARY", str(REPO / "build" / "millsim"))

# A short run of the lab mill (~290 balls, Bullet) with every observer that writes a file: 0.2 s of
# settling and 1 s of rotation, 0.7 s of it in the statistics window (~50 flights), a frame every
# 0.05 s. About 5 s of wall time.
SETTLE_S, STARTUP_S, DURATION_S = 0.2, 0.3, 1.0
FRAMES_EVERY_S, TIMESERIES_EVERY_S = 0.05, 0.01
SETS = [
    f"run.settle_s={SETTLE_S}", f"run.startup_s={STARTUP_S}", "run.spinup_s=0.1", f"run.duration_s={DURATION_S}",
    f"outputs.frames_every_s={FRAMES_EVERY_S}", f"outputs.timeseries_every_s={TIMESERIES_EVERY_S}", "outputs.vtk=true",
    "outputs.tracker=true", "outputs.profile=true", "outputs.shell_impacts=true", "outputs.shell_sensor=true",
]


def run_millsim(args: list[str], what: str) -> None:
    p = subprocess.run([MILLSIM, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    if p.returncode != 0:
        raise RuntimeError(f"{what}: millsim {' '.join(args)} exited {p.returncode}:\n{p.stdout[-3000:]}")


def scene_number(toml_text: str, section: str, key: str) -> float:
    """A number of the resolved scene (tomllib where there is one, else the line `key = value` of its section)."""
    try:
        import tomllib
        node = tomllib.loads(toml_text)
        for part in section.split("."):
            node = node[part]
        return float(node[key])
    except ImportError:
        block = re.search(r"^\[" + re.escape(section) + r"\]\s*$(.*?)(?=^\[|\Z)", toml_text, re.M | re.S)
        m = re.search(r"^\s*" + re.escape(key) + r"\s*=\s*([-+0-9.eE]+)", block.group(1) if block else "", re.M)
        if not m:
            raise KeyError(f"{section}.{key} not in the resolved scene")
        return float(m.group(1))


# Columns without a unit: counts, indices, codes, flags (1/0), fractions and text (docs/outputs.md); every
# other column name ends in its unit.
UNITLESS_COLUMNS = {"particle", "contacts", "impacts", "impacts_rot", "charge_impacts", "solid_fraction", "first_contact",
                    "lands_below_axis", "in_window", "cos_alpha", "cos_alpha_rounding"}
UNIT_SUFFIXES = ("_s", "_m", "_deg", "_J", "_N", "_Nm", "_Ns", "_W", "_kg", "_rel", "_pct", "_N2", "_W_per_deg_m", "_N_per_deg_m")


def raw_rows(path: Path) -> tuple[list[str], list[str]]:
    """The comment lines and the other non-empty lines of a CSV, as plain text."""
    lines = path.read_text().splitlines()
    return [x for x in lines if x.startswith("#")], [x for x in lines if x.strip() and not x.startswith("#")]


class MillsimRunOutputs(unittest.TestCase):
    tmp: Path
    run_dir: Path
    out: mio.Run

    @classmethod
    def setUpClass(cls) -> None:
        if not os.access(MILLSIM, os.X_OK):
            raise RuntimeError(f"{MILLSIM}: no millsim executable; pass --millsim PATH or set MILLSIM_BINARY")
        cls.tmp = Path(tempfile.mkdtemp(prefix="millsim_pyio_"))
        cls.run_dir = cls.tmp / "run"
        args = ["run", str(REPO / "scenes/lab/lab_mill.toml"), "--out", str(cls.run_dir), "--quiet"]
        for s in SETS:
            args += ["--set", s]
        run_millsim(args, "the test run")
        scene = str(REPO / "scenes/lab/lab_mill.toml")
        run_millsim(["theory", scene, "--fill", "0,5,10", "--out", str(cls.tmp / "theory")], "the theory table")
        cls.out = mio.load_run(cls.run_dir)

    @classmethod
    def tearDownClass(cls) -> None:
        shutil.rmtree(cls.tmp, ignore_errors=True)

    # --- summary.json and manifest.json ---

    def test_summary_is_json_load(self) -> None:
        raw = json.loads((self.run_dir / "summary.json").read_text())
        s = self.out.summary
        self.assertEqual(dict(s), raw)
        self.assertEqual(s.format, 2)
        self.assertEqual(s["summary_format"], 2)
        self.assertEqual(set(s.measurements), set(raw["measurements"]))
        for name, meta in raw["measurements"].items():
            m = s.measurements[name]
            self.assertEqual(m.unit, meta["unit"], name)
            self.assertTrue(math.isnan(m.se) if "se" not in meta else m.se == meta["se"], name)
            self.assertEqual(m.samples, meta.get("samples", 0), name)
            v = raw[name]
            if isinstance(v, list):
                np.testing.assert_array_equal(m.value, [math.nan if x is None else x for x in v])
            elif v is None:
                self.assertTrue(math.isnan(m.value), name)
            else:
                self.assertEqual(m.value, v, name)
        self.assertEqual(s.unit("power_W_per_m"), "W/m")
        self.assertEqual(s.value("particles"), raw["particles"])
        table = s.table()
        self.assertEqual(len({len(c) for c in table.values()}), 1)
        self.assertFalse(raw["failed"], raw.get("failure"))

    def test_summary_format_1(self) -> None:
        # The same run as a format-1 summary: no units, the errors derived from the fields beside the values.
        raw = json.loads((self.run_dir / "summary.json").read_text())
        old = {k: v for k, v in raw.items() if k not in ("summary_format", "measurements")}
        old.update({"power_W_per_m_stderr": 12.5, "power_blocks": 3, "theta_B_iqr_deg": 20.0, "flights": 9,
                    "flights_landing": 4, "theta_B_median_deg": 300.0})
        path = self.tmp / "summary_v1.json"
        path.write_text(json.dumps(old))
        s = mio.read_summary(path)
        self.assertEqual(s.format, 1)
        self.assertEqual(dict(s), old)
        self.assertIsNone(s.unit("power_W_per_m"))
        self.assertEqual(s.se("power_W_per_m"), 12.5)
        self.assertEqual(s.samples("power_W_per_m"), 3)
        # A median's standard error: 1.2533 sigma / sqrt(n), sigma = IQR / 1.349.
        median_se = 1.2533141373155 * (20.0 / 1.3489795003921) / math.sqrt(4)
        self.assertAlmostEqual(s.se("theta_B_median_deg"), median_se, places=12)
        self.assertEqual(s.samples("theta_B_median_deg"), 4)
        self.assertNotIn("scene", s.measurements)  # text entries are values only

    def test_summary_refused(self) -> None:
        for name, text, what in [("notjson.json", "{", "not valid JSON"), ("list.json", "[1]", "wrong type"),
                                 ("nan.json", '{"summary_format": 2, "x": NaN, "measurements": {}}', "not valid JSON"),
                                 ("se.json",
                                  '{"summary_format": 2, "x": 1, "measurements": {"x": {"unit": "m", "se": "a"}}}',
                                  "measurements.x.se: wrong type: got a string")]:
            path = self.tmp / name
            path.write_text(text)
            with self.assertRaises(mio.MillsimFormatError) as cm:
                mio.read_summary(path)
            self.assertIn(str(path), str(cm.exception))
            self.assertIn(what, str(cm.exception))

    def test_summary_counts_are_integers(self) -> None:
        # A count (unit "count") that is not a JSON integer is refused, naming the file and the entry, as the
        # C++ reader does; in summary_format 1 (no units) too.
        raw = json.loads((self.run_dir / "summary.json").read_text())
        for value, got in [(290.5, "got a number"), ("290", "got a string"), (None, "got null"), (2**63, "out of range")]:
            doc = dict(raw, particles=value)
            path = self.tmp / "count.json"
            path.write_text(json.dumps(doc))
            with self.assertRaises(mio.MillsimFormatError) as cm:
                mio.read_summary(path)
            self.assertTrue(str(cm.exception).startswith(f"{path}: particles: "), str(cm.exception))
            self.assertIn(got, str(cm.exception))
        legacy = {k: v for k, v in raw.items() if k not in ("measurements", "summary_format")}
        legacy["flights"] = 12.5
        path = self.tmp / "count_v1.json"
        path.write_text(json.dumps(legacy))
        with self.assertRaises(mio.MillsimFormatError) as cm:
            mio.read_summary(path)
        self.assertIn("flights: wrong type: got a number", str(cm.exception))

    def test_only_regular_finished_files_are_read(self) -> None:
        # A directory or a FIFO where a file is expected is refused at once (never waited on), and a writer's
        # temporary file is not read as the file it will become.
        d = self.tmp / "odd"
        d.mkdir(exist_ok=True)
        (d / "summary.json").mkdir(exist_ok=True)
        fifo = d / "timeseries.csv"
        if not fifo.exists():
            os.mkfifo(fifo)
        tmp = d / f"flights.csv.tmp.{os.getpid()}"
        shutil.copy(self.run_dir / "flights.csv", tmp)
        for read, path, what in [(mio.read_summary, d, "(a directory)"), (mio.read_csv, fifo, "(a FIFO)"),
                                 (mio.read_csv, tmp, "a temporary file")]:
            with self.assertRaises(mio.MillsimFormatError) as cm:
                read(path)
            self.assertIn(what, str(cm.exception))
            self.assertIn(str(d), str(cm.exception))

    def test_manifest(self) -> None:
        raw = json.loads((self.run_dir / "manifest.json").read_text())
        m = self.out.manifest
        self.assertEqual(m, raw)
        self.assertEqual(m["engine"]["name"], self.out.summary["engine"])
        self.assertEqual(m["charge"]["balls"], self.out.summary["balls"])
        self.assertEqual(mio.read_manifest(self.run_dir / "manifest.json"), raw)

    # --- frames ---

    def test_frames_match_the_run(self) -> None:
        s = self.out.summary
        frames = self.out.frames
        self.assertEqual(len(frames), s["frames_written"])
        self.assertEqual([f.path for f in frames], mio.frame_paths(self.run_dir))
        self.assertEqual(len(mio.read_frames(self.run_dir / "frames")), len(frames))
        dt = s["dt_s"]
        t_end = s["simulated_s"] - SETTLE_S  # the time of the run's last step
        self.assertAlmostEqual(t_end, DURATION_S, delta=2 * dt)
        # One frame at (the first step at or after) every multiple of frames_every_s from -settle_s on.
        first = math.ceil(-SETTLE_S / FRAMES_EVERY_S - 1e-9) * FRAMES_EVERY_S
        for i, f in enumerate(frames):
            tick = first + i * FRAMES_EVERY_S
            self.assertGreaterEqual(f.time_s, tick - 1e-9, f.path)
            self.assertLess(f.time_s, tick + dt + 1e-9, f.path)
            self.assertAlmostEqual(f.dt_s, dt, delta=1e-15)
        # ... and every tick up to the run's last step has its frame.
        ticks = [t for t in first + FRAMES_EVERY_S * np.arange(100) if t <= t_end + 1e-12]
        self.assertEqual(len(frames), len(ticks))
        steps = [f.step for f in frames]
        self.assertEqual(steps, sorted(set(steps)))
        self.assertLessEqual(steps[-1], s["steps"])

    def test_frame_contents(self) -> None:
        s, m = self.out.summary, self.out.manifest
        R = scene_number(m["resolved_scene_toml"], "mill", "diameter_m") / 2
        staves = scene_number(m["resolved_scene_toml"], "mill", "shell_staves")
        corner = R / math.cos(math.pi / staves) if staves > 0 else R  # the flat staves touch R at their centres
        overlap = s["max_overlap_rel"]  # the largest overlap of the run, as a fraction of the radius
        half = s["slice_length_m"] / 2
        omega = None
        for f in self.out.frames:
            n = s["particles"]
            self.assertEqual(f.particles, n)
            self.assertEqual(f.positions.shape, (n, 3))
            self.assertEqual(f.velocities.shape, (n, 3))
            self.assertEqual(f.omega.shape, (n, 3))
            self.assertEqual(f.positions.dtype, np.float64)
            np.testing.assert_array_equal(f.ids, np.arange(n))
            self.assertEqual(int(np.count_nonzero(f.species == 0)), s["balls"])
            self.assertEqual(int(np.count_nonzero(f.species == 1)), s["coal"])
            self.assertEqual(f.engine, s["engine"])
            self.assertEqual(f.scene, s["scene"])
            self.assertEqual(f.scene_toml, m["resolved_scene_toml"])
            r = np.hypot(f.positions[:, 1], f.positions[:, 2])
            # Every particle inside the shell (as far as the run's largest overlap allows) and the slice.
            self.assertTrue(np.all(r + (1 - overlap) * f.radius <= corner + 1e-9), f"{f.path}: a particle in the shell")
            self.assertTrue(np.all(r < R), f"{f.path}: a particle centre outside the drum radius {R} m: {r.max()} m")
            self.assertAlmostEqual(f.time_s, f.step * s["dt_s"] - SETTLE_S, delta=1e-9)
            self.assertTrue(np.all(np.abs(f.positions[:, 0]) <= half + 1e-9), f.path)
            self.assertTrue(np.all((f.radius >= 0.01 - 1e-12) & (f.radius <= 0.015 + 1e-12)), f.path)
            np.testing.assert_allclose(f.mass, 7800 * 4 / 3 * np.pi * f.radius**3, rtol=1e-9)
            self.assertEqual(f.drum_angle_rad == 0.0, f.time_s <= 0.0, f.path)
            omega = f.drum_speed_rad_s
        self.assertGreater(omega, 0)
        st = mio.stack_frames(self.out.frames)
        self.assertEqual(st["positions"].shape, (len(self.out.frames), s["particles"], 3))
        cols = self.out.frames[0].columns()
        self.assertEqual({len(c) for c in cols.values()}, {s["particles"]})

    def test_frames_match_vtk_and_ball_c(self) -> None:
        # Two other writers of the same particles: the VTK beside each frame, and ball C's track.
        f = self.out.frames[-1]
        vtp = mio.read_vtp(f.path.with_suffix(".vtp"))
        # 32-bit floats in the .vtp: the .msf's doubles rounded.
        np.testing.assert_array_equal(vtp["Points/position_m"], f.positions.astype(np.float32))
        np.testing.assert_array_equal(vtp["PointData/omega_rad_s"], f.omega.astype(np.float32))
        np.testing.assert_array_equal(vtp["PointData/id"], f.ids)
        np.testing.assert_array_equal(vtp["PointData/species"], f.species)
        self.assertEqual(vtp["FieldData/TimeValue"][0], f.time_s)
        c = self.out.summary["ball_C"]
        self.assertGreaterEqual(c, 0)
        track = self.out.tables["ball_C"]
        row = int(np.argmin(np.abs(track["t_s"] - f.time_s)))
        self.assertAlmostEqual(track["t_s"][row], f.time_s, delta=1e-5)
        got = [track["x_m"][row], track["y_m"][row], track["z_m"][row]]
        np.testing.assert_allclose(got, f.positions[c], atol=1e-5)

    def test_corrupt_frames_are_refused(self) -> None:
        good = self.out.frames[0].path.read_bytes()
        hlen = struct.unpack_from("<Q", good, 8)[0]
        n = self.out.summary["particles"]
        data = 16 + hlen

        def patched(offset: int, raw: bytes) -> bytes:
            return good[:offset] + raw + good[offset + len(raw):]

        cases = {
            "truncated": (good[:-1], "particles need"),
            "truncated_header": (good[:16 + hlen // 2], "does not fit the file"),
            "padded": (good + b"\0", "particles need"),
            "empty": (b"", "bad magic"),
            "magic": (b"MSFRAME2" + good[8:], "bad magic"),
            "header_length": (patched(8, struct.pack("<Q", 1 << 40)), "header length"),
            "header_json": (patched(16, b"#"), "bad frame header"),
            "nan_position": (patched(data + 8 * 5, struct.pack("<d", math.nan)),
                             "particle 1: a position or velocity is not finite"),
            "radius": (patched(data + 72 * n + 8 * 2, struct.pack("<d", -0.01)), "particle 2: radius"),
            "mass": (patched(data + 80 * n, struct.pack("<d", math.inf)), "particle 0: mass"),
            "species": (patched(data + 88 * n + 3, b"\x07"), "particle 3: bad species 7"),
        }
        # millsim's own reader (millsim render reads every frame before it draws) refuses the same files.
        good_path = self.tmp / "good.msf"
        good_path.write_bytes(good)
        render = self.render(good_path)
        cpp = render is not None and render.returncode == 0
        for name, (raw, what) in cases.items():
            path = self.tmp / f"{name}.msf"
            path.write_bytes(raw)
            with self.assertRaises(mio.MillsimFormatError, msg=name) as cm:
                mio.read_frame(path)
            self.assertTrue(str(cm.exception).startswith(str(path) + ": "), str(cm.exception))
            self.assertIn(what, str(cm.exception), name)
            if cpp:
                r = self.render(path)
                self.assertNotEqual(r.returncode, 0, f"millsim render read {name}.msf")
                self.assertIn(str(path), r.stdout, name)
                # The same words, but for the JSON parsers' and the species byte's value (named by Python only).
                if name not in ("header_json", "species"):
                    self.assertIn(f"error: {cm.exception}\n", r.stdout, name)
        with self.assertRaises(FileNotFoundError):
            mio.read_frame(self.tmp / "none.msf")
        # The good file, copied, still reads.
        np.testing.assert_array_equal(mio.read_frame(good_path).positions, self.out.frames[0].positions)

    def render(self, frame: Path) -> subprocess.CompletedProcess | None:
        """millsim render on one frame (a 16 x 16 picture), or None when this millsim has no renderer."""
        args = [MILLSIM, "render", str(frame), "--out", str(self.tmp / "render"), "--width", "16", "--height", "16",
                "--no-caption"]
        r = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
        return None if "MILLSIM_RENDER" in r.stdout else r

    # --- CSVs ---

    def all_csvs(self) -> list[Path]:
        return sorted(self.run_dir.glob("*.csv")) + sorted((self.tmp / "theory").glob("*.csv"))

    def test_every_csv_reads_whole(self) -> None:
        names = {p.name for p in self.all_csvs()}
        for expected in ["timeseries.csv", "flights.csv", "ball_C.csv", "profile.csv", "shell_impacts.csv",
                         "shell_sensor.csv", "shell_sensor_map.csv", "theory.csv", "theory_curve.csv"]:
            self.assertIn(expected, names)
        for path in self.all_csvs():
            with self.subTest(csv=path.name):
                t = mio.read_csv(path)
                comments, lines = raw_rows(path)
                header = lines[0].split(",")
                self.assertEqual(t.columns, header)
                self.assertEqual(list(t), header)
                self.assertEqual(t.comments, [c[1:].strip() for c in comments])
                self.assertEqual(comments, [], f"{path.name}: millsim writes no comment lines")
                for name in header:
                    self.assertTrue(name in UNITLESS_COLUMNS or name.endswith(UNIT_SUFFIXES), f"{path.name}: {name} names no unit")
                self.assertEqual(t.rows, len(lines) - 1)
                for name, col in t.items():
                    self.assertEqual(col.shape, (t.rows,), name)
                for no, line in enumerate(lines[1:], start=2):
                    self.assertEqual(len(line.split(",")), len(header), f"{path}: data line {no}")
                for name in header:
                    if name.endswith(("_s", "_m", "_deg", "_J", "_N", "_Nm", "_W")) and t.rows:
                        self.assertIn(t[name].dtype.kind, "fi", f"{path.name}: {name} is not numeric")

    def test_csv_values(self) -> None:
        s = self.out.summary
        ts = self.out.tables["timeseries"]
        self.assertEqual(ts["t_s"].dtype, np.float64)
        steps = np.diff(ts["t_s"])
        self.assertTrue(np.all(np.abs(steps - TIMESERIES_EVERY_S) <= s["dt_s"] + 1e-5), steps)
        t_end = s["simulated_s"] - SETTLE_S
        self.assertGreater(ts["t_s"][-1], t_end - TIMESERIES_EVERY_S - 1e-5)
        self.assertLessEqual(ts["t_s"][-1], t_end + 1e-5)
        self.assertAlmostEqual(ts["t_s"][0], -SETTLE_S + TIMESERIES_EVERY_S, delta=s["dt_s"] + 1e-5)
        fl = self.out.tables["flights"]
        self.assertEqual(fl.rows, s["flights_total"])
        self.assertGreater(fl.rows, 5, "the test run should have flights")
        self.assertEqual(fl["particle"].dtype, np.int64)
        self.assertTrue(np.all((fl["particle"] >= 0) & (fl["particle"] < s["balls"])))
        self.assertTrue(set(fl["first_contact"]) <= {"wall", "charge"})
        # The summary's flight statistics from the rows: counts, and theta_B's median (unwrapped into
        # [90, 450) as the tracker does; the CSV rounds theta_B to 0.01 deg).
        window = fl["in_window"] == 1
        landing = window & (fl["lands_below_axis"] == 1)
        self.assertEqual(int(window.sum()), s["flights"])
        self.assertEqual(int(landing.sum()), s["flights_landing"])
        self.assertEqual(s.samples("theta_B_median_deg"), s["flights_landing"])
        theta = fl["theta_B_deg"][landing]
        theta = np.where(theta < 90, theta + 360, theta)
        self.assertAlmostEqual(float(np.median(theta)) % 360, s.value("theta_B_median_deg"), delta=0.011)
        self.assertTrue(np.all(fl["t_G_s"][window] >= STARTUP_S - 1e-9))
        # Flags are 1/0; wrapped angles lie in [0, 360) as written (never 360.00).
        for flag in ("lands_below_axis", "in_window"):
            self.assertTrue(set(fl[flag]) <= {0, 1}, flag)
        for col in ("theta_G_deg", "theta_B_deg"):
            self.assertTrue(np.all((fl[col] >= 0) & (fl[col] < 360)), col)
        ball_c = self.out.tables["ball_C"]
        self.assertTrue(np.all((ball_c["theta_deg"] >= 0) & (ball_c["theta_deg"] < 360)))
        sensor = self.out.tables["shell_sensor"]
        self.assertTrue(np.all((sensor["theta_sensor_deg"] >= 0) & (sensor["theta_sensor_deg"] < 360)))
        # The settings the comment lines used to carry are in summary.json.
        prof = self.out.tables["profile"]
        self.assertEqual(prof.comments, [])
        self.assertTrue(np.all((prof["theta_deg"] >= 0) & (prof["theta_deg"] < 360)))
        self.assertAlmostEqual(s.value("profile_threshold"), 0.5 * float(prof["solid_fraction"].max()), delta=1e-5)
        for name in ("profile_band_m", "shell_impact_window_s", "shell_impact_smoothing_sigma_deg", "shell_sensor_reach_m",
                     "shell_sensor_highpass_hz", "shell_sensor_smoothing_sigma_deg"):
            self.assertGreater(s.value(name), 0, name)
        self.assertEqual(ts.columns[3], "slice_power_W")
        th = mio.read_csv(self.tmp / "theory" / "theory.csv")
        np.testing.assert_array_equal(th["fill_pct"], [0, 5, 10])
        self.assertEqual(list(th["cos_alpha_rounding"]), ["exact"] * 3)

    def test_csv_refused(self) -> None:
        # A file cut mid-field keeps its field count (4.2 of 4.25): the missing end of line tells it.
        # A header line repeated in the body (two files joined, two writers) would make every column text.
        for name, text, what in [("short.csv", "a,b\n1,2\n3\n", ":3: 1 fields; allowed: 2"),
                                 ("empty.csv", "# only\n", "no header"), ("dup.csv", "a,a\n1,2\n", "repeated column"),
                                 ("cut_field.csv", "x_m,y_m\n1.5,2.25\n3.5,4.2", ":3: the last line has no end of line"),
                                 ("cut_row.csv", "x_m,y_m\n1.5,2.25\n3.5", ":3: the last line has no end of line"),
                                 ("header_again.csv", "t_s,power_W\n0,1.5\nt_s,power_W\n1,2.5\n", ":3: the header line again")]:
            path = self.tmp / name
            path.write_text(text)
            with self.assertRaises(mio.MillsimFormatError) as cm:
                mio.read_csv(path)
            self.assertIn(what, str(cm.exception))
            self.assertTrue(str(cm.exception).startswith(str(path)))
        path = self.tmp / "mixed.csv"
        path.write_text('# c1\nk,x,q\n1,0.5,"a, b"\n2,nan,yes\n')
        t = mio.read_csv(path)
        self.assertEqual(t["k"].dtype, np.int64)
        self.assertTrue(math.isnan(t["x"][1]))
        self.assertEqual(list(t["q"]), ["a, b", "yes"])
        self.assertEqual(t.comments, ["c1"])

    def test_to_dataframe(self) -> None:
        flights, frame, summary = self.out.tables["flights"], self.out.frames[0], self.out.summary
        try:
            import pandas  # noqa: F401
        except ImportError:
            # Without pandas each to_dataframe() says what to install; the columns need numpy only.
            for obj in (flights, frame, summary):
                with self.assertRaisesRegex(ImportError, r"to_dataframe\(\) needs pandas.*python3-pandas"):
                    obj.to_dataframe()
            return
        df = flights.to_dataframe()
        self.assertEqual(list(df.columns), flights.columns)
        self.assertEqual(len(df), flights.rows)
        np.testing.assert_array_equal(df["theta_B_deg"].to_numpy(), flights["theta_B_deg"])
        self.assertEqual(len(frame.to_dataframe()), frame.particles)
        self.assertEqual(len(summary.to_dataframe()), len(summary.table()["name"]))

    def test_to_dataframe_without_pandas(self) -> None:
        # pandas hidden (None in sys.modules makes its import fail): the message names it, whatever is installed.
        saved = sys.modules.get("pandas", "absent")
        sys.modules["pandas"] = None  # type: ignore[assignment]
        try:
            with self.assertRaisesRegex(ImportError, r"CsvTable.to_dataframe\(\) needs pandas"):
                self.out.tables["timeseries"].to_dataframe()
        finally:
            if saved == "absent":
                del sys.modules["pandas"]
            else:
                sys.modules["pandas"] = saved

    def test_readme_python_example(self) -> None:
        # The README's Python block, run as it stands from a folder with python/ and the out/lab it reads
        # (a short lab run here: the block does not depend on how long the run was).
        readme = (REPO / "README.md").read_text()
        blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
        self.assertEqual(len(blocks), 1, "the README has one Python example")
        m = re.search(r"load_run\(\"([^\"]+)\"\)", blocks[0])
        self.assertIsNotNone(m, "the example loads a run folder")
        work = self.tmp / "readme"
        (work / m.group(1)).parent.mkdir(parents=True, exist_ok=True)
        shutil.copytree(self.run_dir, work / m.group(1))
        (work / "python").symlink_to(REPO / "python")
        p = subprocess.run([sys.executable, "-c", blocks[0]], cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=120, env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"})
        self.assertEqual(p.returncode, 0, p.stdout)
        self.assertRegex(p.stdout, r"theta_B \d+\.\d+ \+- \d+\.\d+ deg from \d+ landings")
        self.assertRegex(p.stdout, r"median detachment angle theta_G \d+\.\d+ deg over \d+ flights")

    def test_pandas_accepts_the_structures(self) -> None:
        try:
            import pandas as pd
        except ImportError:
            self.skipTest("pandas is not installed (the module does not need it)")
        df = pd.DataFrame(self.out.tables["timeseries"])
        self.assertEqual(len(df), self.out.tables["timeseries"].rows)
        self.assertEqual(len(pd.DataFrame(self.out.frames[0].columns())), self.out.summary["particles"])
        self.assertGreater(len(pd.DataFrame(self.out.summary.table())), 10)


def main() -> None:
    global MILLSIM
    argv = sys.argv[:1]
    args = iter(sys.argv[1:])
    for a in args:
        if a == "--millsim":
            MILLSIM = next(args)
        elif a.startswith("--millsim="):
            MILLSIM = a.split("=", 1)[1]
        else:
            argv.append(a)
    unittest.main(argv=argv, verbosity=2)


if __name__ == "__main__":
    main()
