"""Results a team shares through DVC (issue 39): the committed dvc.lock matches dvc.yaml, and on two clones and a
folder remote a pushed study is pulled, found up to date, recomputed to the same bytes on an empty result cache,
and a change to one stage's params reruns that stage and those after it only.

The lock's hashes change with every commit of the code (the lead regenerates it: `dvc repro`, then commit
dvc.lock); its structure (stages, commands, deps, outs, params) must follow dvc.yaml at every commit, which the
first test checks without running anything.
"""
import os
import re
import shutil
import subprocess

import pytest
import yaml

from conftest import ROOT

LOCK = ROOT / "dvc.lock"
needs_dvc = pytest.mark.skipif(not shutil.which("dvc") or not shutil.which("git"), reason="dvc or git not installed")


def _filled(text: str, values: dict) -> str:
    return re.sub(r"\$\{(\w+)\}", lambda m: str(values[m.group(1)]) if m.group(1) in values else m.group(0), text)


def expected_stages(root=ROOT) -> dict:
    """dvc.yaml's stages as dvc.lock records them: name -> {cmd, deps, outs, params}; a foreach stage once per
    entry of its list (`name@key`, none when the list is empty), its ${key}/${item} filled in."""
    spec = yaml.safe_load((root / "dvc.yaml").read_text())
    variables = {}
    for v in spec.get("vars", []):
        variables.update(yaml.safe_load((root / v).read_text()) or {})
    out = {}
    for name, st in spec["stages"].items():
        if "foreach" in st:
            items = variables[st["foreach"].strip("${}")] or {}
            for key, item in items.items():
                text = _filled(yaml.safe_dump(st["do"]), {"key": key, "item": item})
                out[f"{name}@{key}"] = yaml.safe_load(text)
        else:
            out[name] = st

    def paths(entries):
        return sorted(e if isinstance(e, str) else next(iter(e)) for e in entries or [])

    def params(entries):
        keys = set()
        for e in entries or []:
            if isinstance(e, str):
                keys.add(("params.yaml", e))
            else:
                (f, ks), = e.items()
                keys |= {(f, k) for k in ks}
        return sorted(keys)

    return {n: {"cmd": _filled(st["cmd"], variables), "deps": paths(st.get("deps")),
                "outs": paths((st.get("outs") or []) + (st.get("metrics") or []) + (st.get("plots") or [])),
                "params": params(st.get("params"))} for n, st in out.items()}


def locked_stages(lock_path=LOCK) -> dict:
    lock = yaml.safe_load(lock_path.read_text())
    return {n: {"cmd": st["cmd"], "deps": sorted(d["path"] for d in st.get("deps", [])),
                "outs": sorted(o["path"] for o in st.get("outs", [])),
                "params": sorted((f, k) for f, ks in (st.get("params") or {}).items() for k in ks)}
            for n, st in lock["stages"].items()}


def test_the_committed_lock_matches_dvc_yaml_in_structure():
    """Every stage of dvc.yaml is in dvc.lock with its command, deps, outs and params keys, and the lock holds no
    other stage: a stage added, renamed or given another dependency without `dvc repro` (or `dvc commit`) and a
    commit of the lock fails here."""
    assert LOCK.is_file(), "dvc.lock is missing: run `dvc repro` and commit dvc.lock"
    tracked = subprocess.run(["git", "ls-files", "--error-unmatch", "dvc.lock"], cwd=ROOT, capture_output=True)
    assert tracked.returncode == 0 or not (ROOT / ".git").exists(), "dvc.lock is not committed"
    want, got = expected_stages(), locked_stages()
    assert sorted(got) == sorted(want), "stages: dvc.yaml has " + ", ".join(sorted(want)) + "; dvc.lock " + \
        ", ".join(sorted(got))
    for name in want:
        for field in ("cmd", "deps", "outs", "params"):
            assert got[name][field] == want[name][field], (name, field, got[name][field], want[name][field])


def test_the_structure_check_fails_on_a_changed_stage(tmp_path):
    """The comparison above can fail: a dependency added to one stage of dvc.yaml is a difference."""
    shutil.copy(ROOT / "dvc.yaml", tmp_path / "dvc.yaml")
    (tmp_path / "conf").mkdir()
    shutil.copy(ROOT / "conf" / "correlate_tests.yaml", tmp_path / "conf" / "correlate_tests.yaml")
    spec = yaml.safe_load((tmp_path / "dvc.yaml").read_text())
    assert expected_stages(tmp_path) == expected_stages()
    spec["stages"]["anova"]["deps"].append("reference/paper_table2.csv")
    (tmp_path / "dvc.yaml").write_text(yaml.safe_dump(spec))
    assert expected_stages(tmp_path)["anova"]["deps"] != locked_stages()["anova"]["deps"]


def test_the_default_remote_is_a_folder_the_readme_names():
    """`dvc push` works without an account: the default remote is a folder beside the clone, under the name the
    README gives."""
    config = (ROOT / ".dvc" / "config").read_text()
    name = re.search(r"^\s*remote = (\S+)", config, re.M).group(1)
    url = re.search(rf"\['remote \"{name}\"'\]\s*\n\s*url = (\S+)", config).group(1)
    assert "://" not in url, url
    readme = (ROOT / "README.md").read_text()
    assert f"`{name}`" in readme and "dvc push" in readme and "dvc pull" in readme


# ----------------------------------------------------------------------------- two clones and a folder remote
# The short study: the matrix's sixteen cells (the variance analysis needs the whole 2^4 design) of 30 ms, some
# 35 s on an empty result cache, and its variance analysis; the stage upstream of both (the sled model's digest)
# comes along. The whole study at CI's smaller samples takes some ten
# minutes, twice (run and recompute) more than a test may; the report's determinism is checked by CI's study run.
SHORT = ["extra=['solver.duration=0.03']"]
TARGET = "anova"
CHAIN = {"sled_inputs", "matrix", "anova"}


def _dvc(args, cwd, env, timeout=900) -> str:
    p = subprocess.run(["dvc", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert p.returncode == 0, (" ".join(args), (p.stdout + p.stderr)[-3000:])
    return p.stdout + p.stderr


def _git(args, cwd):
    subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True, timeout=120)


def _ran(out: str) -> set:
    return set(re.findall(r"Running stage '([^']+)'", out))


def _out_hashes(repo, stages) -> dict:
    lock = yaml.safe_load((repo / "dvc.lock").read_text())["stages"]
    return {o["path"]: o["md5"] for s in stages for o in lock[s].get("outs", [])}


def _clone(src, dst, env):
    from test_dvc import _reuse_compiled_kernel

    _git(["clone", "-q", str(src), str(dst)], dst.parent)
    for k, v in (("user.name", "test"), ("user.email", "test@example.com")):
        _git(["config", k, v], dst)
    _reuse_compiled_kernel(dst)
    return dict(env, PYTHONPATH=str(dst))


@needs_dvc
@pytest.mark.slow
def test_push_pull_status_and_recompute_on_two_clones(tmp_path):
    """Clone a runs the short study and pushes it to the default folder remote; clone b pulls it and `dvc status`
    finds nothing to do; b's `dvc repro -f` on an empty result cache gives the pulled bytes (no output is declared
    machine-dependent on one machine, dvc.yaml); a change of the matrix's params reruns the matrix and the
    variance analysis, not the stage before them."""
    env = dict(os.environ, DVC_NO_ANALYTICS="1")
    a, b = tmp_path / "a", tmp_path / "b"
    env_a = _clone(ROOT, a, env)
    out = _dvc(["exp", "run", TARGET, *[x for s in SHORT for x in ("-S", f"conf/matrix.yaml:{s}")]], a, env_a)
    assert {"matrix", "anova"} <= _ran(out), out[-2000:]
    _git(["commit", "-qam", "the short study"], a)  # its params and its lock, as a team commits a study
    _dvc(["push", "--with-deps", TARGET], a, env_a)
    assert (tmp_path / "seat-study-remote" / "files" / "md5").is_dir()  # the default remote: beside the clone
    pushed = _out_hashes(a, CHAIN)

    env_b = _clone(a, b, env)
    _dvc(["pull", "--with-deps", TARGET], b, env_b)
    status = _dvc(["status", "--with-deps", TARGET], b, env_b)
    assert "up to date" in status, status
    assert not (b / "outputs" / "cache").exists()  # the result cache is not shared through the remote

    out = _dvc(["repro", "-f", TARGET], b, env_b)  # (-f reruns the target's upstream too)
    assert _ran(out) == CHAIN, out[-2000:]
    assert (b / "outputs" / "cache").is_dir()  # it ran the cells, on the result cache it started empty
    assert _out_hashes(b, CHAIN) == pushed, "dvc repro -f gave other bytes than the pulled outputs"
    assert "up to date" in _dvc(["status", "--with-deps", TARGET], b, env_b)

    matrix = b / "conf" / "matrix.yaml"
    matrix.write_text(matrix.read_text().replace("solver.duration=0.03", "solver.duration=0.04"))
    out = _dvc(["repro", TARGET], b, env_b)
    assert _ran(out) == {"matrix", "anova"}, out[-2000:]
