"""The layout of the Python front end: the physics modules know nothing of
figures, consoles or commands; the figures nothing of commands; only the command line calls the
commands. Checked on the import statements of each module."""

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "python" / "railcorr"
FRONT = {"cli", "report"}
"""The modules that may draw or print: the command line and the report."""
PHYSICS = sorted(p.stem for p in PKG.glob("*.py") if p.stem not in FRONT)
"""Every other module of the package: the physics, the scenario, the results, the summaries."""


def imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
            out.update(f"{node.module}.{a.name}" for a in node.names)
    return out


def _uses(names: set[str], prefixes: tuple[str, ...]) -> list[str]:
    return sorted(n for n in names if n.startswith(prefixes))


@pytest.mark.parametrize("module", PHYSICS)
def test_physics_modules_import_no_plotting_console_or_command(module):
    found = _uses(
        imports(PKG / f"{module}.py"),
        ("matplotlib", "railcorr.plots", "railcorr.commands", "railcorr.report", "rich", "typer"),
    )
    assert found == [], f"{module}.py imports {found}"


@pytest.mark.parametrize("path", sorted((PKG / "plots").glob("*.py")), ids=lambda p: p.name)
def test_figures_import_no_command_or_console(path):
    found = _uses(imports(path), ("railcorr.commands", "railcorr.cli", "rich", "typer"))
    assert found == [], f"plots/{path.name} imports {found}"


def test_only_the_command_line_calls_the_commands():
    for path in PKG.rglob("*.py"):
        if path.name == "cli.py" or path.parent.name == "commands":
            continue
        found = _uses(imports(path), ("railcorr.commands",))
        assert found == [], f"{path.relative_to(PKG)} imports {found}"
    assert not list(PKG.glob("*_plots.py")) and not (PKG / "plotting.py").exists()
