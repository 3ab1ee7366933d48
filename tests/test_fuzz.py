"""Hostile and careless input, at random (hypothesis): mutated shipped configs, a mutated real
checkpoint, and random argument lists for every CLI verb.

What must hold: bad input is a ``ValueError`` (API) or exit code 2 (CLI) with one line naming
the file, field or option; no traceback; no file changed on refusal; nothing from a file runs as
code; and every accepted config gives finite commands in [-1, 1]. The CLI cases stop at the point
where the simulation would start (the rollout, fetch, learning and evolve entry points are
replaced by a stub), so they check everything a verb checks before it runs.
"""

import contextlib
import copy
import io
import json
import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

pytest.importorskip("mujoco_menagerie")
pytest.importorskip("cma")

from spinalcpg.cli import main  # noqa: E402
from spinalcpg.cpg.io import load_cpg_config  # noqa: E402
from spinalcpg.cpg.network import SpinalCPG  # noqa: E402
from spinalcpg.evolution import Budget, EvolutionSettings, evolve, make_genome  # noqa: E402
from spinalcpg.presets import (
    preset_path,  # noqa: E402
    resolve_config,  # noqa: E402
)
from test_checkpoint import GO2_PROFILE, CheapBackend  # noqa: E402

PRESET_DIR = preset_path("go2", "trot").parent
SHIPPED = sorted(PRESET_DIR.glob("*.json"))
FUZZ = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                       HealthCheck.too_slow])

JSON_VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=4), st.lists(st.floats(-2, 2), max_size=5), st.dictionaries(st.text(max_size=3),
                                                                                  st.integers(), max_size=2),
)
RAW_TEXT = st.sampled_from(["1" * 5001, "[" * 5000, "\x00", "\ufeff", '"\\ud800"', "1e999", "-", "}"])


def _paths(doc, prefix=()):
    """Every (path of keys/indices) inside ``doc``."""
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


@st.composite
def mutated(draw, doc):
    """``doc`` with one random change: a value replaced, a key deleted or added."""
    doc = copy.deepcopy(doc)
    path = draw(st.sampled_from(_paths(doc)))
    if not path:
        return draw(JSON_VALUES)
    parent = doc
    for key in path[:-1]:
        parent = parent[key]
    op = draw(st.sampled_from(["replace", "delete", "add"]))
    if op == "delete":
        del parent[path[-1]]
    elif op == "add" and isinstance(parent, dict):
        parent[draw(st.text(min_size=1, max_size=5))] = draw(JSON_VALUES)
    else:
        parent[path[-1]] = draw(JSON_VALUES)
    return doc


def _encode(draw, doc) -> bytes:
    """JSON text of ``doc``, sometimes with raw text spliced in or a byte encoding changed."""
    text = json.dumps(doc)
    how = draw(st.sampled_from(["json", "json", "splice", "utf16", "bytes"]))
    if how == "splice":
        at = draw(st.integers(0, len(text)))
        return (text[:at] + draw(RAW_TEXT) + text[at:]).encode("utf-8", "surrogatepass")
    if how == "utf16":
        return text.encode("utf-16")
    if how == "bytes":
        at = draw(st.integers(0, len(text)))
        return text.encode()[:at] + draw(st.binary(min_size=1, max_size=4)) + text.encode()[at:]
    return text.encode()


def _one_line_naming(exc: ValueError, name: str) -> None:
    message = str(exc)
    assert name in message and "\n" not in message, message


@FUZZ
@given(data=st.data())
def test_a_mutated_shipped_config_is_refused_in_one_line_or_gives_commands_in_range(data):
    source = data.draw(st.sampled_from(SHIPPED))
    robot = "dm-quadruped" if source.name.startswith("dm") else "go2"
    raw = _encode(data.draw, data.draw(mutated(json.loads(source.read_text()))))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / source.name
        path.write_bytes(raw)
        try:
            config, _ = load_cpg_config(path)
            resolve_config(robot, None, str(path))
        except ValueError as exc:
            _one_line_naming(exc, str(path))
            assert path.read_bytes() == raw
            return
    cpg = SpinalCPG(12, 3, config)
    rng = np.random.default_rng(0)
    for _ in range(50):
        out = cpg.compute(0.01, *rng.uniform([0, 0.5, 0, -1], [1, 1.5, 1, 1]))
        assert np.all(np.isfinite(out)) and np.all(np.abs(out) <= 1.0)


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    """A real checkpoint after one generation (the cheap fitness of test_checkpoint)."""
    from spinalcpg.cpg.config import SpinalCPGConfig

    folder = tmp_path_factory.mktemp("ckpt")
    genome = make_genome("go2", SpinalCPGConfig(), GO2_PROFILE)
    settings_ = EvolutionSettings("go2", "trot", seconds=1.0, seeds=1, popsize=5, seed=2)
    evolve(settings_, genome, CheapBackend(), folder / "out.json", folder / "ckpt.json", budget=Budget(1),
           progress=False)
    return genome, settings_, json.loads((folder / "ckpt.json").read_text())


@FUZZ
@given(data=st.data())
def test_a_mutated_checkpoint_is_refused_naming_the_field_or_resumes(checkpoint, data):
    genome, settings_, doc = checkpoint
    raw = _encode(data.draw, data.draw(mutated(doc)))
    with tempfile.TemporaryDirectory() as tmp:
        ckpt, out = Path(tmp) / "ckpt.json", Path(tmp) / "out.json"
        ckpt.write_bytes(raw)
        out.write_text("{}")
        try:
            state = evolve(settings_, genome, CheapBackend(), out, ckpt, budget=Budget(2), resume=True,
                           progress=False)
        except ValueError as exc:
            _one_line_naming(exc, str(ckpt))
            assert ckpt.read_bytes() == raw and out.read_text() == "{}"
            assert sorted(os.listdir(tmp)) == ["ckpt.json", "out.json"]
            return
        assert state.generation == 2 and np.isfinite(state.best_fitness)


class Accepted(Exception):  # noqa: N818 -- the outcome, not an error
    """Raised by the stubs where a verb would start simulating: the arguments were accepted."""


def _accept(*args, **kwargs):
    raise Accepted


NUMBERS = ["0", "1", "-1", "2", "0.5", "5", "-3", "1e9", "nan", "inf", "-inf", "abc", "", "0.001", "3,4", "-3,4.5"]
OUTPUTS = ["", "out.json", "out.png", "out.mp4", "out.gif", "x.txt", ".", "sub/", "missing/x.json", "ro/x.png",
           "link.json"]
CONFIGS = ["cfg.json", "binary.json", "missing.json", ".", "deep.json", "bad_profile.json", "kd_true.json"]
COMMON = {"--seed": NUMBERS, "--seconds": NUMBERS, "--perturbation": NUMBERS, "--json": OUTPUTS,
          "--gait": ["trot", "walk", "pace", "gallop", "x", ""], "--config": CONFIGS, "--progress": None}
ROBOT = {"--robot": ["go2", "dm-quadruped", "cat", ""], "--variant": ["handtuned", "nope", ""]}
VERBS = {
    "walk": {**COMMON, **ROBOT, "--steering": NUMBERS, "--seeds": NUMBERS, "--plot": OUTPUTS, "--video": OUTPUTS,
             "--fps": NUMBERS, "--resolution": ["640x480", "1x1", "axb", "", "64x48"],
             "--terrain": ["flat", "boxes:0.06", "rough:0.04", "boxes", "lava", "slope:90", ""], "--kick": NUMBERS,
             "--friction": NUMBERS, "--payload": NUMBERS, "--start": ["upright", "random", "x"],
             "--feedback-delay": NUMBERS, "--reflexes": ["all", "none", "default", "posture,load", "wings", ""],
             "--hold-heading": None, "--speed": NUMBERS, "--gait-every": NUMBERS, "--gait": COMMON["--gait"] + ["auto"],
             "--gait-sequence": ["walk,trot", "trot,canter", "", ",", "pace"]},
    "robustness": {"--robot": ROBOT["--robot"], "--seeds": NUMBERS, "--seconds": NUMBERS, "--ablation": None,
                   "--only": ["flat", "boxes 6 cm", "x", ""], "--workers": NUMBERS, "--csv": OUTPUTS,
                   "--plot": OUTPUTS, "--config": CONFIGS},
    "protocol": {k: COMMON[k] for k in ("--config", "--gait", "--seconds", "--perturbation", "--json")}
    | {"--seeds": NUMBERS},
    "fetch": {**COMMON, **ROBOT, "--ball": NUMBERS, "--no-brake": None, "--plot": OUTPUTS,
              "--reflexes": ["default", "none", "wings"]},
    "learn": {**COMMON, **ROBOT, "--actor": ["snn", "zero", "x", "gait:", "gait:cfg.json"], "--steps": NUMBERS,
              "--plot": OUTPUTS, "--gate": ["probe", "agreement", "x"]},
    "gaits": {"--seconds": NUMBERS, "--seed": NUMBERS, "--perturbation": NUMBERS, "--out": OUTPUTS + ["none"],
              "--json": OUTPUTS, "--variant": ["handtuned", "nope"]},
    "evolve": {**COMMON, "--robot": ROBOT["--robot"], "--out": OUTPUTS, "--checkpoint": OUTPUTS + CONFIGS,
               "--resume": None, "--from-defaults": None, "--generations": NUMBERS, "--popsize": NUMBERS,
               "--sigma": NUMBERS, "--seeds": NUMBERS, "--workers": NUMBERS, "--backend": ["local", "ray", "x"],
               "--address": ["auto", "127.0.0.1:1", "x"], "--w-fall": NUMBERS, "--no-profile": None},
}


def _folder(root: Path) -> None:
    """The files a fuzzed command line may name (configs good and bad, a read-only folder, a link)."""
    shipped = (PRESET_DIR / "go2_trot-handtuned.json").read_text()
    (root / "cfg.json").write_text(shipped)
    (root / "binary.json").write_bytes(b"\xab\x00\xff" * 10)
    (root / "deep.json").write_text("[" * 100_000)
    doc = json.loads(shipped)
    doc["metadata"]["body_profile"]["kp"] = "abc"
    (root / "bad_profile.json").write_text(json.dumps(doc))
    doc["metadata"]["body_profile"] = {**doc["metadata"]["body_profile"], "kp": 150.0, "kd": True}
    (root / "kd_true.json").write_text(json.dumps(doc))
    (root / "sub").mkdir()
    (root / "ro").mkdir()
    (root / "ro").chmod(0o555)
    (root / "target.json").write_text("{}")
    (root / "link.json").symlink_to("target.json")
    (root / "out.png").write_bytes(b"an old picture")


def _snapshot(root: Path) -> dict:
    return {str(p.relative_to(root)): (p.is_symlink(), p.stat().st_mode, p.read_bytes() if p.is_file() else None)
            for p in sorted(root.rglob("*"))}


@st.composite
def command_lines(draw):
    verb = draw(st.sampled_from(sorted(VERBS)))
    options = VERBS[verb]
    chosen = draw(st.lists(st.sampled_from(sorted(options)), max_size=5, unique=True))
    if verb == "fetch" and draw(st.booleans()):
        chosen = ["--ball", *[c for c in chosen if c != "--ball"]]
    argv = [verb]
    for option in chosen:
        values = options[option]
        argv += [option] if values is None else [option, draw(st.sampled_from(values))]
    if draw(st.integers(0, 9)) == 0:
        argv.insert(draw(st.integers(1, len(argv))), draw(st.sampled_from(["--bogus", "-x", "junk", "--"])))
    return argv


@pytest.fixture
def stubbed(monkeypatch):
    """The simulation entry points of every verb replaced by :func:`_accept`; the Go2 model loaded once."""
    import spinalcpg.bodies.go2 as go2
    import spinalcpg.cli.evolve as cli_evolve
    from spinalcpg import parallel as backends

    spec = go2.go2_spec()
    monkeypatch.setattr(go2, "go2_spec", lambda: spec.copy())
    monkeypatch.setattr("spinalcpg.cli.protocol.run_rollout", _accept)
    for module in ("walk", "gaits"):
        monkeypatch.setattr(f"spinalcpg.cli.{module}.run_walk", _accept)
    monkeypatch.setattr("spinalcpg.cli.robustness.robustness_table", _accept)
    monkeypatch.setattr("spinalcpg.cli.fetch.run_fetch", _accept)
    monkeypatch.setattr("spinalcpg.cli.learn.run_learning", _accept)
    monkeypatch.setattr("spinalcpg.viz.video.VideoRecorder", _accept)
    monkeypatch.setattr(cli_evolve, "evolve", _accept)
    monkeypatch.setattr(backends, "RayBackend", _accept)
    monkeypatch.setattr(backends, "LocalBackend", lambda workers: backends.SerialBackend())


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                  HealthCheck.too_slow])
@given(argv=command_lines())
def test_random_command_lines_are_refused_in_one_line_or_accepted_and_change_no_file(stubbed, argv):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        _folder(root)
        before = _snapshot(root)
        err, cwd = io.StringIO(), os.getcwd()
        os.chdir(root)
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                outcome = ("returned", main(argv))
        except SystemExit as exc:
            outcome = ("argparse", exc.code)
        except Accepted:
            outcome = ("accepted", None)
        finally:
            os.chdir(cwd)
        assert _snapshot(root) == before, argv
        (root / "ro").chmod(0o755)
    lines = err.getvalue().strip().splitlines()
    event(f"{argv[0]} {outcome[0]}")
    if outcome[0] == "argparse":  # argparse's usage line, then one error line
        assert outcome[1] == 2 and lines[-1].startswith("spinalcpg") and "error:" in lines[-1], (argv, lines)
    elif outcome[0] == "returned":
        assert outcome[1] == 2 and len(lines) == 1 and lines[0].startswith(f"spinalcpg {argv[0]}: error:"), \
            (argv, lines)
