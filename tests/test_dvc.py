"""The DVC pipeline's structure: every stage runs a module of this project on dependencies that exist, and a
dry run lists the whole study."""
import importlib.util
import shutil
import subprocess

import pytest
import yaml

from conftest import ROOT, dvc_stages, stages

# the stages `dvc repro` runs, from dvc.yaml (the frozen identification, the inputs digest and the per-test stages,
# none by default, aside), in its order
DVC = dvc_stages()
STAGES = [n for n, st in DVC.items() if not st.get("frozen") and not st.get("foreach") and n != "sled_inputs"]


def test_stages_commands_and_dependencies_exist():
    dvc = DVC
    assert set(STAGES) <= set(dvc)
    for name, st in dvc.items():
        module = st["cmd"].split()[2]
        assert st["cmd"].startswith("python -m ") and importlib.util.find_spec(module), name
        assert module.partition(".")[2] in stages(), (name, module)  # a stage of the tree, not a library
        for d in st["deps"]:
            if not d.startswith("outputs/"):
                assert (ROOT / d).exists(), (name, d)
        assert st.get("outs"), name
        # every output in DVC's cache, so that a push carries it (dvc.yaml), but the frozen identification's,
        # checked into git
        for o in st["outs"] + st.get("metrics", []) + st.get("plots", []):
            path, opts = (o, {}) if isinstance(o, str) else next(iter(o.items()))
            assert (opts or {}).get("cache", True) or (st.get("frozen") and path.startswith("conf/")), (name, path)


@pytest.mark.skipif(not shutil.which("dvc"), reason="dvc not installed")
def test_dag_and_dry_run():
    dag = subprocess.run(["dvc", "dag"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert dag.returncode == 0, dag.stderr
    for s in STAGES:
        assert s in dag.stdout
    dry = subprocess.run(["dvc", "repro", "--dry", "--force"], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)
    assert dry.returncode == 0, dry.stderr
    order = [dry.stdout.index(f"Running stage '{s}'") for s in STAGES]
    assert order.index(max(order)) == STAGES.index("report")  # the report comes last
    assert dry.stdout.index("'matrix'") < dry.stdout.index("'anova'")


def test_the_sled_inputs_are_listed_once_and_plots_go_under_outputs():
    dvc = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    shared = dvc["sled_inputs"]["deps"]
    assert "models" in shared and "conf/neck" in shared
    for name in ("validate_neck", "validate_sled", "matrix"):
        deps = dvc[name]["deps"]
        assert "outputs/sled_inputs.json" in deps and not set(deps) & (set(shared) - {"pipeline/inputs.py"}), name
    config = (ROOT / ".dvc" / "config").read_text()
    assert "out_dir = outputs/dvc_plots" in config


def test_the_digest_changes_with_a_file_and_not_with_python_caches(tmp_path):
    from pipeline.frame.digest import ROOT as real
    from pipeline.frame.digest import digest

    before = digest("sled_inputs")
    assert any(d["path"] == "conf/k_joint/soft.yaml" for d in before)
    assert not any("__pycache__" in d["path"] or d["path"].endswith(".pyc") for d in before)
    copy = tmp_path / "repo"
    shutil.copytree(real, copy, ignore=shutil.ignore_patterns(".venv", "outputs", ".git", ".dvc"))
    assert digest("sled_inputs", copy) == before
    (copy / "models" / "__pycache__").mkdir(exist_ok=True)
    (copy / "models" / "__pycache__" / "x.cpython-311.pyc").write_bytes(b"changes on every import")
    assert digest("sled_inputs", copy) == before
    (copy / "conf" / "k_joint" / "soft.yaml").write_text((copy / "conf" / "k_joint" / "soft.yaml").read_text() + "#\n")
    assert digest("sled_inputs", copy) != before


def _reuse_compiled_kernel(repo):
    """Numba's cache of this tree's compiled step, copied into the clone: numba keeps a compiled function while its
    source file's size and modification time are the ones it was compiled from, so the clone's model files get this
    tree's times where their text is the same. The clone then runs the kernel instead of compiling it again (a
    minute on a slow 2-core machine), and the test times dvc, not the compiler."""
    import os

    cache = ROOT / "models" / "__pycache__"
    if not cache.is_dir():
        return
    (repo / "models" / "__pycache__").mkdir(exist_ok=True)
    for f in [*cache.glob("*.nbi"), *cache.glob("*.nbc")]:
        shutil.copy2(f, repo / "models" / "__pycache__" / f.name)
    for src in (ROOT / "models").glob("*.py"):
        dst = repo / "models" / src.name
        if dst.exists() and dst.read_bytes() == src.read_bytes():
            st = src.stat()
            os.utime(dst, ns=(st.st_atime_ns, st.st_mtime_ns))


@pytest.mark.skipif(not shutil.which("dvc") or not shutil.which("git"), reason="dvc or git not installed")
def test_dvc_exp_run_with_set_param_and_exp_show_on_a_committed_clone(tmp_path):
    """`dvc exp run -S` on the matrix's params (two short cells), then `dvc exp show` has the experiment with its
    metrics as columns; `dvc status` then finds nothing to do. On a clone of the committed branch, with the
    study's tables carried in the repository (no folder beside it is needed)."""
    import csv
    import io
    import os

    repo = tmp_path / "repo"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(repo)], check=True, capture_output=True, timeout=120)
    _reuse_compiled_kernel(repo)
    for k, v in (("user.name", "test"), ("user.email", "test@example.com")):
        subprocess.run(["git", "config", k, v], cwd=repo, check=True)
    env = dict(os.environ, DVC_NO_ANALYTICS="1", PYTHONPATH=str(repo))
    sets = ["design.k_joint=[stiff]", "design.k_lower=[stiff]", "design.k_upper=[stiff]",
            "extra=['solver.duration=0.02']"]
    cmd = ["dvc", "exp", "run", "matrix", *[a for s in sets for a in ("-S", f"conf/matrix.yaml:{s}")]]
    p = subprocess.run(cmd, cwd=repo, env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, (p.stdout + p.stderr)[-3000:]
    assert "Ran experiment(s)" in p.stdout + p.stderr
    show = subprocess.run(["dvc", "exp", "show", "--no-pager", "--csv"], cwd=repo, env=env, capture_output=True,
                          text=True, timeout=300)
    assert show.returncode == 0, show.stderr
    rows = list(csv.DictReader(io.StringIO(show.stdout)))
    exp = [r for r in rows if r["Experiment"]]
    assert len(exp) == 1, show.stdout[-2000:]
    assert (exp[0]["cells"], exp[0]["done"], exp[0]["failed"]) == ("2", "2", "0")  # its metrics, as columns
    assert exp[0]["design.k_joint"] == "['stiff']" and exp[0]["extra"] == "['solver.duration=0.02']"
    status = subprocess.run(["dvc", "status", "matrix"], cwd=repo, env=env, capture_output=True, text=True,
                            timeout=300)
    assert status.returncode == 0 and "up to date" in status.stdout, status.stdout + status.stderr
