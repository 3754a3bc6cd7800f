"""Parameter sweeps: many independent runs of one scene, on any ``concurrent.futures`` executor.

Contract
--------
:func:`sweep` takes a base :class:`~phasefront.scenes.Scene` and a *grid* that maps dotted scene
keys (``"walls.friction"``, ``"ram.velocity"``, ``"material.energy.p_f"``) to lists of values.
The points are the Cartesian product of the lists in :func:`itertools.product` order (the first
key varies slowest). Every point's scene is built and validated before anything is launched, so a
bad key or value raises :class:`~phasefront.errors.SceneError` (naming the key) at once.

Runs go to an executor as *plain data*: the scene as TOML text in, a record of numpy arrays,
numbers and strings out (:func:`run_record`), rebuilt into a :class:`~phasefront.result.Result`
by :func:`result_from_record`. The same function runs every point whichever executor is used
(serially in this process, a :class:`~concurrent.futures.ProcessPoolExecutor`, or dask's
``Client.get_executor()``), so the histories are bit-identical; only ``runtime`` and ``profile``
differ.

:func:`sweep_table` gathers one row per run (the grid values read back from each run's scene,
``lam_L``, ``lam_H``, ``p_t``, ``plateau_pressure``, ``final_alpha``,
``transmitted_pressure_ratio``, ``runtime``, ``stop_reason``) as numpy columns;
:func:`write_sweep_csv` writes it atomically and :func:`sweep_dataframe` gives a pandas
DataFrame when pandas is installed.

Energy-only maps do not need runs: :func:`maxwell_map` builds one energy whose parameters are
arrays over a grid and makes a single vectorised :func:`~phasefront.maxwell` call.

Importing this module loads numpy only (no dask, no pandas, no matplotlib).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import itertools
import math
import sys
import tomllib
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import Executor, Future, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from .errors import SceneError

if TYPE_CHECKING:  # pragma: no cover
    from .common_tangent import MaxwellResult
    from .energy import Energy
    from .result import Result
    from .scenes import Scene

__all__ = [
    "sweep", "SweepResults", "sweep_points", "run_record", "result_from_record", "sweep_table",
    "sweep_dataframe", "write_sweep_csv", "TABLE_COLUMNS", "maxwell_map", "MaxwellMap",
    "point_directory_name",
]

#: Columns of :func:`sweep_table` after the grid keys, in order.
TABLE_COLUMNS: tuple[str, ...] = (
    "lam_L", "lam_H", "p_t", "plateau_pressure", "final_alpha", "transmitted_pressure_ratio",
    "runtime", "stop_reason",
)

#: Name of the summary table written into a sweep directory.
SUMMARY_CSV = "summary.csv"


class SweepResults(list):  # type: ignore[type-arg]
    """The list of :class:`~phasefront.result.Result` returned by :func:`sweep`.

    A plain ``list`` in grid order that also remembers the grid (``grid``: key → tuple of
    values), so :func:`sweep_table` knows which scene keys to tabulate.
    """

    def __init__(self, results: Iterable[Result], grid: Mapping[str, Sequence[Any]]) -> None:
        super().__init__(results)
        self.grid: dict[str, tuple[Any, ...]] = {k: tuple(v) for k, v in grid.items()}


# -- grid validation ---------------------------------------------------------------------------
def _plain(value: Any, key: str) -> Any:
    """A grid value as a TOML-writable Python value (numpy scalars unwrapped)."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, float) and not math.isfinite(value):
        raise SceneError(key, f"grid values must be finite, got {value!r}")
    return value


def _check_grid(base: Scene, grid: Mapping[str, Any]) -> dict[str, list[Any]]:
    """Normalised grid (key → list of plain values); raises SceneError naming the key."""
    if not isinstance(grid, Mapping):
        raise SceneError("", f"a sweep grid must map dotted scene keys to lists of values, "
                         f"got {type(grid).__name__}")
    table = base.to_dict()
    out: dict[str, list[Any]] = {}
    for key, values in grid.items():
        if not isinstance(key, str) or not key:
            raise SceneError(str(key), "grid keys must be dotted scene keys such as 'walls.friction'")
        if isinstance(values, (str, bytes, Mapping)) or not isinstance(values, (Sequence, np.ndarray)):
            raise SceneError(key, f"grid values must be a list, got {values!r}")
        values = [_plain(v, key) for v in values]
        if not values:
            raise SceneError(key, "the grid gives no values (an empty list)")
        parts = key.split(".")
        node: Any = table
        for depth, part in enumerate(parts[:-1]):
            if isinstance(node, dict) and part in node:
                node = node[part]
            elif depth == 0:
                node = None  # Scene.replace names the allowed sections
                break
            else:
                node = {}
            if not isinstance(node, dict):
                where = ".".join(parts[:depth + 1])
                raise SceneError(key, f"{where} is a value, not a table: cannot set {key}")
        out[key] = values
    return out


def sweep_points(base_scene: Scene, grid: Mapping[str, Sequence[Any]]) -> list[tuple[dict[str, Any], Scene]]:
    """The points of a sweep: ``(values, scene)`` pairs in :func:`itertools.product` order.

    Parameters
    ----------
    base_scene
        The scene every point starts from.
    grid
        Dotted scene key → non-empty list of values; the first key varies slowest.

    Returns
    -------
    list of (dict, Scene)
        The dotted values of each point and its validated scene.

    Raises
    ------
    SceneError
        Unknown key, empty or non-list values, or a value the scene rejects (the message names
        the key); also what :func:`phasefront.scenes.validate_physics` rejects, where it exists
        (checks against the energy's Maxwell data, such as the stroke).
    """
    from . import scenes
    from .common_tangent.cache import memo

    checked = _check_grid(base_scene, grid)
    keys = list(checked)
    preflight = getattr(scenes, "validate_physics", None)
    points = []
    # one Maxwell construction per distinct energy, not two per point (the checks need it;
    # a built-in energy is found again by its parameters: a 1000-point sweep over friction
    # and speed spent 24 s here, before any run started)
    with memo():
        for combo in itertools.product(*checked.values()):
            values = dict(zip(keys, combo))
            scene = base_scene.replace(values) if values else base_scene
            scene.to_dict()  # it must be writable: workers receive TOML text
            if preflight is not None:
                preflight(scene)
            points.append((values, scene))
    return points


# -- one run as plain data ---------------------------------------------------------------------
#: Number fields of a MaxwellResult carried by a record (its energy comes from the scene).
_MAXWELL_FIELDS = ("lam_L", "lam_H", "p_t", "lam_spinodal_L", "lam_spinodal_H", "p_spinodal_L",
                   "p_spinodal_H", "min_d2phi", "converged", "iterations", "within")


def run_record(scene_toml: str, directory: str | None = None) -> dict[str, Any]:
    """Run the scene given as TOML text and return the run as plain data.

    This is what every executor runs for every point. The record holds only numpy arrays,
    numbers, strings, lists and dicts (no phasefront objects), so any pickler and any worker
    can carry it; :func:`result_from_record` turns it back into a
    :class:`~phasefront.result.Result`.

    Parameters
    ----------
    scene_toml
        The scene, as written by :meth:`Scene.to_toml`.
    directory
        Run directory (``pf.run(..., directory=...)``), on the worker's file system.

    Returns
    -------
    dict
        One entry per field of :class:`~phasefront.result.Result`, with ``scene`` as its TOML
        text, ``snapshots`` as ``(time, fields)`` pairs, ``maxwell`` as the numbers of the
        MaxwellResult (or ``None``), ``directory`` as a string; the other fields as they are.
    """
    from .scenes import Scene
    from .simulate import run

    scene = Scene.from_dict(tomllib.loads(scene_toml))
    result = run(scene, progress=False, directory=directory)
    record: dict[str, Any] = {}
    for f in dataclasses.fields(result):
        value = getattr(result, f.name)
        if f.name == "scene":
            value = scene_toml
        elif f.name == "snapshots":
            value = [(float(s.time), {k: np.asarray(v) for k, v in s.fields.items()})
                     for s in value]
        elif f.name == "maxwell":
            value = None if value is None else {k: getattr(value, k) for k in _MAXWELL_FIELDS}
        elif f.name == "directory":
            value = None if value is None else str(value)
        record[f.name] = value
    return record


def result_from_record(record: Mapping[str, Any], scene: Scene | None = None) -> Result:
    """Rebuild the :class:`~phasefront.result.Result` of a :func:`run_record`.

    Parameters
    ----------
    record
        The plain-data record.
    scene
        The run's scene if already at hand (otherwise parsed from ``record["scene"]``); its
        energy becomes ``Result.maxwell.energy``.
    """
    from .common_tangent import MaxwellResult
    from .result import Result, Snapshot
    from .scenes import Scene

    values = dict(record)
    if scene is None:
        scene = Scene.from_dict(tomllib.loads(values["scene"]))
    values["scene"] = scene
    values["snapshots"] = [Snapshot(time=t, fields=dict(f)) for t, f in values["snapshots"]]
    mx = values.get("maxwell")
    values["maxwell"] = None if mx is None else MaxwellResult(energy=scene.material.energy, **mx)
    if values.get("directory") is not None:
        values["directory"] = Path(values["directory"])
    return Result(**values)


def point_directory_name(index: int, count: int) -> str:
    """``point_000`` … : zero-padded to at least 3 digits, more for sweeps of ≥ 1000 points."""
    width = max(3, len(str(max(count - 1, 0))))
    return f"point_{index:0{width}d}"


def _progress_bar(total: int, show: bool | None) -> Any:
    """A tqdm bar over runs, or ``None`` (not a terminal, or tqdm missing)."""
    if show is None:
        show = sys.stderr.isatty()
    if not show:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="run", desc="sweep")


# -- the sweep ---------------------------------------------------------------------------------
def recorded_scene(scene: Scene) -> Scene:
    """``scene`` itself when its energy has a scene-file form; otherwise the scene with the
    energy sampled into a ``tabulated`` one (:func:`phasefront.scenes.record.record_scene`:
    Maxwell data within 1e-6 relative), with a :class:`UserWarning` saying so. Workers receive
    scenes as TOML text, so a :class:`~phasefront.energy.Custom` energy (numpy code) is swept
    through its recorded table, as a run directory records it."""
    import tomllib
    import warnings

    from .scenes import Scene
    from .scenes.record import record_scene

    try:
        scene.material.energy.to_dict()
        return scene
    except TypeError:
        pass
    record = record_scene(scene)
    warnings.warn(f"{record.warning}; every point of the sweep runs that energy",
                  UserWarning, stacklevel=3)
    return Scene.from_dict(tomllib.loads(record.text))


def sweep(base_scene: Scene | Mapping[str, Any], grid: Mapping[str, Sequence[Any]],
          executor: Executor | None = None, directory: str | Path | None = None,
          progress: bool | None = None) -> SweepResults:
    """Run a scene at every point of a parameter grid.

    Parameters
    ----------
    base_scene
        The scene (or a dict for :meth:`Scene.from_dict`) that every point modifies.
    grid
        Dotted scene key → list of values, e.g. ``{"walls.friction": [0, 0.1, 0.3],
        "ram.velocity": [1e-4, 2e-4]}``. Points in :func:`itertools.product` order (first key
        slowest). An empty grid runs the base scene once.
    executor
        Any :class:`concurrent.futures.Executor`: ``None`` runs serially in this process; a
        :class:`~concurrent.futures.ProcessPoolExecutor` uses local cores; dask's
        ``Client(address).get_executor()`` a cluster. Whichever is used, results are the same.
    directory
        If given, point *i* runs in ``directory/point_iii/`` (its ``scene.toml``,
        ``history.csv``, ``summary.json``, ...) and ``directory/summary.csv`` holds
        :func:`sweep_table`. Workers write there themselves: on a cluster it must be a shared
        file system.
    progress
        A progress bar over runs (tqdm); ``None``: only when stderr is a terminal.

    Returns
    -------
    SweepResults
        A list of :class:`~phasefront.result.Result` in grid order, each with its ``scene``;
        ``.grid`` holds the grid.

    An energy without a scene-file form (a :class:`~phasefront.energy.Custom`) is swept through
    its sampled ``tabulated`` record (:func:`recorded_scene`, with a warning); the results'
    scenes hold that record.

    Raises
    ------
    SceneError
        For a bad grid (unknown key, empty list, invalid value), before any run starts.
    Exception
        Whatever a run raises (e.g. :class:`~phasefront.NoTransformation` for a convex energy);
        pending runs are cancelled and a note names the point.
    """
    from .scenes import Scene

    if isinstance(base_scene, Mapping):
        base_scene = Scene.from_dict(dict(base_scene))
    base_scene = recorded_scene(base_scene)
    points = sweep_points(base_scene, grid)
    texts = [scene.to_toml() for _, scene in points]
    outdir = Path(directory) if directory is not None else None
    dirs: list[str | None] = [None] * len(points)
    if outdir is not None:
        outdir.mkdir(parents=True, exist_ok=True)
        dirs = [str(outdir / point_directory_name(i, len(points))) for i in range(len(points))]
    bar = _progress_bar(len(points), progress)
    records: list[dict[str, Any] | None] = [None] * len(points)
    try:
        if executor is None:
            for i, (text, d) in enumerate(zip(texts, dirs)):
                records[i] = _guarded(run_record, i, points[i][0], text, d)
                if bar is not None:
                    bar.update(1)
        else:
            futures: dict[Future[dict[str, Any]], int] = {
                executor.submit(run_record, text, d): i for i, (text, d) in enumerate(zip(texts, dirs))}
            try:
                for fut in as_completed(futures):
                    i = futures[fut]
                    records[i] = _guarded(fut.result, i, points[i][0])
                    if bar is not None:
                        bar.update(1)
            except BaseException:
                for fut in futures:
                    fut.cancel()
                raise
    finally:
        if bar is not None:
            bar.close()
    plain_grid = {k: [_plain(v, k) for v in values] for k, values in grid.items()}
    results = SweepResults((result_from_record(rec, scene)  # type: ignore[arg-type]
                            for rec, (_, scene) in zip(records, points)), plain_grid)
    if outdir is not None:
        write_sweep_csv(outdir / SUMMARY_CSV, sweep_table(results))
    return results


def _guarded(call: Callable[..., dict[str, Any]], index: int, values: dict[str, Any],
             *args: Any) -> dict[str, Any]:
    """``call(*args)``, adding a note that names the sweep point to any exception."""
    try:
        return call(*args)
    except Exception as exc:
        exc.add_note(f"in sweep point {index}: {values}")
        raise


# -- tables ------------------------------------------------------------------------------------
def _lookup(table: Mapping[str, Any], key: str) -> Any:
    node: Any = table
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return None
        node = node[part]
    return node


def _flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in table.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            out.update(_flatten(v, name + "."))
        else:
            out[name] = v
    return out


def _varying_keys(scenes: Sequence[Mapping[str, Any]]) -> list[str]:
    flat = [_flatten(s) for s in scenes]
    keys: list[str] = []
    for f in flat:
        keys.extend(k for k in f if k not in keys)
    return [k for k in keys if len({repr(f.get(k)) for f in flat}) > 1]


def _column(values: list[Any]) -> NDArray[Any]:
    """Floats when every value is a number (``None`` → NaN), else strings."""
    if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in values):
        return np.array([np.nan if v is None else float(v) for v in values], dtype=np.float64)
    return np.array(["" if v is None else str(v) for v in values], dtype=str)


def sweep_table(results: Sequence[Result], keys: Sequence[str] | None = None) -> dict[str, NDArray[Any]]:
    """One row per run: the grid values, then :data:`TABLE_COLUMNS`.

    Parameters
    ----------
    results
        Results of a sweep (or any runs).
    keys
        Dotted scene keys to tabulate first, read from each run's scene. Default: the grid of a
        :class:`SweepResults`, else every key whose value differs between the runs.

    Returns
    -------
    dict of str to ndarray
        Columns of equal length ``len(results)``: floats (Pa for pressures, s for ``runtime``;
        NaN where a run has no Maxwell data or never reached a plateau) and strings
        (``stop_reason``, non-numeric grid values).
    """
    scene_tables = [r.scene.to_dict() for r in results]
    if keys is None:
        keys = list(results.grid) if isinstance(results, SweepResults) else _varying_keys(scene_tables)
    table: dict[str, NDArray[Any]] = {}
    for key in keys:
        if key in TABLE_COLUMNS:
            raise ValueError(f"grid key {key!r} clashes with a result column")
        table[key] = _column([_lookup(t, key) for t in scene_tables])
    rows: dict[str, list[Any]] = {c: [] for c in TABLE_COLUMNS}
    for r in results:
        s = r.summary() if r.maxwell is not None else _summary_without_maxwell(r)
        for c in TABLE_COLUMNS:
            rows[c].append(s.get(c))
    for c in TABLE_COLUMNS:
        table[c] = _column(rows[c]) if c != "stop_reason" else np.array(rows[c], dtype=str)
    return table


def _summary_without_maxwell(r: Result) -> dict[str, Any]:
    h = r.history
    ram = float(h["ram_pressure"][-1])
    return {"lam_L": None, "lam_H": None, "p_t": None, "plateau_pressure": r.plateau_pressure(),
            "final_alpha": float(h["alpha"][-1]),
            "transmitted_pressure_ratio": float(h["bottom_pressure"][-1] / ram) if ram else None,
            "runtime": r.runtime, "stop_reason": r.stop_reason}


def _csv_text(table: Mapping[str, NDArray[Any]]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    names = list(table)
    writer.writerow(names)
    n = len(next(iter(table.values()))) if table else 0
    for i in range(n):
        row = []
        for name in names:
            v = table[name][i]
            row.append(repr(float(v)) if isinstance(v, (float, np.floating)) else str(v))
        writer.writerow(row)
    return buf.getvalue()


def write_sweep_csv(path: str | Path, table: Mapping[str, NDArray[Any]]) -> Path:
    """Write a :func:`sweep_table` as CSV, atomically (floats round-trip exactly; NaN as ``nan``).

    Parameters
    ----------
    path
        Destination file.
    table
        Columns of equal length.

    Returns
    -------
    Path
        ``path``.
    """
    from .io.atomic import atomic_write_text

    lengths = {len(v) for v in table.values()}
    if len(lengths) > 1:
        raise ValueError(f"table columns have different lengths {sorted(lengths)}")
    return atomic_write_text(Path(path), _csv_text(table))


def sweep_dataframe(results: Sequence[Result], keys: Sequence[str] | None = None) -> Any:
    """:func:`sweep_table` as a pandas DataFrame (one row per run).

    Raises
    ------
    ImportError
        When pandas is not installed (use :func:`sweep_table` instead).
    """
    try:
        import pandas as pd
    except ImportError:
        raise ImportError("sweep_dataframe needs pandas (pip install pandas); "
                          "sweep_table(results) gives the same columns as numpy arrays") from None
    return pd.DataFrame(sweep_table(results, keys))


# -- energy-only maps --------------------------------------------------------------------------
@dataclass(frozen=True)
class MaxwellMap:
    """The Maxwell construction over a grid of energy parameters (one vectorised call).

    Attributes
    ----------
    names
        Parameter names, one per grid axis.
    axes
        The values along each axis (1D arrays).
    lam_L, lam_H, p_t, p_spinodal_L, p_spinodal_H, converged
        Arrays of shape ``tuple(len(a) for a in axes)`` (``indexing="ij"``: axis *k* is
        parameter *k*); pressures in Pa; NaN (and ``converged = False``) where the energy has no
        transformation.
    result
        The batch :class:`~phasefront.MaxwellResult`.
    """

    names: tuple[str, ...]
    axes: tuple[NDArray[np.float64], ...]
    lam_L: NDArray[np.float64]
    lam_H: NDArray[np.float64]
    p_t: NDArray[np.float64]
    p_spinodal_L: NDArray[np.float64]
    p_spinodal_H: NDArray[np.float64]
    converged: NDArray[np.bool_]
    result: MaxwellResult

    @property
    def shape(self) -> tuple[int, ...]:
        """Grid shape."""
        return tuple(len(a) for a in self.axes)

    def __getitem__(self, name: str) -> NDArray[Any]:
        """A map by name (``"p_t"``) or a parameter's values broadcast over the grid."""
        if name in self.names:
            k = self.names.index(name)
            return np.meshgrid(*self.axes, indexing="ij")[k]
        if name in ("lam_L", "lam_H", "p_t", "p_spinodal_L", "p_spinodal_H", "converged"):
            return np.asarray(getattr(self, name))
        raise KeyError(f"{name!r}: not a map; available: {', '.join(self.names)}, lam_L, lam_H, "
                       "p_t, p_spinodal_L, p_spinodal_H, converged")


def _energy_class(energy: type[Energy] | Mapping[str, Any]) -> tuple[type[Energy], dict[str, Any]]:
    from .energy import MODELS, Energy

    if isinstance(energy, type) and issubclass(energy, Energy):
        return energy, {}
    if isinstance(energy, Mapping):
        params = dict(energy)
        name = params.pop("model", None)
        if name not in MODELS:
            raise SceneError("model", f"unknown or missing energy model {name!r}; allowed: "
                             f"{', '.join(sorted(MODELS))}")
        return MODELS[name], params
    raise TypeError(f"maxwell_map takes an Energy class or a table {{'model': ...}}, got {energy!r}")


def maxwell_map(energy: type[Energy] | Mapping[str, Any], grid: Mapping[str, Sequence[float]], *,
                within: tuple[float, float] | None = None, samples: int | None = None,
                convex: Literal["raise", "nan"] = "nan") -> MaxwellMap:
    """λ_L, λ_H and p_t of an energy family over a grid of its parameters, in one
    vectorised :func:`~phasefront.maxwell` call.

    Parameters
    ----------
    energy
        An energy class (``pf.energy.RingBuckling``) or a table ``{"model": "ring_buckling",
        **fixed_parameters}``.
    grid
        Parameter name → 1D values, usually two of them (``{"p_f": ..., "W_b": ...}``); the map
        has shape ``(len(v1), len(v2), ...)``.
    within, samples
        Passed to :func:`~phasefront.maxwell`.
    convex
        ``"nan"`` (default): grid points without a transformation give NaN; ``"raise"``: they
        raise :class:`~phasefront.NoTransformation`.

    Returns
    -------
    MaxwellMap

    Raises
    ------
    SceneError
        A grid key is not a parameter of the family, or a list is empty.
    """
    import dataclasses

    from .common_tangent import maxwell

    cls, fixed = _energy_class(energy)
    accepted = [f.name for f in dataclasses.fields(cls)] if dataclasses.is_dataclass(cls) else []
    if not grid:
        raise SceneError("", "maxwell_map needs at least one parameter in the grid")
    for key in [*fixed, *grid]:
        if key not in accepted:
            raise SceneError(key, f"unknown parameter of {cls.__name__}; allowed: {', '.join(accepted)}")
    both = sorted(set(fixed) & set(grid))
    if both:
        raise SceneError(both[0], "given both as a fixed parameter and in the grid")
    names = tuple(grid)
    axes = []
    for key in names:
        values = np.asarray(grid[key], dtype=np.float64)
        if values.ndim != 1 or values.size == 0:
            raise SceneError(key, f"needs a non-empty 1D list of values, got shape {values.shape}")
        if not np.all(np.isfinite(values)):
            raise SceneError(key, "values must be finite")
        axes.append(values)
    n = len(axes)
    params = {k: v for k, v in fixed.items()}
    for k, (key, values) in enumerate(zip(names, axes)):
        shape = [1] * n
        shape[k] = values.size
        params[key] = values.reshape(shape)
    try:
        batch = cls(**params)
    except (TypeError, ValueError) as exc:
        raise SceneError(names[0] if n == 1 else ",".join(names), str(exc)) from exc
    shape = tuple(a.size for a in axes)
    r = maxwell(batch, within=within, samples=samples, convex=convex)

    def full(v: Any) -> NDArray[Any]:
        return np.broadcast_to(np.asarray(v), shape).copy()

    return MaxwellMap(names=names, axes=tuple(axes), lam_L=full(r.lam_L), lam_H=full(r.lam_H),
                      p_t=full(r.p_t), p_spinodal_L=full(r.p_spinodal_L),
                      p_spinodal_H=full(r.p_spinodal_H), converged=full(r.converged), result=r)
