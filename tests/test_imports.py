"""The import graph of models/ and pipeline/: no circle, no stage importing another stage, and the libraries in
layers that import only downwards.

Every module is parsed (not imported) and every import statement in it counts, at the top level and inside
functions: an import inside a function is still a dependency, only a later one. The stages are the modules at the
top of pipeline/ (read from the tree); they share code through models/ and the pipeline's libraries, its
subpackages, never through each other. The libraries stand in LAYERS, from the bottom up: a module imports models/
and the libraries of its own layer or below, never a stage and never a layer above its own.
"""
import ast
from pathlib import Path

import pytest

from conftest import stages

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("models", "pipeline")
# the pipeline's libraries from the bottom up: the command-line frame, sled runs and sweeps, the study's method and
# its analysis, the report's document, the report's sections
LAYERS = ("frame", "runs", "study", "document", "sections")


def modules(root: Path, packages=PACKAGES) -> dict:
    """Dotted module name -> file, for every module of the packages and their subpackages (a package's __init__
    by the package's own name)."""
    out = {}
    for pkg in packages:
        for f in sorted((root / pkg).rglob("*.py")):
            parts = f.relative_to(root).with_suffix("").parts
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    return out


def layer(module: str) -> int | None:
    """The layer of a pipeline library module (its index in LAYERS), None for a stage or a models module."""
    parts = module.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 1 and parts[0] == "pipeline" and parts[1] in LAYERS else None


def imports(name: str, path: Path, known) -> set:
    """The project modules `name` imports anywhere in its file (relative or absolute; `from pkg import mod`
    counts mod)."""
    package = name if path.stem == "__init__" else name.rpartition(".")[0]
    packages = set(known) & {m for m in known if known[m].stem == "__init__"}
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
            if t in known and t != name and t not in packages:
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


def stage_imports(g: dict, names=None) -> list[tuple[str, str]]:
    """(importer, stage) for every import of a stage by another module of the pipeline (a stage or a library)."""
    top = {f"pipeline.{s}" for s in (stages() if names is None else names)}
    return sorted((m, d) for m in g if m.startswith("pipeline.") for d in g[m] if d in top)


def upward_imports(g: dict) -> list[tuple[str, str]]:
    """(importer, imported) for every import of a library module from a layer above the importer's own."""
    return sorted((m, d) for m in g if layer(m) is not None for d in g[m]
                  if layer(d) is not None and layer(d) > layer(m))


def test_the_stages_are_the_top_of_pipeline_and_the_libraries_its_packages():
    mods = modules(ROOT)
    assert "simulate" in stages() and "report" in stages()
    libraries = [m for m in mods if m.startswith("pipeline.") and m.count(".") >= 1
                 and m.split(".")[1] not in stages()]
    assert libraries and all(layer(m) is not None for m in libraries), [m for m in libraries if layer(m) is None]


@pytest.mark.parametrize("package", ["models", "pipeline"])
def test_no_import_circle(package):
    found = [c for c in circles(graph(ROOT)) if c[0].partition(".")[0] == package]
    assert found == [], "import circle(s): " + "; ".join(" -> ".join(c) for c in found)


def test_no_stage_imports_another_stage():
    found = stage_imports(graph(ROOT))
    assert found == [], "a stage imported: " + "; ".join(f"{a} -> {b}" for a, b in found)


def test_the_libraries_import_only_downwards():
    found = upward_imports(graph(ROOT))
    assert found == [], "a layer imports one above it: " + "; ".join(f"{a} -> {b}" for a, b in found)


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
    assert stage_imports(g, ["matrix", "report"]) == [("pipeline.report", "pipeline.matrix")]
    assert circles({"x": {"y"}, "y": set()}) == []
    g2 = {"pipeline.frame.app": {"pipeline.study.design"}, "pipeline.study.design": {"pipeline.frame.app"},
          "pipeline.study.score": {"pipeline.study.design", "models.leaf"}}
    assert upward_imports(g2) == [("pipeline.frame.app", "pipeline.study.design")]


def test_every_dvc_stage_depends_on_the_pipeline_modules_it_imports():
    """A stage's module and every pipeline module it reaches through imports are deps of its DVC stage (directly,
    or through the sled_inputs digest; a folder covers every module below it), so that DVC reruns it when the code
    that makes its outputs changes. pipeline/frame, the command-line frame (parsing, prechecks, refusals), is left
    out: it makes no output."""
    from conftest import dvc_stages

    g = graph(ROOT)
    dvc = dvc_stages()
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
            f = Path(m.replace(".", "/") + ".py")
            if (ROOT / f.with_suffix("") / "__init__.py").is_file():
                f = f.with_suffix("") / "__init__.py"
            covered = any(f == Path(d) or Path(d) in f.parents for d in deps)
            if m.startswith("pipeline.") and not m.startswith("pipeline.frame") and not covered:
                missing.append(f"{name}: {f}")
        if "pipeline.runs.sweep" in reached and "hydra_plugins" not in deps:  # its chunk jobs run the sweeper's code
            missing.append(f"{name}: hydra_plugins (the cells sweeper, which Hydra finds, not an import)")
    assert missing == []
