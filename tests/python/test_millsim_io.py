"""python/millsim_io.py on the outputs of a real (short) millsim run, and on frame files built here.

Usage: python3 tests/python/test_millsim_io.py [--millsim PATH] [unittest options]
The millsim binary is --millsim PATH, else $MILLSIM_BINARY, else build/millsim. Exits 77 (ctest's
SKIP_RETURN_CODE) when numpy cannot be imported by this interpreter. `... test_millsim_io.py SyntheticFrames`
runs only the tests that need no millsim (frame files built byte by byte).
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
# 0.05 s, each with the particles' contact forces and pressures (outputs.particle_forces). About 5 s of wall
# time.
SETTLE_S, STARTUP_S, DURATION_S = 0.2, 0.3, 1.0
FRAMES_EVERY_S, TIMESERIES_EVERY_S = 0.05, 0.01
SETS = [
    f"run.settle_s={SETTLE_S}", f"run.startup_s={STARTUP_S}", "run.spinup_s=0.1", f"run.duration_s={DURATION_S}",
    f"outputs.frames_every_s={FRAMES_EVERY_S}", f"outputs.timeseries_every_s={TIMESERIES_EVERY_S}", "outputs.vtk=true",
    "outputs.tracker=true", "outputs.profile=true", "outputs.shell_impacts=true", "outputs.shell_sensor=true",
    "outputs.particle_forces=true",
]

#: The optional per-particle arrays of a frame file, in their one allowed order (outputs.particle_forces writes all).
ARRAY_NAMES = ["contacts", "contact_force_N", "normal_force_N", "pressure_Pa"]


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
                    "lands_below_axis", "in_window", "cos_alpha", "cos_alpha_rounding",
                    # psd.csv: codes, counts and mass fractions (1)
                    "species", "class", "count", "target_mass_fraction", "built_mass_fraction", "cum_target_fraction",
                    "cum_built_fraction"}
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
        # Where the optional arrays the header lists start (after the species bytes, in the order listed).
        listed = json.loads(good[16:data]).get("arrays", [])
        self.assertLessEqual(set(ARRAY_NAMES[1:]), set(listed), "outputs.particle_forces: the frame's arrays")
        array_at, end = {}, data + 89 * n
        for name in listed:
            array_at[name] = end
            end += (2 if name == "contacts" else 8) * n
        self.assertEqual(end, len(good))
        force_at, normal_at, pressure_at = (array_at[a] for a in ARRAY_NAMES[1:])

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
            # The optional arrays after the species bytes (the run lists all four: outputs.particle_forces).
            "contact_force": (patched(force_at + 8 * 4, struct.pack("<d", -1.0)),
                              f"byte {force_at + 8 * 4}: particle 4: contact_force_N -1.000000 N"),
            "normal_force": (patched(normal_at + 8 * 5, struct.pack("<d", math.nan)),
                             f"byte {normal_at + 8 * 5}: particle 5: normal_force_N nan N"),
            "pressure": (patched(pressure_at + 8 * 6, struct.pack("<d", -math.inf)),
                         f"byte {pressure_at + 8 * 6}: particle 6: pressure_Pa -inf Pa"),
            "truncated_array": (good[:-8], f"{n} particles need {end - data} bytes of data, the file holds {end - data - 8}"),
        }
        # The header's list of arrays, edited in place (the same length): a name it does not know, two out of order.
        header = good[16:16 + hlen]
        at = header.find(b'"pressure_Pa"')
        self.assertGreater(at, 0, header)
        cases["arrays_unknown"] = (patched(16 + at, b'"pressure_XX"'), "header: arrays: unknown array 'pressure_XX'")
        pair = header.find(b'"normal_force_N","pressure_Pa"')
        if pair > 0:
            cases["arrays_order"] = (patched(16 + pair, b'"pressure_Pa","normal_force_N"'),
                                     "header: arrays: 'normal_force_N' after 'pressure_Pa' (out of order)")
        # Where the two readers' words for the optional arrays differ (the C++ one names no unit and says "twice or
        # out of order" for both), the part both say: the place, the particle, the array.
        shared = {name: what for name, what in [
            ("contact_force", f"byte {force_at + 8 * 4}: particle 4: contact_force_N -1.000000"),
            ("normal_force", f"byte {normal_at + 8 * 5}: particle 5: normal_force_N "),
            ("pressure", f"byte {pressure_at + 8 * 6}: particle 6: pressure_Pa -inf"),
            ("arrays_unknown", "header: arrays: unknown array 'pressure_XX'; allowed: "),
            ("arrays_order", "header: arrays: 'normal_force_N' ")]}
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
                if name in shared:
                    self.assertIn(f"error: {path}: {shared[name]}", r.stdout, name)
                elif name not in ("header_json", "species"):
                    self.assertIn(f"error: {cm.exception}\n", r.stdout, name)
        with self.assertRaises(FileNotFoundError):
            mio.read_frame(self.tmp / "none.msf")
        # The good file, copied, still reads.
        np.testing.assert_array_equal(mio.read_frame(good_path).positions, self.out.frames[0].positions)

    def test_frame_particle_forces(self) -> None:
        # outputs.particle_forces: every frame has the four arrays; a particle that touches nothing carries no
        # force; a ball bed's contacts carry about its weight (and those of the balls above it).
        s, m = self.out.summary, self.out.manifest
        try:
            g = scene_number(m["resolved_scene_toml"], "run", "gravity_m_s2")
        except KeyError:
            g = 9.81
        n = s["particles"]
        frames = self.out.frames
        for f in frames:
            self.assertEqual(f.header.get("arrays"), ARRAY_NAMES,
                             f"{f.path}: every frame of an engine run has contacts, and outputs.particle_forces adds the rest")
            self.assertEqual(f.header.get("format"), "millsim frame 2", f.path)
            raw = f.path.read_bytes()
            self.assertEqual(len(raw), 16 + struct.unpack_from("<Q", raw, 8)[0] + n * (89 + 2 + 3 * 8), f.path)
            self.assertEqual((f.contacts.dtype, f.contacts.shape), (np.uint16, (n,)), f.path)
            idle = f.contacts == 0
            for attr in ("contact_force", "normal_force", "pressure"):
                a = getattr(f, attr)
                self.assertEqual((a.dtype, a.shape), (np.float64, (n,)), f"{f.path}: {attr}")
                self.assertTrue(np.all(np.isfinite(a) & (a >= 0)), f"{f.path}: {attr}")
                self.assertTrue(np.all(a[idle] == 0), f"{f.path}: {attr} of a particle without contacts: {a[idle].max()}")
            cols = f.columns()
            for name in ARRAY_NAMES:
                self.assertIn(name, cols)
        self.assertGreater(int(sum(int(f.contacts.sum()) for f in frames)), 0)
        # Love-Weber on a sphere: every lever lies along its contact's normal, of length r less (part of) the
        # overlap, so 3 V p = sum_c |l_c| F_n,c lies between (1 - the run's largest overlap / r) and 1 times r x
        # the normal-force sum (tangential forces have no part in the trace).
        overlap = s["max_overlap_rel"]
        for f in frames:
            rfn = f.radius * f.normal_force
            lever = 4 * np.pi * f.radius**3 * f.pressure
            self.assertTrue(np.all(lever <= rfn * (1 + 1e-9)), f"{f.path}: pressure above r x the normal forces / 3V")
            self.assertTrue(np.all(lever >= rfn * (1 - overlap) * (1 - 1e-9)), f"{f.path}: pressure below the levers' bound")
        last = frames[-1]
        self.assertGreater(int(last.contacts.sum()), 0, last.path)
        balls = last.balls
        weight = float(np.mean(last.mass[balls])) * g
        ratio = float(np.mean(last.normal_force[balls])) / weight
        self.assertTrue(0.3 < ratio < 30, f"{last.path}: the balls' mean normal force is {ratio:.3g} ball weights")
        touching = last.contacts > 0
        mean = last.mean_normal_force
        self.assertTrue(np.all(np.isnan(mean[~touching])))
        np.testing.assert_allclose(mean[touching], last.normal_force[touching] / last.contacts[touching], rtol=1e-15)
        st = mio.stack_frames(frames)
        for attr in ("contacts", "contact_force", "normal_force", "pressure"):
            self.assertEqual(st[attr].shape, (len(frames), n), attr)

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


# --- Frame files built here: the optional per-particle arrays of the header's "arrays" ---


def frame_values(n: int, seed: int = 1) -> dict[str, np.ndarray]:
    """Particles of a plausible frame, and values of the four optional arrays (every third touching nothing)."""
    rng = np.random.default_rng(seed)
    radius = rng.uniform(0.01, 0.015, n)
    contacts = rng.integers(1, 12, n).astype(np.uint16)
    contacts[::3] = 0
    touching = contacts > 0
    normal = np.where(touching, rng.uniform(0.1, 50.0, n), 0.0)
    return {
        "positions": rng.uniform(-0.1, 0.1, (n, 3)), "velocities": rng.normal(0, 1, (n, 3)),
        "omega": rng.normal(0, 10, (n, 3)), "radius": radius, "mass": 7800 * 4 / 3 * np.pi * radius**3,
        "species": (np.arange(n) % 2).astype(np.uint8),
        "contacts": contacts, "contact_force_N": np.where(touching, 0.5 * normal, 0.0), "normal_force_N": normal,
        "pressure_Pa": normal * radius / (4 * np.pi * radius**3),
    }


def msf_bytes(v: dict[str, np.ndarray], arrays: object = None, header: dict | None = None,
              data: list[str] | None = None, drop: tuple[str, ...] = ()) -> bytes:
    """A .msf file of the particles `v`: the header lists `arrays` (no key when None; `header` adds keys, `drop`
    removes them), and the data holds the arrays `data` (default: the listed ones) after the species bytes, in
    that order."""
    n = len(v["radius"])
    h = {"format": "millsim frame 1" if arrays is None else "millsim frame 2", "step": 40, "time_s": 0.25,
         "dt_s": 1e-4, "drum_angle_rad": 0.5, "drum_speed_rad_s": 4.0, "drum_torque_Nm": 2.5, "particles": n,
         "engine": "dem", "scene": "synthetic", "scene_toml": "[mill]\n"}
    if arrays is not None:
        h["arrays"] = arrays
    h.update(header or {})
    for key in drop:
        del h[key]
    text = json.dumps(h).encode()
    out = [b"MSFRAME1", struct.pack("<Q", len(text)), text]
    for key in ("positions", "velocities", "omega", "radius", "mass"):
        out.append(np.ascontiguousarray(v[key], dtype="<f8").tobytes())
    out.append(v["species"].astype(np.uint8).tobytes())
    for name in (arrays if data is None else data) or []:
        out.append(np.ascontiguousarray(v[name], dtype="<u2" if name == "contacts" else "<f8").tobytes())
    return b"".join(out)


class SyntheticFrames(unittest.TestCase):
    """read_frame on frame files built byte by byte (no millsim needed)."""

    tmp: Path

    @classmethod
    def setUpClass(cls) -> None:
        cls.tmp = Path(tempfile.mkdtemp(prefix="millsim_pyio_msf_"))

    @classmethod
    def tearDownClass(cls) -> None:
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def write(self, name: str, raw: bytes) -> Path:
        path = self.tmp / f"{name}.msf"
        path.write_bytes(raw)
        return path

    def refused(self, name: str, raw: bytes, *what: str) -> str:
        """read_frame refuses the file, with a message that starts with its path and holds every `what`."""
        path = self.write(name, raw)
        with self.assertRaises(mio.MillsimFormatError, msg=name) as cm:
            mio.read_frame(path)
        msg = str(cm.exception)
        self.assertTrue(msg.startswith(f"{path}: "), msg)
        self.assertIn("; allowed: ", msg, name)
        for w in what:
            self.assertIn(w, msg, name)
        return msg

    def test_all_four_arrays_read_back_exactly(self) -> None:
        v = frame_values(7)
        f = mio.read_frame(self.write("all", msf_bytes(v, ARRAY_NAMES)))
        self.assertEqual(f.particles, 7)
        self.assertEqual(f.header["format"], "millsim frame 2")
        self.assertEqual(f.header["arrays"], ARRAY_NAMES)
        for key in ("positions", "velocities", "omega", "radius", "mass", "species"):
            np.testing.assert_array_equal(getattr(f, key), v[key], key)
        self.assertEqual(f.contacts.dtype, np.uint16)
        np.testing.assert_array_equal(f.contacts, v["contacts"])
        for attr, name in (("contact_force", "contact_force_N"), ("normal_force", "normal_force_N"), ("pressure", "pressure_Pa")):
            a = getattr(f, attr)
            self.assertEqual((a.dtype, a.shape), (np.float64, (7,)), attr)
            np.testing.assert_array_equal(a, v[name], attr)
        # The mean normal force of a contact: NaN for a particle that touches nothing.
        touching = v["contacts"] > 0
        mean = f.mean_normal_force
        self.assertTrue(np.all(np.isnan(mean[~touching])))
        np.testing.assert_array_equal(mean[touching], v["normal_force_N"][touching] / v["contacts"][touching])
        # Any uint16 is a contact count.
        v["contacts"][1] = 65535
        np.testing.assert_array_equal(mio.read_frame(self.write("many", msf_bytes(v, ARRAY_NAMES))).contacts, v["contacts"])

    def test_some_arrays(self) -> None:
        # A subset, in the allowed order, leaves the others None; an empty list is no arrays.
        v = frame_values(4)
        f = mio.read_frame(self.write("some", msf_bytes(v, ["contacts", "pressure_Pa"])))
        np.testing.assert_array_equal(f.contacts, v["contacts"])
        np.testing.assert_array_equal(f.pressure, v["pressure_Pa"])
        self.assertIsNone(f.contact_force)
        self.assertIsNone(f.normal_force)
        self.assertIsNone(f.mean_normal_force)
        f = mio.read_frame(self.write("forces", msf_bytes(v, ["normal_force_N"])))
        self.assertIsNone(f.contacts)
        self.assertIsNone(f.mean_normal_force)
        np.testing.assert_array_equal(f.normal_force, v["normal_force_N"])
        f = mio.read_frame(self.write("empty_list", msf_bytes(v, [])))
        self.assertIsNone(f.contacts)
        np.testing.assert_array_equal(f.positions, v["positions"])
        f = mio.read_frame(self.write("none_0", msf_bytes(frame_values(0), ARRAY_NAMES)))
        self.assertEqual((f.particles, f.contacts.shape, f.pressure.shape), (0, (0,), (0,)))

    def test_format_1_without_arrays(self) -> None:
        # A file written before the arrays (format 1, no "arrays") reads as it did; so does one without "format".
        v = frame_values(5)
        for name, raw in (("format1", msf_bytes(v)), ("no_format", msf_bytes(v, drop=("format",)))):
            f = mio.read_frame(self.write(name, raw))
            self.assertEqual(len(raw), 16 + struct.unpack_from("<Q", raw, 8)[0] + 89 * 5, name)
            for attr in ("contacts", "contact_force", "normal_force", "pressure", "mean_normal_force"):
                self.assertIsNone(getattr(f, attr), f"{name}: {attr}")
            np.testing.assert_array_equal(f.positions, v["positions"])
            np.testing.assert_array_equal(f.species, v["species"])
            self.assertEqual(list(f.columns())[-1], "mass_kg")
            self.assertFalse(set(ARRAY_NAMES) & set(f.columns()), name)
            self.assertEqual(f.header.get("format"), "millsim frame 1" if name == "format1" else None)
        # Nor does format 2 demand its arrays: the header's "arrays" says what follows.
        f = mio.read_frame(self.write("format2_none", msf_bytes(v, header={"format": "millsim frame 2"})))
        self.assertIsNone(f.contacts)

    def test_arrays_refused(self) -> None:
        n = 6
        v = frame_values(n)
        allowed = "allowed: a list of names from contacts, contact_force_N, normal_force_N, pressure_Pa, each at most once, in that order"
        self.refused("arrays_string", msf_bytes(v, "contacts", data=[]), "header: arrays: wrong type: got a string", allowed)
        self.refused("arrays_object", msf_bytes(v, {"contacts": 1}, data=[]), "header: arrays: wrong type: got an object")
        self.refused("arrays_number", msf_bytes(v, ["contacts", 2], data=["contacts"]),
                     "header: arrays: wrong type: got a list holding an integer (item 1)", allowed)
        self.refused("arrays_null", msf_bytes(v, None, header={"arrays": None}), "header: arrays: wrong type: got null")
        msg = self.refused("unknown", msf_bytes(v, ["contacts", "forces_N"], data=["contacts", "normal_force_N"]),
                           "header: arrays: unknown array 'forces_N'", allowed)
        for name in ARRAY_NAMES:
            self.assertIn(name, msg)
        self.refused("twice", msf_bytes(v, ["contacts", "normal_force_N", "normal_force_N"]),
                     "header: arrays: 'normal_force_N' listed twice", allowed)
        self.refused("order", msf_bytes(v, ["contacts", "pressure_Pa", "normal_force_N"]),
                     "header: arrays: 'normal_force_N' after 'pressure_Pa' (out of order)", allowed)
        self.refused("order_first", msf_bytes(v, ["normal_force_N", "contacts"]),
                     "header: arrays: 'contacts' after 'normal_force_N' (out of order)")

    def test_byte_count_counts_the_arrays(self) -> None:
        # n x (89 + 2 for contacts + 8 for each f64 array listed), in today's words.
        n = 6
        v = frame_values(n)
        need = n * (89 + 2 + 3 * 8)
        msg = self.refused("missing_array", msf_bytes(v, ARRAY_NAMES, data=ARRAY_NAMES[:3]),
                           f"header: particles: {n} particles need {need} bytes of data, the file holds {need - 8 * n}; "
                           "allowed: a .msf file written by millsim run")
        self.assertNotIn("contacts", msg)
        self.refused("unlisted_array", msf_bytes(v, ARRAY_NAMES[:2], data=ARRAY_NAMES),
                     f"{n} particles need {n * (89 + 2 + 8)} bytes of data, the file holds {need};")
        self.refused("no_key_but_data", msf_bytes(v, data=["contacts"]),
                     f"{n} particles need {n * 89} bytes of data, the file holds {n * 91};")
        good = msf_bytes(v, ARRAY_NAMES)
        self.refused("truncated", good[:-1], f"{n} particles need {need} bytes of data, the file holds {need - 1};")
        self.refused("padded", good + b"\0\0", f"{n} particles need {need} bytes of data, the file holds {need + 2};")
        self.refused("contacts_only_short", msf_bytes(v, ["contacts"])[:-2],
                     f"{n} particles need {n * 91} bytes of data, the file holds {n * 91 - 2};")

    def test_bad_values_refused(self) -> None:
        # A force or pressure that is not finite and >= 0, by particle and byte offset (as the radius check).
        n = 6
        base = frame_values(n)
        data_at = len(msf_bytes(base, ARRAY_NAMES)) - n * (89 + 2 + 24)
        offsets = {"contact_force_N": 89 * n + 2 * n, "normal_force_N": 89 * n + 10 * n, "pressure_Pa": 89 * n + 18 * n}
        for name, i, value, shown, unit in [("contact_force_N", 4, -1.5, "-1.500000", "N"), ("normal_force_N", 2, math.nan, "nan", "N"),
                                            ("normal_force_N", 5, -0.0 - 1e-300, "-0.000000", "N"),
                                            ("pressure_Pa", 0, math.inf, "inf", "Pa"), ("pressure_Pa", 3, -2.0e5, "-200000.000000", "Pa")]:
            v = {k: a.copy() for k, a in base.items()}
            v[name][i] = value
            self.refused(f"bad_{name}_{i}", msf_bytes(v, ARRAY_NAMES),
                         f": byte {data_at + offsets[name] + 8 * i}: particle {i}: {name} {shown} {unit}; "
                         f"allowed: a finite {name} >= 0 {unit}")
        # Also when fewer arrays come before it, and at its own offset.
        v = {k: a.copy() for k, a in base.items()}
        v["pressure_Pa"][1] = -3.0
        raw = msf_bytes(v, ["pressure_Pa"])
        self.refused("bad_pressure_alone", raw, f": byte {len(raw) - 8 * n + 8}: particle 1: pressure_Pa -3.000000 Pa")
        # Exactly 0 is a value (a particle that touches nothing), and so are contacts of any count.
        v = {k: a.copy() for k, a in base.items()}
        v["contact_force_N"][:] = 0.0
        v["contacts"][:] = 65535
        f = mio.read_frame(self.write("zeros", msf_bytes(v, ARRAY_NAMES)))
        np.testing.assert_array_equal(f.contact_force, np.zeros(n))

    def test_columns_and_dataframe(self) -> None:
        v = frame_values(5)
        f = mio.read_frame(self.write("cols", msf_bytes(v, ARRAY_NAMES)))
        cols = f.columns()
        self.assertEqual(list(cols)[-5:], ["mass_kg"] + ARRAY_NAMES)
        for name in ARRAY_NAMES:
            np.testing.assert_array_equal(cols[name], v[name], name)
        self.assertEqual({len(c) for c in cols.values()}, {5})
        part = mio.read_frame(self.write("cols_part", msf_bytes(v, ["contacts", "normal_force_N"]))).columns()
        self.assertEqual(list(part)[-3:], ["mass_kg", "contacts", "normal_force_N"])
        try:
            import pandas  # noqa: F401
        except ImportError:
            with self.assertRaisesRegex(ImportError, r"Frame.to_dataframe\(\) needs pandas"):
                f.to_dataframe()
            return
        df = f.to_dataframe()
        self.assertEqual(list(df.columns), list(cols))
        self.assertEqual(len(df), 5)
        for name in ARRAY_NAMES:
            np.testing.assert_array_equal(df[name].to_numpy(), v[name], name)

    def test_stack_frames(self) -> None:
        a, b = frame_values(4, seed=1), frame_values(4, seed=2)
        fa = mio.read_frame(self.write("st_a", msf_bytes(a, ARRAY_NAMES)))
        fb = mio.read_frame(self.write("st_b", msf_bytes(b, ARRAY_NAMES)))
        st = mio.stack_frames([fa, fb])
        for attr, name in (("contacts", "contacts"), ("contact_force", "contact_force_N"), ("normal_force", "normal_force_N"),
                           ("pressure", "pressure_Pa")):
            self.assertEqual(st[attr].shape, (2, 4), attr)
            np.testing.assert_array_equal(st[attr], np.stack([a[name], b[name]]), attr)
        self.assertEqual(st["contacts"].dtype, np.uint16)
        # An array that some frame lacks is not stacked; the rest still are.
        fc = mio.read_frame(self.write("st_c", msf_bytes(b, ["contacts"])))
        st = mio.stack_frames([fa, fc])
        self.assertEqual(st["contacts"].shape, (2, 4))
        for attr in ("contact_force", "normal_force", "pressure"):
            self.assertNotIn(attr, st)
        old = mio.read_frame(self.write("st_old", msf_bytes(b)))
        self.assertEqual(set(mio.stack_frames([fa, old])),
                         {"time_s", "step", "drum_angle_rad", "positions", "velocities", "omega"})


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
