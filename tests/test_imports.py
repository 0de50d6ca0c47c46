"""The import graph of models/ and pipeline/: no circle, and no stage importing another stage.

Every module is parsed (not imported) and every import statement in it counts, at the top level and inside
functions: an import inside a function is still a dependency, only a later one. A stage is a module with an app
entry (a Hydra main, or the DVC stage pipeline.inputs); stages share code through models/ and the pipeline's
helpers (cli, cache, study, cells, figures, document, assumptions, render_*, report_figures, gsa), never
through each other.
"""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("models", "pipeline")
STAGES = ("simulate", "matrix", "anova", "identify", "trends", "sensitivity", "validate_neck", "validate_sled", "report",
          "inputs")


def modules(root: Path, packages=PACKAGES) -> dict:
    """Dotted module name -> file, for every module of the packages (a package's __init__ by its own name)."""
    out = {}
    for pkg in packages:
        for f in sorted((root / pkg).glob("*.py")):
            out[pkg if f.stem == "__init__" else f"{pkg}.{f.stem}"] = f
    return out


def imports(name: str, path: Path, known) -> set:
    """The project modules `name` imports anywhere in its file (relative or absolute; `from pkg import mod`
    counts mod)."""
    package = name if path.stem == "__init__" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                parts = parts[:len(parts) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            else:
                base = node.module
            targets = [base] + [f"{base}.{a.name}" for a in node.names]
        else:
            continue
        for t in targets:
            # `from . import a` names the package as well as its module a: the package (its __init__, which
            # imports no module of its own) is not counted as a target
            if t in known and t != name and t not in PACKAGES:
                found.add(t)
    return found


def graph(root: Path, packages=PACKAGES) -> dict:
    mods = modules(root, packages)
    return {m: imports(m, f, mods) for m, f in mods.items()}


def circles(g: dict) -> list[list[str]]:
    """Every strongly connected set of two or more modules (Tarjan), each as one closed path through it."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(g[v]):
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
                found.append(_path(g, set(comp)))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return found


def _path(g, comp) -> list[str]:
    """A closed path through a strongly connected set, from its first module back to it (for the message)."""
    start = min(comp)
    prev, todo = {start: None}, [start]
    while todo:  # breadth first inside the set, until an edge returns to start
        v = todo.pop(0)
        for w in sorted(g[v] & comp):
            if w == start:
                path = [v]
                while prev[path[-1]] is not None:
                    path.append(prev[path[-1]])
                return [start] + path[::-1][1:] + [start]
            if w not in prev:
                prev[w] = v
                todo.append(w)
    return sorted(comp)


def stage_imports(g: dict) -> list[tuple[str, str]]:
    stages = {f"pipeline.{s}" for s in STAGES}
    return sorted((m, d) for m in g if m in stages for d in g[m] if d in stages)


def test_every_stage_is_a_module():
    mods = modules(ROOT)
    assert [s for s in STAGES if f"pipeline.{s}" not in mods] == []


@pytest.mark.parametrize("package", ["models", "pipeline"])
def test_no_import_circle(package):
    found = [c for c in circles(graph(ROOT)) if c[0].partition(".")[0] == package]
    assert found == [], "import circle(s): " + "; ".join(" -> ".join(c) for c in found)


def test_no_stage_imports_another_stage():
    found = stage_imports(graph(ROOT))
    assert found == [], "stage imports a stage: " + "; ".join(f"{a} -> {b}" for a, b in found)


def test_the_walk_sees_circles_and_stage_imports(tmp_path):
    """The checks fail where they should: a circle through a function-level relative import, a circle of
    three, `from pkg import mod`, and one stage importing another."""
    (tmp_path / "models").mkdir()
    (tmp_path / "pipeline").mkdir()
    files = {
        "models/__init__.py": "",
        "models/a.py": "from .b import X\n",
        "models/b.py": "def f():\n    from . import a\n",
        "models/c.py": "import models.d\n",
        "models/d.py": "from models import e\n",
        "models/e.py": "def g():\n    from .c import Y\n",
        "models/leaf.py": "import numpy\n",
        "pipeline/__init__.py": "",
        "pipeline/matrix.py": "from models import leaf\n",
        "pipeline/report.py": "def h():\n    from pipeline.matrix import run_cells\n",
    }
    for rel, text in files.items():
        (tmp_path / rel).write_text(text)
    g = graph(tmp_path)
    assert g["models.a"] == {"models.b"} and g["models.b"] == {"models.a"}
    assert sorted(sorted(c) for c in circles(g)) == [["models.a", "models.a", "models.b"],
                                                      ["models.c", "models.c", "models.d", "models.e"]]
    assert stage_imports(g) == [("pipeline.report", "pipeline.matrix")]
    assert circles({"x": {"y"}, "y": set()}) == []


def test_every_dvc_stage_depends_on_the_pipeline_modules_it_imports():
    """A stage's module and every pipeline module it reaches through imports are deps of its DVC stage (directly,
    or through the sled_inputs digest), so that DVC reruns it when the code that makes its outputs changes.
    pipeline/cli.py, the command-line frame (parsing, prechecks, refusals), is left out: it makes no output."""
    import yaml

    g = graph(ROOT)
    dvc = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    missing = []
    for name, st in dvc.items():
        module = st["cmd"].split()[2]
        reached, todo = {module}, [module]
        while todo:
            for w in g.get(todo.pop(), ()):
                if w not in reached:
                    reached.add(w)
                    todo.append(w)
        deps = set(st["deps"]) | (set(dvc["sled_inputs"]["deps"]) if "outputs/sled_inputs.json" in st["deps"]
                                  else set())
        for m in sorted(reached):
            f = m.replace(".", "/") + ".py"
            if m.startswith("pipeline.") and f != "pipeline/cli.py" and f not in deps:
                missing.append(f"{name}: {f}")
    assert missing == []
