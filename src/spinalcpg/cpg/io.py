"""Reading and writing ``cpg_config.json`` files: ours and the reference project's.

**Our format** (written by :func:`save_cpg_config`)::

    {"format": "spinalcpg/cpg_config", "version": 1,
     "config": {<every SpinalCPGConfig field>},
     "metadata": {"fitness": ..., "generation": ..., "provenance": {...}, ...}}

Every config field must be present; metadata is free-form JSON.

**The reference project's format** (MH-FLOCKE), recognised by ``base_frequency``.
Every field is used or explicitly refused:

=================== ==================================================================
field               becomes
=================== ==================================================================
base_frequency      ``frequency`` (Hz)
base_amplitude      ``base_amplitude``; ``max_amplitude = 2 x base_amplitude`` (as the
                    reference's loader does)
shoulder_hip_amp    ``hip_amplitude``
elbow_stifle_amp    ``knee_amplitude``
carpus_hock_amp     ``ankle_amplitude``
abduction_amp       ``abd_amplitude``
stance_power        ``stance_power``
swing_power         ``swing_power``
phase_offsets       ``phase_offsets`` (FL, FR, RL, RR order, cycles). Note: the
                    reference's Go2 "trot" [0.5, 0, 0.5, 0] is, in that order, a pace.
knee_phase_shift    ``knee_offset = 2 pi x knee_phase_shift`` (cycles -> rad)
hock_phase_shift    ``ankle_offset = 2 pi x hock_phase_shift``
knee_swing_mult     ``knee_swing_mult`` (the reference silently ignored it)
knee_stance_mult    ``knee_stance_mult`` (the reference silently ignored it)
fitness, generation metadata
skill_weights       metadata; only ``{"walk": w}`` is accepted (spinalcpg has one
                    pattern), any other skill is refused
_comment            metadata
=================== ==================================================================

All physical fields are required, except those added to the format later, which take their
default (neutral) value when absent (:data:`LATER_FIELDS`). Any problem (missing file, bad JSON, unknown
or missing field, wrong type, out-of-range value) raises ``ValueError`` naming
the file and the field.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, fields
from os import PathLike
from pathlib import Path

from spinalcpg.atomic import write_json_atomic
from spinalcpg.cpg.config import SpinalCPGConfig

#: Fields added after the format's first release: absent, they take their default (neutral) value.
LATER_FIELDS: frozenset[str] = frozenset({"steering_amp_relief", "steering_abd_lag"})

FORMAT_NAME = "spinalcpg/cpg_config"
FORMAT_VERSION = 1

_REFERENCE_FIELDS: dict[str, str] = {
    "base_frequency": "frequency",
    "base_amplitude": "base_amplitude",
    "shoulder_hip_amp": "hip_amplitude",
    "elbow_stifle_amp": "knee_amplitude",
    "carpus_hock_amp": "ankle_amplitude",
    "abduction_amp": "abd_amplitude",
    "stance_power": "stance_power",
    "swing_power": "swing_power",
    "phase_offsets": "phase_offsets",
    "knee_phase_shift": "knee_offset",
    "hock_phase_shift": "ankle_offset",
    "knee_swing_mult": "knee_swing_mult",
    "knee_stance_mult": "knee_stance_mult",
}
_REFERENCE_CYCLE_FIELDS = {"knee_phase_shift", "hock_phase_shift"}
_REFERENCE_METADATA = {"fitness", "generation", "skill_weights", "_comment"}


def load_cpg_config(path: str | PathLike) -> tuple[SpinalCPGConfig, dict]:
    """Read a cpg_config.json (either format); return ``(config, metadata)``.

    Raises:
        ValueError: naming the file and the offending field.
    """
    path = Path(path)
    data = read_json(path, "CPG config file")
    if not isinstance(data, dict):
        raise ValueError(f"{path}: the top level must be a JSON object, got {type(data).__name__}")
    if "format" in data:
        return _load_ours(path, data)
    if "base_frequency" in data:
        return _load_reference(path, data)
    raise ValueError(
        f"{path}: field 'format' (spinalcpg) or 'base_frequency' (reference format) is missing"
    )


def read_json(path: str | PathLike, what: str) -> object:
    """The JSON document in ``path`` (UTF-8); ValueError naming the file and what is wrong.

    ``what`` names the kind of file in the message (e.g. ``"CPG config file"``).
    Refused in one line: a missing or unreadable file, bytes that are not UTF-8
    (binary, UTF-16), invalid JSON, nesting too deep for the parser, and integers
    of more digits than Python converts (4300).
    """
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the {what} ({exc.strerror or exc})") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: the {what} is not UTF-8 text (byte {exc.start}); "
                         "it must be a UTF-8 JSON file") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    except RecursionError:
        raise ValueError(f"{path}: not valid JSON for a {what} (nested too deeply)") from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise ValueError(f"{path}: not valid JSON for a {what} ({str(exc).splitlines()[0]})") from None


def save_cpg_config(path: str | PathLike, config: SpinalCPGConfig, metadata: dict | None = None) -> None:
    """Write ``config`` (and JSON-serialisable ``metadata``) atomically in our format.

    The file is written to a temporary file in the same folder, flushed to disk
    and renamed over ``path``, so a reader never sees a half-written file and an
    interrupted write leaves the old file intact.
    """
    if not isinstance(config, SpinalCPGConfig):
        raise ValueError(f"config must be a SpinalCPGConfig, got {type(config).__name__}")
    cfg = asdict(config)
    cfg["phase_offsets"] = list(config.phase_offsets)
    doc = {"format": FORMAT_NAME, "version": FORMAT_VERSION, "config": cfg, "metadata": metadata or {}}
    write_json_atomic(path, doc)


def _load_ours(path: Path, data: dict) -> tuple[SpinalCPGConfig, dict]:
    if data.get("format") != FORMAT_NAME:
        raise ValueError(f"{path}: field 'format' must be {FORMAT_NAME!r}, got {data.get('format')!r}")
    if data.get("version") != FORMAT_VERSION:
        raise ValueError(f"{path}: field 'version' must be {FORMAT_VERSION}, got {data.get('version')!r}")
    unknown = set(data) - {"format", "version", "config", "metadata"}
    if unknown:
        raise ValueError(f"{path}: unknown field {sorted(unknown)[0]!r}")
    cfg = data.get("config")
    if not isinstance(cfg, dict):
        raise ValueError(f"{path}: field 'config' must be an object")
    metadata = data.get("metadata", {})
    if not isinstance(metadata, dict):
        raise ValueError(f"{path}: field 'metadata' must be an object")
    names = [f.name for f in fields(SpinalCPGConfig)]
    for key in cfg:
        if key not in names:
            raise ValueError(f"{path}: unknown field 'config.{key}'")
    for name in names:
        if name not in cfg:
            if name in LATER_FIELDS:
                continue
            raise ValueError(f"{path}: field 'config.{name}' is missing")
        _check_type(path, f"config.{name}", cfg[name], name)
    return _build(path, cfg, "config."), metadata


def _load_reference(path: Path, data: dict) -> tuple[SpinalCPGConfig, dict]:
    for key in data:
        if key not in _REFERENCE_FIELDS and key not in _REFERENCE_METADATA:
            raise ValueError(f"{path}: unknown field {key!r}")
    kwargs: dict[str, object] = {}
    for ref_name, name in _REFERENCE_FIELDS.items():
        if ref_name not in data:
            raise ValueError(f"{path}: field {ref_name!r} is missing")
        value = data[ref_name]
        _check_type(path, ref_name, value, name)
        kwargs[name] = 2.0 * math.pi * value if ref_name in _REFERENCE_CYCLE_FIELDS else value
    kwargs["max_amplitude"] = 2.0 * kwargs["base_amplitude"]
    metadata = {key: data[key] for key in _REFERENCE_METADATA if key in data}
    _check_reference_metadata(path, metadata)
    metadata["source_format"] = "mh-flocke"
    return _build(path, kwargs, "", field_names=_reverse_reference()), metadata


def _check_reference_metadata(path: Path, metadata: dict) -> None:
    for key in ("fitness",):
        if key in metadata and not _is_number(metadata[key]):
            raise ValueError(f"{path}: field {key!r} must be a number, got {metadata[key]!r}")
    if "generation" in metadata and not (
        isinstance(metadata["generation"], int) and not isinstance(metadata["generation"], bool)
    ):
        raise ValueError(f"{path}: field 'generation' must be an integer, got {metadata['generation']!r}")
    weights = metadata.get("skill_weights", {"walk": 1.0})
    if not isinstance(weights, dict) or set(weights) - {"walk"} or not all(
        _is_number(v) for v in weights.values()
    ):
        raise ValueError(
            f"{path}: field 'skill_weights' is refused: spinalcpg has a single pattern, so only "
            f"{{'walk': <number>}} is accepted, got {weights!r}"
        )
    if "_comment" in metadata and not isinstance(metadata["_comment"], str):
        raise ValueError(f"{path}: field '_comment' must be a string")


def _reverse_reference() -> dict[str, str]:
    reverse = {v: k for k, v in _REFERENCE_FIELDS.items()}
    reverse["max_amplitude"] = "base_amplitude"
    return reverse


def _build(path: Path, kwargs: dict, prefix: str, field_names: dict[str, str] | None = None):
    """Construct the config, re-raising its ValueError with the file and file field named."""
    try:
        return SpinalCPGConfig(**kwargs)
    except ValueError as exc:
        msg = str(exc)
        name = msg.split(" ", 1)[0]
        shown = (field_names or {}).get(name, name)
        raise ValueError(f"{path}: field {prefix + shown!r}: {msg}") from None


def _check_type(path: Path, shown: str, value: object, name: str) -> None:
    if name == "phase_offsets":
        if not (isinstance(value, list) and all(_is_number(v) for v in value)):
            raise ValueError(f"{path}: field {shown!r} must be a list of numbers, got {value!r}")
        return
    spec = {f.name: f for f in fields(SpinalCPGConfig)}[name]
    if spec.metadata["integer"]:
        if not (isinstance(value, int) and not isinstance(value, bool)):
            raise ValueError(f"{path}: field {shown!r} must be an integer, got {value!r}")
    elif not _is_number(value):
        raise ValueError(f"{path}: field {shown!r} must be a number, got {value!r}")


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)
