"""The gait repertoire: every shipped gait makes its own footfalls, the speed chooses the gait,
and a gait sequence changes gait without a fall."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("mujoco_menagerie")

from spinalcpg.cli import main  # noqa: E402
from spinalcpg.cpg.gaits import GAITS  # noqa: E402
from spinalcpg.presets import build, default_config, gait_repertoire, shipped_presets  # noqa: E402
from spinalcpg.sim.conditions import Conditions, run_walk  # noqa: E402
from spinalcpg.sim.footfalls import footfall_lags, lag_error, period_from_phases  # noqa: E402

#: Largest footfall-lag error of one 6 s run (cycles). The issue's 0.1 is benchmarks/bench_gaits.py's, on the
#: lags averaged over seeds 0-9 x 20 s; one short run's lags scatter more (the Ant's gallop: 0.09-0.31 over
#: seeds 0-3 in 6 s), so a short run asks for the gait's own order, nearer than any other named gait's.
MAX_SHORT_RUN_LAG_ERROR = 0.15
#: Forward speed a 6 s run must average, its start included (m/s; the issue's 0.5 m/s over 20 s is
#: benchmarks/bench_gaits.py's).
MIN_SHORT_RUN_SPEED_MPS = 0.3
SHIPPED_GAITS = [(robot, gait) for robot, gait, variant in shipped_presets() if variant is None]


@pytest.mark.parametrize(("robot", "gait"), SHIPPED_GAITS)
def test_every_shipped_gait_walks_in_its_own_footfall_order(robot, gait):
    body, cpg, _ = build(robot, gait)
    result = run_walk(body, cpg, Conditions(), 6.0, seed=0, record=True)
    trace = result.trace
    lags = footfall_lags(trace.time_s, trace.foot_contacts, period_from_phases(trace.time_s, trace.phases))
    assert result.falls == 0 and result.mean_forward_speed_mps > MIN_SHORT_RUN_SPEED_MPS
    errors = {name: lag_error(lags, offsets) for name, offsets in GAITS.items()}
    assert errors[gait] <= MAX_SHORT_RUN_LAG_ERROR, f"{robot} {gait}: footfall lags {np.round(lags, 2)}"
    assert min(errors, key=errors.get) == gait, f"{robot} {gait}: nearest gait {min(errors, key=errors.get)}"


def test_the_go2_repertoire_shares_the_trots_body_and_the_speed_picks_the_gait():
    body, _, _ = build("go2", "trot")
    repertoire = gait_repertoire("go2", body.standing_height)
    _, trot_meta = default_config("go2", "trot")
    for gait in repertoire.configs:
        assert default_config("go2", gait)[1]["body_profile"] == trot_meta["body_profile"]
    ladder = repertoire.ladder
    assert ladder.gaits[0] == "walk" and ladder.choose(0.3) == "walk"
    top = repertoire.maps[ladder.gaits[-1]].top_speed_mps
    assert ladder.choose(0.95 * top) != "walk"


def test_gait_auto_walks_slowly_and_trots_fast(tmp_path):
    for speed, gait in ((0.3, "walk"), (2.0, "trot")):
        out = tmp_path / f"auto{speed}.json"
        assert main(["walk", "--gait", "auto", "--speed", str(speed), "--seconds", "8", "--settle", "4",
                     "--json", str(out)]) == 0
        doc = json.loads(out.read_text())
        assert doc["falls"] == 0 and doc["gaits"] == [gait]
        assert abs(doc["steady_speed_mps"] - speed) <= max(0.1 * speed, 0.05)


def test_a_gait_sequence_changes_gait_without_a_fall(tmp_path):
    out = tmp_path / "seq.json"
    assert main(["walk", "--gait-sequence", "walk,trot,pace", "--gait-every", "3", "--seconds", "9",
                 "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["falls"] == 0 and doc["gaits"] == ["walk", "trot", "pace"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--gait", "auto"], "give --speed"),
        (["--gait-sequence", "walk,canter"], "--gait-sequence must be gaits"),
        (["--gait-sequence", "walk,trot", "--gait", "trot"], "drop --gait"),
        (["--gait-sequence", "walk,trot", "--gait-every", "0"], "--gait-every"),
    ],
)
def test_bad_gait_options_are_refused_naming_the_option(args, message, capsys):
    assert main(["walk", "--seconds", "1", *args]) == 2
    assert message in capsys.readouterr().err

