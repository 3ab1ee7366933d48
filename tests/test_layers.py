"""The package's layers: each package imports only those below it (and itself); library code never imports the CLI."""

import ast
from pathlib import Path

import spinalcpg

#: Layers from the bottom up; a module may import its own package and any package of a lower layer.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("conventions", "params", "atomic", "progress", "parallel"),
    ("cpg",),
    ("bodies",),
    ("scenes",),
    ("brainstem", "reflexes", "actors"),
    ("gating",),
    ("sim",),
    ("presets",),
    ("tasks", "evolution", "learning", "envs", "viz"),
    ("cli",),
)
LEVEL = {name: level for level, names in enumerate(LAYERS) for name in names}
ROOT = Path(spinalcpg.__file__).parent


def _package_of(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if parts[0] == "spinalcpg" and len(parts) > 1 else None


def _imports(path: Path):
    for node in ast.walk(ast.parse(path.read_text())):  # module level and inside functions alike
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module
        elif isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)


def test_every_package_has_a_layer():
    packages = {p.name for p in ROOT.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    modules = {p.stem for p in ROOT.glob("*.py") if p.stem not in ("__init__", "__main__")}
    assert packages | modules == set(LEVEL)


def test_no_package_imports_one_above_it():
    bad = []
    for path in ROOT.rglob("*.py"):
        rel = path.relative_to(ROOT)
        if len(rel.parts) == 1 and rel.stem in ("__init__", "__main__"):
            continue  # the package's facade and entry point sit above every layer
        own = rel.parts[0].removesuffix(".py")
        for module in _imports(path):
            target = _package_of(module)
            if target is not None and target != own and LEVEL[target] >= LEVEL[own]:
                bad.append(f"{rel} imports {module} (layer {LEVEL[target]} >= {LEVEL[own]})")
    assert not bad, "\n".join(bad)


def test_the_check_itself_sees_an_upward_import(tmp_path):
    path = tmp_path / "probe.py"
    path.write_text("def f():\n    from spinalcpg.cli.common import write_json\n")
    assert list(_imports(path)) == ["spinalcpg.cli.common"]
