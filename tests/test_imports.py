"""The import structure: no cycles, a simulator that stands alone, heavy libraries loaded only where used.

The graph is read from the source (every ``import`` statement, also inside functions), so an
import done lazily to dodge a cycle still counts as an edge.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("hfo_sim", "learners", "advising", "scripted_keeper")


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for path in (ROOT / pkg).rglob("*.py"):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = path
    return out


MODULES = _modules()


def _resolve(module: str, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module
    is_package = MODULES[module].name == "__init__.py"
    base = module.split(".")
    base = base if is_package else base[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def import_graph() -> dict[str, set[str]]:
    """module -> the project modules it imports (``from pkg import mod`` is an edge to ``pkg.mod``)."""
    graph = {}
    for name, path in MODULES.items():
        edges = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                src = _resolve(name, node)
                targets = [f"{src}.{a.name}" if f"{src}.{a.name}" in MODULES else src for a in node.names]
            else:
                continue
            edges.update(t for t in targets if t in MODULES and t != name)
        graph[name] = edges
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_graph_reader_sees_lazy_imports_and_finds_a_cycle():
    assert "hfo_sim.game" in import_graph()["hfo_sim.envs.common"]          # imported inside a function
    assert "learners.agents" in import_graph()["learners.persistence"]
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_the_import_graph_has_no_cycle():
    assert cycles(import_graph()) == []


def _loaded_after(code: str) -> set[str]:
    """Top-level names (and hfo_sim / learners / advising submodules) in sys.modules after running ``code``."""
    probe = code + "\nimport sys\nprint(' '.join(sorted(sys.modules)))\n"
    proc = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return set(proc.stdout.split())


def test_import_scripted_keeper_loads_no_gymnasium():
    loaded = _loaded_after("import scripted_keeper\nscripted_keeper.load_keeper('line')")
    assert not {"gymnasium", "pettingzoo", "numba", "learners", "advising"} & loaded
    assert not any(m.startswith("hfo_sim.experiment") for m in loaded)


TOOLKIT = ("hfo_sim.experiment", "hfo_sim.train", "hfo_sim.report", "hfo_sim.domains", "hfo_sim.bench",
           "hfo_sim.benchmarks", "learners", "advising")


@pytest.mark.parametrize("code", [
    "from hfo_sim.game import HFOGame\ng = HFOGame(seed=0)\ng.reset(0)\ng.step([0] * len(g.deciders()))",
    "import gymnasium, hfo_sim\ne = gymnasium.make('hfo_sim/HFO-v0')\ne.reset(seed=0)\ne.step(0)",
    "from hfo_sim.envs import hfo_v0, predator_prey_v0, spread_v0\n"
    "for m in (hfo_v0, predator_prey_v0, spread_v0):\n    e = m.env()\n    e.reset(seed=0)",
    "from hfo_sim.grid import predator_prey, spread\nimport tempfile, os\n"
    "d = tempfile.mkdtemp()\ne = spread.parallel_env(record=os.path.join(d, 'x.rrd'))\ne.reset(seed=0)\n"
    "e.step({a: 0 for a in e.agents})\ne.close()",
])
def test_the_simulator_side_imports_nothing_of_the_experiment_toolkit(code):
    loaded = _loaded_after(code)
    assert not [m for m in loaded if m.startswith(TOOLKIT)], sorted(m for m in loaded if m.startswith(TOOLKIT))


def test_heavy_libraries_load_only_where_used():
    loaded = _loaded_after("import hfo_sim, hfo_sim.train, hfo_sim.report, hfo_sim.replay, hfo_sim.bench, "
                           "hfo_sim.experiment.sweep, hfo_sim.recording, scripted_keeper.evaluate")
    assert not {"scipy", "matplotlib", "rerun", "tqdm", "ray", "numba"} & loaded
