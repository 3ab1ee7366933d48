"""Shared fixtures."""

import os

import pytest


@pytest.fixture(scope="module")
def go2_model():
    """The compiled menagerie Go2 (skips when it is unavailable and MENAGERIE_ROOT is unset)."""
    pytest.importorskip("mujoco_menagerie")
    from spinalcpg.bodies.go2 import go2_spec

    try:
        return go2_spec().compile()
    except RuntimeError as exc:
        if not os.environ.get("MENAGERIE_ROOT"):
            pytest.skip(f"Go2 model unavailable and MENAGERIE_ROOT unset: {exc}")
        raise
