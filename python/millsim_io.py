"""Read the outputs of a millsim run into numpy arrays (stdlib + numpy only).

What it reads (the formats are those of millsim's writers; see docs/python.md):

- particle frames ``frames/frame_NNNNNN.msf`` (src/io/frame_file.cpp): the 8 bytes
  ``MSFRAME1``, a little-endian uint64 header length, a JSON header, then per
  particle, array by array: position (3 x f64, m), velocity (3 x f64, m/s),
  angular velocity (3 x f64, rad/s), radius (f64, m), mass (f64, kg), species
  (u8: 0 ball, 1 coal); then the optional per-particle arrays the header's
  ``arrays`` lists (a JSON list of names, each at most once, in this order):
  ``contacts`` (u16: the particle's touching neighbours and walls, its
  coordination number), ``contact_force_N`` (f64: the magnitude of the vector sum
  of the contact forces on it, gravity excluded), ``normal_force_N`` (f64: the
  sum over its contacts of the normal force magnitudes), ``pressure_Pa`` (f64:
  its mean stress p = -tr(sigma)/3, sigma = (1/V) sum_c l_c (x) F_c, Love-Weber:
  l_c the centre-to-contact-point vector, F_c the contact force on it, V the
  sphere's volume; compression positive). Without ``arrays`` (files written
  before them: ``"format": "millsim frame 1"``) there are none; a file that lists
  them says ``"millsim frame 2"``. Every engine run writes ``contacts``, and all
  four with the scene key ``outputs.particle_forces = true``. A file is refused
  exactly where ``millsim render`` refuses it: bad magic, a header length that
  does not fit, a header that is not a JSON object or lacks
  ``particles``/``step``/``time_s``/``drum_angle_rad``, an ``arrays`` that is not
  a list of the names above, each at most once and in order, a particle count
  that does not match the bytes that follow (89 a particle, 2 more for
  ``contacts`` and 8 for each f64 array listed: truncated or padded), a
  non-finite position, velocity or angular velocity, a radius outside
  (0, 1000) m, a mass that is not finite and > 0, a species byte other than 0 or
  1, a contact force, normal force or pressure that is not finite and >= 0;
- ``summary.json`` in both layouts (docs/summary.md): ``summary_format`` 2 with
  its ``measurements`` block ``{name: {unit, se, samples}}``, and format 1 (no
  block), whose standard errors are derived from the fields beside the values as
  millsim itself does (``Measurements::derive_legacy_errors``);
- ``manifest.json`` (src/run/runner.cpp);
- the ParaView files ``frames/frame_NNNNNN.vtp`` and ``frames/drum_NNNNNN.vtp``
  (src/io/vtk_writer.h): VTK XML PolyData, arrays ascii or appended raw;
- every CSV millsim writes (timeseries.csv, flights.csv, ball_C.csv, profile.csv,
  shell_impacts.csv, shell_sensor.csv, shell_sensor_map.csv, shell_vibration.csv,
  shell_vibration_psd.csv, shell_vibration_map.csv, theory.csv,
  theory_curve.csv, the study, calibration, convergence, crosscheck, stability
  and bench tables; their columns are listed in docs/outputs.md): a header line,
  then rows, a unit in every column name, flags as 1/0. millsim writes no comment
  lines; the ``#`` lines of files from older millsims are skipped and kept as
  metadata.

API
---

``read_frame(path) -> Frame``
    One ``.msf`` file. A ``Frame`` has ``time_s``, ``step``, ``dt_s``,
    ``drum_angle_rad``, ``drum_speed_rad_s``, ``drum_torque_Nm``, ``engine``,
    ``scene``, ``scene_toml``, ``header`` (the whole JSON header), and numpy
    arrays ``positions`` (n, 3) m, ``velocities`` (n, 3) m/s, ``omega`` (n, 3)
    rad/s, ``radius`` (n,) m, ``mass`` (n,) kg, ``species`` (n,) uint8 (0 ball,
    1 coal) and ``ids`` (n,) int64. The file stores no ids: a particle's id is
    its index in the file, the same index as ``particle`` in flights.csv and
    ``ball_C`` in summary.json, and the same in every frame of a run. The
    optional arrays, None where the file has none: ``contacts`` (n,) uint16,
    ``contact_force`` (n,) N, ``normal_force`` (n,) N, ``pressure`` (n,) Pa, and
    ``mean_normal_force`` (n,) N (normal_force / contacts, NaN where a particle
    touches nothing). ``Frame.columns()`` gives one row per particle for
    ``pandas.DataFrame`` (with ``contacts``, ``contact_force_N``,
    ``normal_force_N``, ``pressure_Pa`` where the file has them).
``iter_frames(path_or_dir) -> Iterator[Frame]``, ``read_frames(path_or_dir) -> list[Frame]``
    One file, a ``frames/`` directory, or a run directory (its ``frames/``), in
    file-name order (= time order). A directory without frames gives none.
``frame_paths(path_or_dir) -> list[Path]``
    The ``.msf`` files those would read.
``stack_frames(frames) -> dict``
    Frames of one run as arrays over time: ``time_s`` (T,), ``step``,
    ``drum_angle_rad``, ``positions`` (T, n, 3), ``velocities``, ``omega``, and
    ``contacts`` (T, n), ``contact_force``, ``normal_force``, ``pressure`` each
    where every frame has it.
``read_vtp(path) -> dict``
    A ``.vtp`` file millsim wrote: ``"Section/Name"`` -> numpy array, e.g.
    ``"Points/position_m"`` (n, 3) m, ``"PointData/id"`` (n,), ``"PointData/omega_rad_s"``
    (n, 3) rad/s, ``"CellData/wall"``, ``"FieldData/TimeValue"`` (1,) s; vectors
    are shaped (n, components).
``read_summary(dir_or_file) -> Summary``
    A ``dict`` equal to what ``json.load`` gives for summary.json, plus
    ``.format`` (1 or 2), ``.path`` and ``.measurements``: name ->
    ``Measurement(name, value, unit, se, samples)`` for every numeric entry
    (numbers, counts and (y, z) pairs). ``value`` is a float (NaN for ``null``),
    an int for counts, a numpy array (2,) for pairs; ``se`` is NaN and
    ``samples`` 0 where the run states none; ``unit`` is None in format 1, which
    did not record units. ``Summary.value(name)``, ``.se(name)``, ``.unit(name)``,
    ``.samples(name)`` read one; ``Summary.table()`` gives columns for pandas.
``read_manifest(dir_or_file) -> dict``
    manifest.json as ``json.load`` gives it (checked to be a JSON object).
``read_csv(path) -> CsvTable``
    A ``dict`` column name -> numpy array, in file order: int64 where every
    field is an integer, float64 where every field is a number (``nan``, ``inf``
    and empty fields read as NaN, so a flag column with an empty "not judged"
    field reads as 1.0/0.0/NaN), str otherwise (e.g. ``wall``/``charge``,
    units). ``.columns`` (header order), ``.comments`` (``#`` lines of older
    files, without the ``#``; empty for this millsim's), ``.path``, ``.rows``. A
    row whose field count differs from the header's, the header line repeated
    in the body, and a last line without its end (a cut file) are refused.
``load_run(dir) -> Run``
    A run folder, read lazily: ``.summary``, ``.manifest``, ``.frames`` (list),
    ``.frame_paths``, ``.tables`` (a mapping CSV stem -> CsvTable, e.g.
    ``run.tables["timeseries"]``), ``.csv(name)``; each file is read on first use.

Every failure to read a file millsim wrote raises ``MillsimFormatError`` (a
``ValueError``) whose message starts with the file's path (and line, for a CSV)
and says what is wrong and what is allowed, in millsim's own words; a missing file
raises ``FileNotFoundError``. One rule for what every reader accepts: a regular
file (a directory, FIFO or device is refused, never waited on) whose name is not
a writer's temporary one (``NAME.tmp.<pid>``, ``NAME.tmp.png``), and then only
what millsim writes: a CSV whose every line ends (a file cut mid-field or mid-row
is refused), with one header line (a second one in the body is refused), and a
summary whose counts (unit ``count``: ``particles``, ``flights``, ...) are JSON
integers.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import stat
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

__all__ = [
    "MillsimFormatError",
    "Frame",
    "read_frame",
    "iter_frames",
    "read_frames",
    "frame_paths",
    "stack_frames",
    "read_vtp",
    "Measurement",
    "Summary",
    "read_summary",
    "read_manifest",
    "CsvTable",
    "read_csv",
    "Run",
    "load_run",
]

PathLike = Union[str, "os.PathLike[str]"]

FRAME_MAGIC = b"MSFRAME1"
#: Bytes of one particle in a frame file: 11 doubles and one species byte.
FRAME_BYTES_PER_PARTICLE = 11 * 8 + 1
#: The optional per-particle arrays a frame's header may list under "arrays", in their one allowed order:
#: name in the file -> (Frame attribute, dtype, unit).
FRAME_ARRAYS: dict[str, tuple[str, str, str]] = {
    "contacts": ("contacts", "<u2", ""),
    "contact_force_N": ("contact_force", "<f8", "N"),
    "normal_force_N": ("normal_force", "<f8", "N"),
    "pressure_Pa": ("pressure", "<f8", "Pa"),
}
_FRAME_ARRAYS_ALLOWED = f"a list of names from {', '.join(FRAME_ARRAYS)}, each at most once, in that order"
_FRAME_ALLOWED = "a .msf file written by millsim run"
_INT64_MAX = 2**63 - 1
#: The name of a file a writer has not finished (millsim writes NAME.millsim.tmp.<pid>, an older millsim
#: NAME.tmp.<pid> and its figures NAME.tmp.png, then renames it): any NAME.tmp.* is never read as the file
#: it will become.
_TEMPORARY_NAME = re.compile(r"\.tmp\.[^/]*$")
#: summary_format 1 had no units: its entries that are counts (the catalogue's, src/observe/measurement_catalogue.cpp).
_LEGACY_COUNTS = frozenset({"particles", "balls", "coal", "flights", "flights_landing", "flights_midair", "flights_total",
                            "power_blocks", "theta_peak_blocks", "steps", "seed", "threads", "escaped", "frames_written",
                            "shell_impacts", "charge_impacts", "profile_samples", "ball_C"})


class MillsimFormatError(ValueError):
    """A file millsim wrote cannot be read: the message names the file and what is wrong."""

    def __init__(self, path: PathLike, what: str, line: Optional[int] = None) -> None:
        self.path = os.fspath(path)
        self.what = what
        self.line = line
        super().__init__(f"{self.path}:{line}: {what}" if line is not None else f"{self.path}: {what}")


# --------------------------------------------------------------------------------------------
# JSON as millsim reads it (nlohmann::json): no NaN/Infinity tokens, booleans are not numbers.


def _reject_constant(token: str) -> Any:
    raise ValueError(f"'{token}' is not JSON (millsim writes an undefined number as null)")


def _parse_json(text: str) -> Any:
    return json.loads(text, parse_constant=_reject_constant)


def _type_name(v: Any) -> str:
    """A JSON value's type in millsim's words (io/json_input.cpp)."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, int):
        return "an integer"
    if isinstance(v, float):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "a list"
    return "an object"


def _wrong_type(path: Path, key: str, v: Any, allowed: str) -> MillsimFormatError:
    return MillsimFormatError(path, f"{key}: wrong type: got {_type_name(v)}; allowed: {allowed}")


def _missing(path: Path, key: str) -> MillsimFormatError:
    return MillsimFormatError(path, f"{key}: missing; allowed: the file as millsim writes it")


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_integer(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _read_file(path: Path, allowed: str) -> bytes:
    """The bytes of a file millsim wrote, by the one rule every reader here follows: a regular file (not a
    directory, FIFO or device: nothing that could block or never end), whose name is not a writer's
    temporary one (``NAME.tmp.<pid>``). A missing file raises FileNotFoundError."""
    if _TEMPORARY_NAME.search(path.name):
        raise MillsimFormatError(path, f"a temporary file (a writer that did not finish, or is still writing); allowed: {allowed}")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise
    except OSError as e:
        raise MillsimFormatError(path, f"cannot be read ({e.strerror}); allowed: {allowed}") from e
    mode = os.fstat(fd).st_mode
    if not stat.S_ISREG(mode):
        os.close(fd)
        kind = "a directory" if stat.S_ISDIR(mode) else "a FIFO" if stat.S_ISFIFO(mode) else "not a regular file"
        raise MillsimFormatError(path, f"cannot be read ({kind}); allowed: {allowed}")
    with os.fdopen(fd, "rb") as f:
        try:
            return f.read()
        except OSError as e:
            raise MillsimFormatError(path, f"cannot be read ({e.strerror}); allowed: {allowed}") from e


def _load_json_file(path: Path, allowed: str) -> Any:
    raw = _read_file(path, allowed)
    try:
        return _parse_json(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as e:
        raise MillsimFormatError(path, f"not valid JSON ({e}); allowed: {allowed}") from e


def _in_dir(path: PathLike, name: str) -> Path:
    """`path` itself, or `path/name` when `path` is a directory."""
    p = Path(path)
    return p / name if p.is_dir() else p


# --------------------------------------------------------------------------------------------
# Frames


def _dataframe(columns: Mapping[str, Any], what: str) -> Any:
    """A pandas.DataFrame of the columns; pandas is imported here only (the module needs numpy alone)."""
    try:
        import pandas
    except ImportError as e:
        raise ImportError(f"{what}.to_dataframe() needs pandas, which is not installed "
                          "(Debian: apt-get install python3-pandas); the columns themselves need only numpy") from e
    return pandas.DataFrame(dict(columns))


@dataclass
class Frame:
    """One particle frame (.msf). Arrays are in the file's particle order (= ids)."""

    path: Path
    step: int
    time_s: float
    dt_s: float
    drum_angle_rad: float
    drum_speed_rad_s: float
    drum_torque_Nm: float
    engine: str
    scene: str
    scene_toml: str
    positions: np.ndarray  # (n, 3) m
    velocities: np.ndarray  # (n, 3) m/s
    omega: np.ndarray  # (n, 3) rad/s
    radius: np.ndarray  # (n,) m
    mass: np.ndarray  # (n,) kg
    species: np.ndarray  # (n,) uint8: 0 ball, 1 coal
    header: dict = field(repr=False, default_factory=dict)
    # The optional arrays (the header's "arrays"; None where the file has none):
    contacts: Optional[np.ndarray] = None  # (n,) uint16: touching neighbours and walls (coordination number)
    contact_force: Optional[np.ndarray] = None  # (n,) N: |vector sum of the contact forces| (gravity excluded)
    normal_force: Optional[np.ndarray] = None  # (n,) N: sum over the contacts of |normal force|
    pressure: Optional[np.ndarray] = None  # (n,) Pa: mean stress -tr(sigma)/3 (Love-Weber), compression positive

    @property
    def particles(self) -> int:
        return int(self.radius.shape[0])

    def __len__(self) -> int:
        return self.particles

    @property
    def ids(self) -> np.ndarray:
        """Particle ids: the index in the file (the same in every frame of a run)."""
        return np.arange(self.particles, dtype=np.int64)

    @property
    def balls(self) -> np.ndarray:
        """Boolean mask of the balls (species 0)."""
        return self.species == 0

    @property
    def mean_normal_force(self) -> Optional[np.ndarray]:
        """(n,) N: the mean normal force of a contact, normal_force / contacts (NaN where a particle touches
        nothing); None when the file lacks either array."""
        if self.normal_force is None or self.contacts is None:
            return None
        c = self.contacts.astype(np.float64)
        return np.divide(self.normal_force, c, out=np.full(c.shape, math.nan), where=c > 0)

    def columns(self) -> dict[str, np.ndarray]:
        """One row per particle, for pandas.DataFrame(frame.columns()); the optional arrays (contacts,
        contact_force_N, normal_force_N, pressure_Pa) where the file has them."""
        p, v, w = self.positions, self.velocities, self.omega
        cols = {
            "id": self.ids,
            "species": self.species,
            "x_m": p[:, 0], "y_m": p[:, 1], "z_m": p[:, 2],
            "vx_m_s": v[:, 0], "vy_m_s": v[:, 1], "vz_m_s": v[:, 2],
            "wx_rad_s": w[:, 0], "wy_rad_s": w[:, 1], "wz_rad_s": w[:, 2],
            "radius_m": self.radius,
            "mass_kg": self.mass,
        }
        for name, (attr, _, _) in FRAME_ARRAYS.items():
            a = getattr(self, attr)
            if a is not None:
                cols[name] = a
        return cols

    def to_dataframe(self) -> Any:
        """The particles as a pandas.DataFrame, one row each (columns()); ImportError naming pandas without it."""
        return _dataframe(self.columns(), "Frame")


def _header_number(path: Path, h: dict, key: str, required: bool, null_ok: bool) -> float:
    """A header number as millsim's reader takes it (optional ones: 0 when absent, NaN for null)."""
    if key not in h:
        if required:
            raise _missing(path, f"header: {key}")
        return 0.0
    v = h[key]
    if v is None and null_ok:
        return math.nan
    if not _is_number(v):
        raise _wrong_type(path, f"header: {key}", v, "a number")
    return float(v)


def _header_string(path: Path, h: dict, key: str) -> str:
    v = h.get(key, "")
    if not isinstance(v, str):
        raise _wrong_type(path, f"header: {key}", v, "a string")
    return v


def _frame_arrays(path: Path, h: dict) -> list[str]:
    """The optional arrays the header lists (its "arrays": none when absent), checked: known names, each at
    most once, in FRAME_ARRAYS's order."""
    if "arrays" not in h:
        return []
    names = h["arrays"]
    if not isinstance(names, list):
        raise _wrong_type(path, "header: arrays", names, _FRAME_ARRAYS_ALLOWED)
    order = list(FRAME_ARRAYS)
    for i, name in enumerate(names):
        if not isinstance(name, str):
            raise MillsimFormatError(
                path, f"header: arrays: wrong type: got a list holding {_type_name(name)} (item {i}); "
                      f"allowed: {_FRAME_ARRAYS_ALLOWED}")
        if name not in FRAME_ARRAYS:
            raise MillsimFormatError(path, f"header: arrays: unknown array '{name}'; allowed: {_FRAME_ARRAYS_ALLOWED}")
        if name in names[:i]:
            raise MillsimFormatError(path, f"header: arrays: '{name}' listed twice; allowed: {_FRAME_ARRAYS_ALLOWED}")
        if i and order.index(name) < order.index(names[i - 1]):
            raise MillsimFormatError(
                path, f"header: arrays: '{name}' after '{names[i - 1]}' (out of order); allowed: {_FRAME_ARRAYS_ALLOWED}")
    return names


def read_frame(path: PathLike) -> Frame:
    """Reads one .msf frame; raises MillsimFormatError naming the file on a bad or truncated one."""
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError(f"{p}: cannot open frame file (no such file); allowed: {_FRAME_ALLOWED}")
    buf = _read_file(p, _FRAME_ALLOWED)
    size = len(buf)
    if size < 8 or buf[:8] != FRAME_MAGIC:
        raise MillsimFormatError(p, f"not a millsim frame file (bad magic); allowed: {_FRAME_ALLOWED}")
    if size < 16:
        raise MillsimFormatError(
            p, f"byte 8: header length missing in a file of {size} bytes; allowed: {_FRAME_ALLOWED}")
    hlen = int.from_bytes(buf[8:16], "little")
    if hlen > size - 16 or hlen > (1 << 28):
        raise MillsimFormatError(
            p, f"byte 8: header length {hlen} does not fit the file of {size} bytes; allowed: {_FRAME_ALLOWED}")
    try:
        h = _parse_json(buf[16:16 + hlen].decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as e:
        raise MillsimFormatError(p, f"byte 16: bad frame header ({e}); allowed: {_FRAME_ALLOWED}") from e
    if not isinstance(h, dict):
        raise _wrong_type(p, "header: (top level)", h, "an object")

    if "particles" not in h:
        raise _missing(p, "header: particles")
    n = h["particles"]
    if not _is_integer(n):
        raise _wrong_type(p, "header: particles", n, "a non-negative integer")
    if not 0 <= n <= (1 << 40):
        what = "negative" if n < 0 else "out of range"
        raise MillsimFormatError(p, f"header: particles: {n} is {what}; allowed: 0 to {1 << 40}")
    arrays = _frame_arrays(p, h)
    per_particle = FRAME_BYTES_PER_PARTICLE + sum(np.dtype(FRAME_ARRAYS[a][1]).itemsize for a in arrays)
    data_bytes = size - 16 - hlen
    if n * per_particle != data_bytes:
        raise MillsimFormatError(
            p, f"header: particles: {n} particles need {n * per_particle} bytes of data, the file holds "
               f"{data_bytes}; allowed: {_FRAME_ALLOWED}")
    if "step" not in h:
        raise _missing(p, "header: step")
    step = h["step"]
    if not _is_integer(step):
        raise _wrong_type(p, "header: step", step, "an integer")
    if not 0 <= step <= _INT64_MAX:
        raise MillsimFormatError(p, f"header: step: {step} is out of range; allowed: 0 to {_INT64_MAX}")
    time_s = _header_number(p, h, "time_s", required=True, null_ok=False)
    drum_angle = _header_number(p, h, "drum_angle_rad", required=True, null_ok=False)
    if not (math.isfinite(time_s) and math.isfinite(drum_angle)):
        raise MillsimFormatError(
            p, "header: (top level): time_s or drum_angle_rad is not finite; allowed: finite numbers")

    start = 16 + hlen
    f8 = np.dtype("<f8")

    def doubles(offset: int, count: int) -> np.ndarray:
        return np.frombuffer(buf, dtype=f8, count=count, offset=start + offset).astype(np.float64)

    positions = doubles(0, 3 * n).reshape(n, 3)
    velocities = doubles(24 * n, 3 * n).reshape(n, 3)
    omega = doubles(48 * n, 3 * n).reshape(n, 3)
    radius_at, mass_at = 72 * n, 80 * n
    radius = doubles(radius_at, n)
    mass = doubles(mass_at, n)
    species = np.frombuffer(buf, dtype=np.uint8, count=n, offset=start + 88 * n).copy()

    finite = np.isfinite(positions).all(axis=1) & np.isfinite(velocities).all(axis=1) & np.isfinite(omega).all(axis=1)
    if not finite.all():
        i = int(np.argmin(finite))
        raise MillsimFormatError(p, f"particle {i}: a position or velocity is not finite; allowed: {_FRAME_ALLOWED}")
    bad = ~((radius > 0) & (radius < 1e3))
    if bad.any():
        i = int(np.argmax(bad))
        raise MillsimFormatError(
            p, f"byte {start + radius_at + 8 * i}: particle {i}: radius {radius[i]:f} m; allowed: 0 < radius < 1000 m")
    bad = ~((mass > 0) & np.isfinite(mass))
    if bad.any():
        i = int(np.argmax(bad))
        raise MillsimFormatError(
            p, f"byte {start + mass_at + 8 * i}: particle {i}: mass {mass[i]:f} kg; allowed: a finite mass > 0 kg")
    bad = species > 1
    if bad.any():
        i = int(np.argmax(bad))
        raise MillsimFormatError(
            p, f"byte {start + 88 * n + i}: particle {i}: bad species {int(species[i])}; allowed: 0 (ball) or 1 (coal)")

    # The optional arrays, after the species bytes in the order listed: contacts (any uint16), the forces and
    # the pressure finite and >= 0.
    optional: dict[str, np.ndarray] = {}
    at = 89 * n
    for name in arrays:
        attr, dtype, unit = FRAME_ARRAYS[name]
        dt = np.dtype(dtype)
        a = np.frombuffer(buf, dtype=dt, count=n, offset=start + at)
        a = a.astype(np.uint16) if dt.kind == "u" else a.astype(np.float64)
        if dt.kind == "f":
            bad = ~(np.isfinite(a) & (a >= 0))
            if bad.any():
                i = int(np.argmax(bad))
                raise MillsimFormatError(
                    p, f"byte {start + at + 8 * i}: particle {i}: {name} {a[i]:f} {unit}; allowed: a finite {name} >= 0 {unit}")
        optional[attr] = a
        at += dt.itemsize * n

    return Frame(
        path=p,
        step=int(step),
        time_s=time_s,
        dt_s=_header_number(p, h, "dt_s", required=False, null_ok=True),
        drum_angle_rad=drum_angle,
        drum_speed_rad_s=_header_number(p, h, "drum_speed_rad_s", required=False, null_ok=True),
        drum_torque_Nm=_header_number(p, h, "drum_torque_Nm", required=False, null_ok=True),
        engine=_header_string(p, h, "engine"),
        scene=_header_string(p, h, "scene"),
        scene_toml=_header_string(p, h, "scene_toml"),
        positions=positions,
        velocities=velocities,
        omega=omega,
        radius=radius,
        mass=mass,
        species=species,
        header=h,
        **optional,
    )


def frame_paths(path_or_dir: PathLike) -> list[Path]:
    """The .msf files of a file, a frames directory or a run directory, in name (= time) order."""
    p = Path(path_or_dir)
    if not p.exists():
        raise FileNotFoundError(
            f"{p}: no such file or directory; allowed: a .msf file, a frames directory or a run directory")
    if p.is_file():
        return [p]
    d = p / "frames" if (p / "frames").is_dir() else p
    return sorted(q for q in d.glob("*.msf") if q.is_file())


def iter_frames(path_or_dir: PathLike) -> Iterator[Frame]:
    """Reads the frames one by one (see frame_paths for what is read)."""
    for q in frame_paths(path_or_dir):
        yield read_frame(q)


def read_frames(path_or_dir: PathLike) -> list[Frame]:
    """All frames of a file, a frames directory or a run directory, in time order."""
    return list(iter_frames(path_or_dir))


def stack_frames(frames: list[Frame]) -> dict[str, np.ndarray]:
    """Frames of one run as arrays over time (T frames of n particles each); the optional arrays (contacts,
    contact_force, normal_force, pressure) where every frame has them."""
    if not frames:
        raise ValueError("stack_frames: no frames")
    n = frames[0].particles
    for f in frames:
        if f.particles != n:
            raise MillsimFormatError(f.path, f"{f.particles} particles; allowed: {n}, as in {frames[0].path}")
    out = {
        "time_s": np.array([f.time_s for f in frames]),
        "step": np.array([f.step for f in frames], dtype=np.int64),
        "drum_angle_rad": np.array([f.drum_angle_rad for f in frames]),
        "positions": np.stack([f.positions for f in frames]),
        "velocities": np.stack([f.velocities for f in frames]),
        "omega": np.stack([f.omega for f in frames]),
    }
    # The optional arrays (T, n), each where every frame has it.
    for attr, _, _ in FRAME_ARRAYS.values():
        if all(getattr(f, attr) is not None for f in frames):
            out[attr] = np.stack([getattr(f, attr) for f in frames])
    return out


_VTK_TYPES = {"Float64": "f8", "Float32": "f4", "Int64": "i8", "Int32": "i4", "UInt8": "u1", "UInt64": "u8", "UInt32": "u4"}


def read_vtp(path: PathLike) -> dict[str, np.ndarray]:
    """A VTK XML PolyData file millsim wrote (ascii arrays, or appended raw ones): "Section/Name" -> array."""
    p = Path(path)
    allowed = "a .vtp file written by millsim run"
    data = _read_file(p, allowed)
    cut = data.find(b"<AppendedData")
    try:
        root = ET.fromstring(data if cut < 0 else data[:cut] + b"</VTKFile>")
    except ET.ParseError as e:
        raise MillsimFormatError(p, f"not VTK XML ({e}); allowed: {allowed}") from e
    if root.tag != "VTKFile" or root.get("type") != "PolyData":
        raise MillsimFormatError(p, f"a {root.tag} of type {root.get('type')}; allowed: {allowed}")
    order = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    header = np.dtype(order + ("u8" if root.get("header_type") == "UInt64" else "u4"))
    base = data.find(b"_", cut) + 1 if cut >= 0 else -1
    out: dict[str, np.ndarray] = {}
    for section in root.iter():
        for a in section.findall("DataArray"):
            name, kind = f"{section.tag}/{a.get('Name')}", a.get("type", "")
            if kind not in _VTK_TYPES:
                raise MillsimFormatError(p, f"{name}: type {kind}; allowed: {', '.join(_VTK_TYPES)}")
            dtype = np.dtype(order + _VTK_TYPES[kind])
            if a.get("format") == "appended":
                at = base + int(a.get("offset", "0"))
                if base <= 0 or at + header.itemsize > len(data):
                    raise MillsimFormatError(p, f"{name}: offset past the end of the file; allowed: {allowed}")
                nbytes = int(np.frombuffer(data, dtype=header, count=1, offset=at)[0])
                if at + header.itemsize + nbytes > len(data):
                    raise MillsimFormatError(p, f"{name}: {nbytes} bytes past the end of the file (truncated); allowed: {allowed}")
                values = np.frombuffer(data, dtype=dtype, count=nbytes // dtype.itemsize, offset=at + header.itemsize).copy()
            else:
                values = np.array((a.text or "").split(), dtype=dtype)
            comps = int(a.get("NumberOfComponents", "1"))
            out[name] = values.reshape(-1, comps) if comps > 1 else values
    return out


# --------------------------------------------------------------------------------------------
# summary.json and manifest.json

_SUMMARY_ALLOWED = "a summary.json written by millsim run"
_MEDIAN_SE_PER_IQR = 1.2533141373155 / 1.3489795003921  # util/stats.h kMedianSePerIqr


@dataclass
class Measurement:
    """One numeric entry of summary.json, with its unit, standard error and samples."""

    name: str
    value: Any  # float (NaN for null), int for counts, np.ndarray (y, z) for pairs
    unit: Optional[str]  # None in summary_format 1
    se: float = math.nan  # same unit as value; NaN: none stated
    samples: int = 0  # 0: not stated


class Summary(dict):
    """summary.json: the dict json.load gives, plus .format, .path and .measurements."""

    def __init__(self, doc: dict, path: Path) -> None:
        super().__init__(doc)
        self.path = path
        self.format: int = 1
        self.measurements: dict[str, Measurement] = {}

    def value(self, name: str) -> Any:
        """The value of a numeric entry (NaN for null); a KeyError when the run did not publish it."""
        return self.measurements[name].value

    def se(self, name: str) -> float:
        m = self.measurements.get(name)
        return m.se if m else math.nan

    def samples(self, name: str) -> int:
        m = self.measurements.get(name)
        return m.samples if m else 0

    def unit(self, name: str) -> Optional[str]:
        m = self.measurements.get(name)
        return m.unit if m else None

    def table(self) -> dict[str, list]:
        """The numeric entries as columns (pairs as two rows name[y], name[z]), for pandas.DataFrame."""
        cols: dict[str, list] = {"name": [], "value": [], "unit": [], "se": [], "samples": []}
        for m in self.measurements.values():
            values = [(m.name, m.value)] if not isinstance(m.value, np.ndarray) else \
                [(m.name + "[y]", m.value[0]), (m.name + "[z]", m.value[1])]
            for name, v in values:
                cols["name"].append(name)
                cols["value"].append(float(v))
                cols["unit"].append(m.unit)
                cols["se"].append(m.se)
                cols["samples"].append(m.samples)
        return cols

    def to_dataframe(self) -> Any:
        """table() as a pandas.DataFrame; ImportError naming pandas without it."""
        return _dataframe(self.table(), "Summary")


def _numeric_value(path: Path, key: str, v: Any) -> Any:
    """A numeric summary value, or None when `v` is not one (text, flag, counts)."""
    if v is None:
        return math.nan
    if _is_integer(v):
        return int(v)
    if _is_number(v):
        return float(v)
    if isinstance(v, list):
        if len(v) != 2 or not all(x is None or _is_number(x) for x in v):
            raise MillsimFormatError(path, f"{key}: a list of {len(v)} values; allowed: a list of two numbers (y, z)")
        return np.array([math.nan if x is None else float(x) for x in v])
    return None


def _check_count(path: Path, key: str, v: Any) -> None:
    """A count (unit "count": particles, flights, steps, ...) is a JSON integer, as millsim reads it."""
    if not _is_integer(v):
        raise _wrong_type(path, key, v, "an integer (a count)")
    if not -_INT64_MAX <= v <= _INT64_MAX:
        raise MillsimFormatError(path, f"{key}: {v} is out of range; allowed: {-_INT64_MAX} to {_INT64_MAX}")


def _derive_legacy_errors(s: Summary) -> None:
    """summary_format 1 kept the errors beside the values (as Measurements::derive_legacy_errors reads them)."""
    def number(name: str) -> float:
        v = s.get(name)
        return float(v) if _is_number(v) else math.nan

    def count(name: str) -> int:
        v = s.get(name)
        return int(v) if _is_integer(v) else 0

    def put(name: str, se: float, n: int) -> None:
        m = s.measurements.get(name)
        if m is not None:
            m.se, m.samples = se, n

    def median_se(iqr: float, n: int) -> float:
        return _MEDIAN_SE_PER_IQR * iqr / math.sqrt(n) if n >= 1 and math.isfinite(iqr) else math.nan

    all_flights = count("flights")
    landing = count("flights_landing") if "flights_landing" in s else all_flights
    put("theta_B_median_deg", median_se(number("theta_B_iqr_deg"), landing), landing)
    put("impact_speed_median_m_s", median_se(number("impact_speed_iqr_m_s"), landing), landing)
    put("detach_theta_median_deg", median_se(number("detach_theta_iqr_deg"), all_flights), all_flights)
    wpm, wpm_se, blocks = number("power_W_per_m"), number("power_W_per_m_stderr"), count("power_blocks")
    put("power_W_per_m", wpm_se, blocks)
    put("power_kW_full_mill", wpm_se * number("power_kW_full_mill") / wpm if wpm != 0 else math.nan, blocks)
    peak_blocks = count("theta_peak_blocks")
    for p in ("shell", "charge", "sensor"):
        put(f"theta_peak_{p}_deg", number(f"theta_peak_{p}_se_deg"), 0 if p == "sensor" else peak_blocks)


def read_summary(dir_or_file: PathLike) -> Summary:
    """summary.json of a run directory (or the file itself), in either layout (summary_format 1 or 2)."""
    path = _in_dir(dir_or_file, "summary.json")
    doc = _load_json_file(path, _SUMMARY_ALLOWED)
    if not isinstance(doc, dict):
        raise _wrong_type(path, "(top level)", doc, "an object")
    s = Summary(doc, path)
    fmt = doc.get("summary_format", 1)
    if not _is_integer(fmt):
        raise _wrong_type(path, "summary_format", fmt, "an integer")
    if not 1 <= fmt <= 1000:
        raise MillsimFormatError(path, f"summary_format: {fmt} is out of range; allowed: 1 to 1000")
    meta = doc.get("measurements")
    if meta is not None and not isinstance(meta, dict):
        raise _wrong_type(path, "measurements", meta, "an object")
    s.format = int(fmt) if "summary_format" in doc else (2 if meta is not None else 1)

    if meta is None:  # format 1: every numeric top-level entry, no units
        for key, v in doc.items():
            if key == "summary_format":
                continue
            if key in _LEGACY_COUNTS:
                _check_count(path, key, v)
            value = _numeric_value(path, key, v)
            if value is not None:
                s.measurements[key] = Measurement(key, value, None)
        _derive_legacy_errors(s)
        return s

    for key, m in meta.items():
        where = f"measurements.{key}"
        if not isinstance(m, dict):
            raise _wrong_type(path, where, m, "an object {unit, se, samples}")
        if key not in doc:
            raise MillsimFormatError(
                path, f"{where}: no value '{key}' at the top level; allowed: the measurement of an entry")
        value = _numeric_value(path, key, doc[key])
        if value is None:
            raise _wrong_type(path, key, doc[key], "a number, null or a list of two numbers (y, z)")
        unit = m.get("unit")
        if unit is not None and not isinstance(unit, str):
            raise _wrong_type(path, f"{where}.unit", unit, "a string")
        if unit == "count":
            _check_count(path, key, doc[key])
        se = m.get("se")
        if se is not None and not _is_number(se):
            raise _wrong_type(path, f"{where}.se", se, "a number or null")
        samples = m.get("samples", 0)
        if not _is_integer(samples):
            raise _wrong_type(path, f"{where}.samples", samples, "an integer")
        if samples < 0:
            raise MillsimFormatError(path, f"{where}.samples: {samples} is negative; allowed: 0 or more")
        s.measurements[key] = Measurement(key, value, unit, math.nan if se is None else float(se), int(samples))
    return s


def read_manifest(dir_or_file: PathLike) -> dict:
    """manifest.json of a run directory (or the file itself), as json.load gives it."""
    path = _in_dir(dir_or_file, "manifest.json")
    doc = _load_json_file(path, "a manifest.json written by millsim run")
    if not isinstance(doc, dict):
        raise _wrong_type(path, "(top level)", doc, "an object")
    return doc


# --------------------------------------------------------------------------------------------
# CSV


class CsvTable(dict):
    """A CSV as columns: name -> numpy array (dict order = header order), with its # comment lines."""

    def __init__(self, path: Path, columns: list[str], data: dict[str, np.ndarray], comments: list[str]) -> None:
        super().__init__(data)
        self.path = path
        self.columns = columns
        self.comments = comments

    @property
    def rows(self) -> int:
        """Rows (len() of the table is its number of columns, as for any dict)."""
        return int(next(iter(self.values())).shape[0]) if self.columns else 0

    def to_dataframe(self) -> Any:
        """The table as a pandas.DataFrame, columns in header order (flights.csv: one row a flight);
        ImportError naming pandas without it."""
        return _dataframe({c: self[c] for c in self.columns}, "CsvTable")


def _column_array(values: list[str]) -> np.ndarray:
    """int64 where every field is an integer, float64 where every field is a number, str otherwise."""
    if not values:
        return np.zeros(0, dtype=np.float64)
    try:
        return np.array([int(v) for v in values], dtype=np.int64)
    except (ValueError, OverflowError):
        pass
    try:
        return np.array([float(v) if v.strip() else math.nan for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


def read_csv(path: PathLike) -> CsvTable:
    """A CSV millsim wrote: the first line that is not a '#' comment (older files) is the header."""
    p = Path(path)
    allowed = "a CSV written by millsim"
    try:
        text = _read_file(p, allowed).decode("utf-8")
    except UnicodeDecodeError as e:
        raise MillsimFormatError(p, f"cannot be read ({e}); allowed: {allowed}") from e
    if text and not text.endswith("\n"):
        # millsim ends every line it writes: a last line without its end was cut (mid-field or mid-row).
        raise MillsimFormatError(
            p, "the last line has no end of line: the file was cut short; allowed: a CSV millsim wrote whole",
            text.count("\n") + 1)
    comments: list[str] = []
    lines: list[tuple[int, str]] = []
    for no, line in enumerate(text.splitlines(), start=1):
        if line.startswith("#"):
            comments.append(line[1:].strip())
        elif line.strip():
            lines.append((no, line))
    if not lines:
        raise MillsimFormatError(p, "no header line; allowed: a CSV written by millsim (a header, then rows)")
    parsed = csv.reader([line for _, line in lines], strict=True)
    try:
        rows = list(parsed)
    except csv.Error as e:
        raise MillsimFormatError(p, f"{e}; allowed: a CSV written by millsim", lines[parsed.line_num - 1][0]) from e
    header = [h.strip() for h in rows[0]]
    if len(set(header)) != len(header) or any(not h for h in header):
        raise MillsimFormatError(
            p, f"header {','.join(header)}: an empty or repeated column name; allowed: one name per column",
            lines[0][0])
    for (no, _), row in zip(lines[1:], rows[1:]):
        if len(row) != len(header):
            raise MillsimFormatError(p, f"{len(row)} fields; allowed: {len(header)} (one per header column)", no)
        if [f.strip() for f in row] == header:
            raise MillsimFormatError(
                p, f"the header line again (two files joined, or two writers); allowed: one header line ({lines[0][0]}), then rows", no)
    body = rows[1:]
    data = {name: _column_array([r[i] for r in body]) for i, name in enumerate(header)}
    return CsvTable(p, header, data, comments)


# --------------------------------------------------------------------------------------------
# A run folder


class _LazyTables(Mapping):
    """CSV stem -> CsvTable, each read on first use."""

    def __init__(self, paths: dict[str, Path]) -> None:
        self._paths = paths
        self._cache: dict[str, CsvTable] = {}

    def __getitem__(self, name: str) -> CsvTable:
        if name not in self._cache:
            if name not in self._paths:
                raise KeyError(f"{name}: no {name}.csv; this run has: {', '.join(self._paths) or 'no CSV'}")
            self._cache[name] = read_csv(self._paths[name])
        return self._cache[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._paths)

    def __len__(self) -> int:
        return len(self._paths)

    def path(self, name: str) -> Path:
        return self._paths[name]


class Run:
    """The outputs of one run folder (millsim run --out DIR), each read on first use."""

    def __init__(self, directory: PathLike) -> None:
        self.path = Path(directory)
        if not self.path.is_dir():
            raise FileNotFoundError(f"{self.path}: not a directory; allowed: the --out directory of millsim run")
        self.tables = _LazyTables({q.stem: q for q in sorted(self.path.glob("*.csv")) if q.is_file()})
        self._summary: Optional[Summary] = None
        self._manifest: Optional[dict] = None
        self._frames: Optional[list[Frame]] = None

    @property
    def summary(self) -> Summary:
        if self._summary is None:
            self._summary = read_summary(self.path)
        return self._summary

    @property
    def manifest(self) -> dict:
        if self._manifest is None:
            self._manifest = read_manifest(self.path)
        return self._manifest

    @property
    def frame_paths(self) -> list[Path]:
        return frame_paths(self.path / "frames") if (self.path / "frames").is_dir() else []

    @property
    def frames(self) -> list[Frame]:
        if self._frames is None:
            self._frames = [read_frame(q) for q in self.frame_paths]
        return self._frames

    def csv(self, name: str) -> CsvTable:
        """A CSV of the run by stem or file name ('timeseries' or 'timeseries.csv')."""
        return self.tables[name[:-4] if name.endswith(".csv") else name]

    def __repr__(self) -> str:
        return f"Run({str(self.path)!r}: {len(self.frame_paths)} frames, CSVs {', '.join(self.tables) or 'none'})"


def load_run(directory: PathLike) -> Run:
    """A run folder's outputs, read lazily (see Run)."""
    return Run(directory)
