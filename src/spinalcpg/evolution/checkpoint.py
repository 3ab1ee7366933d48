"""The evolve checkpoint: settings, progress and the CMA-ES state, as plain JSON numbers.

Nothing in a checkpoint is code: the CMA-ES state is the numbers listed in
:data:`CMA_FIELDS` (mean, step size, covariance and its eigendecomposition,
evolution paths, recombination weights, counters, the short fitness histories
cma's termination criteria read) and the state of numpy's global Mersenne
Twister, from which cma samples. Resuming builds a fresh
``cma.CMAEvolutionStrategy`` with the run's settings (what cma derives from
them: learning rates, bounds, options) and sets these numbers into it, so the
resumed run samples and updates exactly as the uninterrupted one would. The
numbers are cma's internal attributes: a checkpoint resumes with the cma
version that wrote it (it records it).

Every field is checked (type, shape, range, consistency with the run's settings)
before anything runs; a bad one is a ``ValueError`` naming the file and the field.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import cma
import numpy as np

from spinalcpg.cpg.io import read_json

CHECKPOINT_FORMAT = "spinalcpg/evolve-checkpoint"
#: Version 2: plain numbers. Version 1 held a pickle and is refused.
CHECKPOINT_VERSION = 2
#: Longest list a checkpoint may hold (fitness histories, history rows).
MAX_LIST = 100_000

#: (JSON name under ``cma``, attribute of ``CMAEvolutionStrategy``, kind). Kinds: ``vector``
#: (n numbers), ``positive_vector``, ``matrix`` (n x n), ``covariance`` (symmetric positive
#: definite n x n), ``orthogonal`` (n x n), ``number``, ``positive``, ``count`` (integer >= 0),
#: ``numbers`` (any length), ``population`` (popsize numbers), ``directions`` (up to popsize
#: n-vectors), ``indices`` (integers in [0, popsize), absent (null) without mirrored sampling).
CMA_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("mean", "mean", "vector"),
    ("mean_old", "mean_old", "vector"),
    ("sigma", "sigma", "positive"),
    ("covariance", "sm.C", "covariance"),
    ("eigenvectors", "sm.B", "orthogonal"),
    ("eigenvalues_sqrt", "sm.D", "positive_vector"),
    ("path_covariance", "pc", "vector"),
    ("path_sigma", "adapt_sigma.ps", "vector"),
    ("weights", "sp.weights", "population"),
    ("iterations", "countiter", "count"),
    ("evaluations", "countevals", "count"),
    ("sampler_updates", "sm.count_tell", "count"),
    ("eigen_updates", "sm.count_eigen", "count"),
    ("eigen_last_update", "sm.last_update", "count"),
    ("injection_directions", "pop_injection_directions", "directions"),
    ("selective_mirrors", "_indices_of_selective_mirrors", "indices"),
    ("f_current", "fit.fit", "population"),
    ("f_sorted", "fit.fvals", "population"),
    ("f_history", "fit.hist", "numbers"),
    ("f_history_best", "fit.histbest", "numbers"),
    ("f_history_median", "fit.histmedian", "numbers"),
    ("f_median0", "fit.median0", "number"),
    ("f_median_min", "fit.median_min", "number"),
    ("f_median_previous", "fit.median_previous", "number"),
    ("f_median_got_worse", "fit.median_got_worse", "count"),
    ("f_flat_iterations", "fit.flatfit_iterations", "count"),
    ("best_x", "best.x", "vector"),
    ("best_x_geno", "best.x_geno", "vector"),
    ("best_f", "best.f", "number"),
    ("best_evaluations", "best.evals", "count"),
    ("tolx_count", "_stoptolxstagnation.count", "count"),
    ("tolx_count_x", "_stoptolxstagnation.count_x", "count"),
    ("tolx_x", "_stoptolxstagnation.x", "vector"),
)
_OPTIONAL = {"selective_mirrors", "tolx_x"}
#: numpy's MT19937 state: 624 32-bit words and a position in [0, 624].
MT_WORDS = 624


@dataclass
class RunState:
    """Progress of a run (what the checkpoint stores besides cma's state).

    Attributes:
        generation: generations done, >= 1 in a checkpoint.
        genomes, rollouts: evaluated so far (genomes = generation x popsize).
        elapsed_s: wall time of the run so far (s), >= 0.
        best_fitness: best mean fitness so far (m/s units); best_x: its normalised genome
            (n numbers in [0, 1]); best_generation: when it was found, in [1, generation].
        best_metrics: its mean rollout metrics (numbers or null by name), or None.
        history: one row per generation (``generation``, ``best``, ``mean``, ``sigma``, ``elapsed_s``).
        stop: the termination criteria that ended the run (name -> value).
    """

    generation: int = 0
    genomes: int = 0
    rollouts: int = 0
    elapsed_s: float = 0.0
    best_fitness: float = -math.inf
    best_x: list[float] | None = None
    best_generation: int = 0
    best_metrics: dict | None = None
    history: list[dict] = dataclasses.field(default_factory=list)
    stop: dict = dataclasses.field(default_factory=dict)


def checkpoint_doc(identity: dict, es: cma.CMAEvolutionStrategy, state: RunState) -> dict:
    """The checkpoint of ``es`` and ``state`` as a JSON document (plain numbers only)."""
    return {"format": CHECKPOINT_FORMAT, "version": CHECKPOINT_VERSION, "cma_version": cma.__version__,
            **identity, "state": dataclasses.asdict(state), "cma": export_cma(es),
            "random_state": _export_random()}


def export_cma(es: cma.CMAEvolutionStrategy) -> dict:
    """The :data:`CMA_FIELDS` of ``es`` as JSON numbers (None where cma has not made one yet)."""
    out = {}
    for name, attr, _ in CMA_FIELDS:
        value = _get(es, attr)
        if isinstance(value, range):
            value = list(value)
        out[name] = None if value is None else np.asarray(value).tolist()
    return out


def read_checkpoint(path: Path, identity: dict, n: int, popsize: int) -> tuple[dict, dict, RunState]:
    """Check the checkpoint at ``path`` completely; return (cma fields, random state, run state).

    Args:
        path: the checkpoint file.
        identity: what it must match (settings, genes, base config and profile).
        n: genome size. popsize: CMA-ES population size.

    Raises:
        ValueError: ``"<path>: field '<name>' ..."``, for the first field that is missing,
            unknown, of the wrong type, shape or range, or inconsistent with the others.
    """
    doc = read_json(path, "evolve checkpoint")
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: not an evolve checkpoint (the top level must be a JSON object, "
                         f"got {type(doc).__name__})")
    if doc.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{path}: field 'format' must be {CHECKPOINT_FORMAT!r}, got {_show(doc.get('format'))}")
    if doc.get("version") != CHECKPOINT_VERSION:
        raise ValueError(f"{path}: field 'version' must be {CHECKPOINT_VERSION} (checkpoints of version 1 "
                         f"held pickled state and are not read; start a new run), got {_show(doc.get('version'))}")
    expected = {"format", "version", "cma_version", *identity, "state", "cma", "random_state"}
    for key in doc:
        if key not in expected:
            raise ValueError(f"{path}: unknown field {_show(key)}")
    for key in sorted(expected):
        if key not in doc:
            raise ValueError(f"{path}: field {key!r} is missing")
    if doc["cma_version"] != cma.__version__:
        raise ValueError(f"{path}: field 'cma_version' is {_show(doc['cma_version'])}, but cma "
                         f"{cma.__version__} is installed: resume with the version that wrote it")
    for key, value in identity.items():
        if doc[key] != value:
            raise ValueError(f"{path}: field {key!r}: the checkpoint was written with other {key}; "
                             f"run with the same options or without --resume")
    state = _check_state(path, doc["state"], n, popsize)
    fields = _check_cma(path, doc["cma"], n, popsize)
    if fields["iterations"] != state.generation or fields["evaluations"] != state.genomes:
        raise ValueError(f"{path}: field 'cma.iterations' / 'cma.evaluations' ({fields['iterations']}, "
                         f"{fields['evaluations']}) must equal 'state.generation' / 'state.genomes' "
                         f"({state.generation}, {state.genomes})")
    return fields, _check_random(path, doc["random_state"]), state


def restore_cma(es: cma.CMAEvolutionStrategy, fields: dict, random_state: dict) -> None:
    """Set checked ``fields`` (from :func:`read_checkpoint`) into a fresh ``es`` made with the
    run's settings, and numpy's global generator to ``random_state``."""
    from cma.utilities.utils import ElapsedWCTime

    for name, attr, kind in CMA_FIELDS:
        value = fields[name]
        if value is None:
            continue
        if attr == "sp.weights":
            es.sp.weights[:] = [float(w) for w in value]
            es.sp.weights.finalized = True  # cma finalises the negative weights in its first tell
            continue
        _set(es, attr, _as_cma(value, kind))
    es.timer = ElapsedWCTime()  # cma makes its timer in the first ask
    np.random.set_state(("MT19937", np.array(random_state["key"], dtype=np.uint32), random_state["pos"],
                         random_state["has_gauss"], random_state["cached_gaussian"]))


def _as_cma(value, kind: str):
    if kind in ("count",):
        return int(value)
    if kind in ("number", "positive"):
        return np.float64(value)
    if kind in ("numbers", "population", "indices"):
        return list(value)
    if kind == "directions":
        return [np.array(v, dtype=float) for v in value]
    return np.array(value, dtype=float)


def _export_random() -> dict:
    name, key, pos, has_gauss, cached = np.random.get_state()
    return {"key": [int(k) for k in key], "pos": int(pos), "has_gauss": int(has_gauss),
            "cached_gaussian": float(cached)}


def _check_random(path: Path, doc: object) -> dict:
    where = "random_state"
    _need_object(path, where, doc, {"key", "pos", "has_gauss", "cached_gaussian"})
    key = doc["key"]
    if not (isinstance(key, list) and len(key) == MT_WORDS and all(_is_int(k) and 0 <= k < 2**32 for k in key)):
        raise ValueError(f"{path}: field '{where}.key' must be {MT_WORDS} integers in [0, 2^32), got {_show(key)}")
    if not any(key):
        raise ValueError(f"{path}: field '{where}.key' must not be all zeros (not a Mersenne Twister state)")
    _need_int(path, f"{where}.pos", doc["pos"], 0, MT_WORDS)
    _need_int(path, f"{where}.has_gauss", doc["has_gauss"], 0, 1)
    _need_number(path, f"{where}.cached_gaussian", doc["cached_gaussian"])
    return doc


def _check_state(path: Path, doc: object, n: int, popsize: int) -> RunState:
    where = "state"
    _need_object(path, where, doc, {f.name for f in dataclasses.fields(RunState)})
    generation = _need_int(path, f"{where}.generation", doc["generation"], 1, MAX_LIST)
    genomes = _need_int(path, f"{where}.genomes", doc["genomes"], generation * popsize, generation * popsize)
    _need_int(path, f"{where}.rollouts", doc["rollouts"], genomes, genomes * MAX_LIST)
    _need_number(path, f"{where}.elapsed_s", doc["elapsed_s"], low=0.0)
    _need_number(path, f"{where}.best_fitness", doc["best_fitness"])
    best_x = doc["best_x"]
    if not (isinstance(best_x, list) and len(best_x) == n and all(_is_number(v) and 0 <= v <= 1 for v in best_x)):
        raise ValueError(f"{path}: field '{where}.best_x' must be {n} numbers in [0, 1] (one per gene), "
                         f"got {_show(best_x)}")
    _need_int(path, f"{where}.best_generation", doc["best_generation"], 1, generation)
    metrics = doc["best_metrics"]
    if metrics is not None and not (isinstance(metrics, dict) and all(
            isinstance(k, str) and (v is None or _is_number(v)) for k, v in metrics.items())):
        raise ValueError(f"{path}: field '{where}.best_metrics' must be null or an object of numbers, "
                         f"got {_show(metrics)}")
    history = doc["history"]
    if not isinstance(history, list) or len(history) != generation:
        raise ValueError(f"{path}: field '{where}.history' must be a list of {generation} rows (one per "
                         f"generation), got {_show(history)}")
    for i, row in enumerate(history):
        _need_object(path, f"{where}.history[{i}]", row, {"generation", "best", "mean", "sigma", "elapsed_s"})
        _need_int(path, f"{where}.history[{i}].generation", row["generation"], i + 1, i + 1)
        for key in ("best", "mean", "sigma", "elapsed_s"):
            _need_number(path, f"{where}.history[{i}].{key}", row[key])
    stop = doc["stop"]
    if not (isinstance(stop, dict) and all(isinstance(v, (int, float, str)) and not isinstance(v, bool)
                                           for v in stop.values())):
        raise ValueError(f"{path}: field '{where}.stop' must be an object of numbers or strings, got {_show(stop)}")
    return RunState(**doc)


def _check_cma(path: Path, doc: object, n: int, popsize: int) -> dict:
    _need_object(path, "cma", doc, {name for name, _, _ in CMA_FIELDS})
    for name, _, kind in CMA_FIELDS:
        value = doc[name]
        if value is None and name in _OPTIONAL:
            continue
        _check_kind(path, f"cma.{name}", value, kind, n, popsize)
    return doc


def _check_kind(path: Path, where: str, value: object, kind: str, n: int, popsize: int) -> None:
    if kind == "count":
        _need_int(path, where, value, 0, 2**53)
    elif kind in ("number", "positive"):
        _need_number(path, where, value, low=0.0 if kind == "positive" else None, open_low=kind == "positive")
    elif kind in ("numbers", "population"):
        size = popsize if kind == "population" else None
        if not (isinstance(value, list) and len(value) <= MAX_LIST and (size is None or len(value) == size)
                and all(_is_number(v) for v in value)):
            what = f"{size} numbers" if size else "a list of numbers"
            raise ValueError(f"{path}: field {where!r} must be {what}, got {_show(value)}")
    elif kind == "indices":
        if not (isinstance(value, list) and len(value) <= popsize and all(_is_int(v) and 0 <= v < popsize
                                                                           for v in value)):
            raise ValueError(f"{path}: field {where!r} must be null or up to {popsize} integers in "
                             f"[0, {popsize}), got {_show(value)}")
    elif kind == "directions":
        if not (isinstance(value, list) and len(value) <= popsize and all(_is_vector(v, n) for v in value)):
            raise ValueError(f"{path}: field {where!r} must be up to {popsize} lists of {n} numbers, "
                             f"got {_show(value)}")
    elif kind in ("vector", "positive_vector"):
        if not _is_vector(value, n) or (kind == "positive_vector" and min(value) <= 0):
            what = "positive numbers" if kind == "positive_vector" else "numbers"
            raise ValueError(f"{path}: field {where!r} must be {n} finite {what}, got {_show(value)}")
    else:
        _check_matrix(path, where, value, kind, n)


def _check_matrix(path: Path, where: str, value: object, kind: str, n: int) -> None:
    if not (isinstance(value, list) and len(value) == n and all(_is_vector(row, n) for row in value)):
        raise ValueError(f"{path}: field {where!r} must be {n} lists of {n} finite numbers, got {_show(value)}")
    m = np.array(value, dtype=float)
    if kind == "covariance":
        try:
            np.linalg.cholesky(m)
            ok = np.allclose(m, m.T, rtol=1e-12, atol=0.0)
        except np.linalg.LinAlgError:
            ok = False
        if not ok:
            raise ValueError(f"{path}: field {where!r} must be a symmetric positive-definite matrix")
    elif kind == "orthogonal" and not np.allclose(m @ m.T, np.eye(n), atol=1e-8):
        raise ValueError(f"{path}: field {where!r} must be an orthogonal matrix (the covariance's eigenvectors)")


def _need_object(path: Path, where: str, doc: object, keys: set[str]) -> None:
    if not isinstance(doc, dict):
        raise ValueError(f"{path}: field {where!r} must be an object, got {_show(doc)}")
    for key in doc:
        if key not in keys:
            raise ValueError(f"{path}: unknown field {where + '.' + str(key)!r}")
    for key in sorted(keys):
        if key not in doc:
            raise ValueError(f"{path}: field {where + '.' + key!r} is missing")


def _need_int(path: Path, where: str, value: object, low: int, high: int) -> int:
    if not (_is_int(value) and low <= value <= high):
        raise ValueError(f"{path}: field {where!r} must be an integer in [{low}, {high}], got {_show(value)}")
    return value


def _need_number(path: Path, where: str, value: object, low: float | None = None, open_low: bool = False) -> None:
    ok = _is_number(value) and (low is None or (value > low if open_low else value >= low))
    if not ok:
        bound = "" if low is None else f" {'>' if open_low else '>='} {low:g}"
        raise ValueError(f"{path}: field {where!r} must be a finite number{bound}, got {_show(value)}")


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: object) -> bool:
    """A finite JSON number that converts to a float exactly enough (integers below 2^53 in size)."""
    if isinstance(value, bool):
        return False
    if isinstance(value, int):
        return abs(value) < 2**53
    return isinstance(value, float) and math.isfinite(value)


def _is_vector(value: object, n: int) -> bool:
    return isinstance(value, list) and len(value) == n and all(_is_number(v) for v in value)


def _show(value: object, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[:limit] + "..."


def _get(obj, attr: str):
    for part in attr.split("."):
        obj = getattr(obj, part, None)
    return obj


def _set(obj, attr: str, value) -> None:
    *head, last = attr.split(".")
    for part in head:
        obj = getattr(obj, part)
    setattr(obj, last, value)
