"""The workflow machinery: Snakefile, profiles, notebook runner, provenance, reproducibility.

The end-to-end fixture copies the repository (git ls-files) without any of the outputs the
config declares, runs the whole workflow there with 2 cores, and the tests below read that
run: every declared output exists, a second run has nothing to do, provenance is complete,
and the regenerated figure data equal the committed figures/data CSVs.
"""
from __future__ import annotations

import ast
import csv
import hashlib
import json
import math
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from dataclasses import dataclass
from pathlib import Path

import nbformat
import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
RUNNER = REPO / "workflow" / "scripts" / "run_notebook.py"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
ALLOWED_LINTS = {"Specify a conda environment or container for each rule."}

# How long a rebuild takes is measured by benchmarks/bench_workflow.py (not by a timed test).


def outputs_of(name):
    entry = CONFIG["figures"][name]
    return [f"figures/{o}" for o in entry["outputs"]] + [f"figures/{name}.provenance.json"]


def all_declared_outputs():
    return {o for name in CONFIG["figures"] for o in outputs_of(name)} | {"figures/README.md"}


def target_outputs():
    """What `snakemake` (rule all) must build: every target's outputs and the figure index."""
    return [o for name in CONFIG["targets"] for o in outputs_of(name)] + ["figures/README.md"]


def run(cmd, cwd, timeout=900, env=None):
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                          env=env, stdin=subprocess.DEVNULL)


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


# ------------------------------------------------------------------------- static checks
def test_snakemake_lint_gives_no_advice_beyond_conda_or_container():
    res = run([*SNAKEMAKE, "--lint"], cwd=REPO)
    text = res.stdout + res.stderr
    assert "Error" not in text and "Traceback" not in text, text[-3000:]
    titles = set(re.findall(r"^\s+\* (.+?):?$", text, flags=re.M))
    assert titles <= ALLOWED_LINTS, f"lint advice: {sorted(titles - ALLOWED_LINTS)}"
    assert "Lints for snakefile" not in text


def _dry_run_jobs(text):
    """{rule: resources string} of every job in a dry run's plan."""
    jobs = {}
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", text):
        m = re.match(r"(?:local)?rule (\w+):", block)
        if m:
            r = re.search(r"^\s+resources: (.*)$", block, flags=re.M)
            jobs[m.group(1)] = r.group(1) if r else ""
    return jobs


def test_slurm_profile_dry_run_plans_every_runnable_entry_with_its_resources():
    runnable = [n for n, e in CONFIG["figures"].items() if (REPO / e["notebook"]).exists()]
    res = run([*SNAKEMAKE, "-n", "--forceall", "--workflow-profile", "workflow/profiles/slurm",
               "--config", f"targets={json.dumps(runnable)}", "dsmc_set=reference"], cwd=REPO)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    text = res.stdout + res.stderr
    jobs = _dry_run_jobs(text)
    assert set(runnable) <= set(jobs), f"planned {sorted(jobs)}"
    for name in runnable:
        e = CONFIG["figures"][name]
        want = dict(CONFIG["default_resources"], **e.get("resources", {}))
        assert f"runtime={want['runtime']}" in jobs[name], (name, jobs[name])
        assert f"mem_mb={want['mem_mb']}" in jobs[name], (name, jobs[name])
    # every simulation point of the reference set is its own job, with its campaign's resources
    n_points = sum(len(c["sets"]["reference"].get("points") or
                       [0] * (len(c["mixtures"]) * len(c["sets"]["reference"]["alphas"])))
                   * len(c["sets"]["reference"].get("sizes") or [{}])
                   for c in CONFIG["dsmc_campaigns"].values() if "reference" in c["sets"])
    planned = re.findall(r"^rule dsmc_point:\n(?:.*\n)*?\s+wildcards: campaign=(\w+), point=(\S+)\n"
                         r"\s+resources: (.*)$", text, flags=re.M)
    assert len(planned) == n_points, (len(planned), n_points)
    for campaign, point, resources in planned:
        want = CONFIG["dsmc_campaigns"][campaign]["sets"]["reference"]["resources"]
        assert f"runtime={want['runtime']}" in resources and f"mem_mb={want['mem_mb']}" in resources, \
            (campaign, point, resources)


def test_a_dry_run_from_nothing_plans_every_entry_of_both_dimensions_and_the_site(tmp_path):
    """The plan of the end-to-end rebuild (`all site` in a copy without any declared output), in
    seconds instead of the rebuild's minutes: an entry that reads another entry's output must
    name it so that Snakemake orders the two, and nothing may need a file that only an earlier
    build would have left behind."""
    root = _copy_without_outputs(tmp_path / "repo")
    res = run([*SNAKEMAKE, "-n", "--workflow-profile", "workflow/profiles/default", "all", "site"],
              cwd=root)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    jobs = _dry_run_jobs(res.stdout + res.stderr)
    want = {rule for d in (2, 3) for rule in
            (n if d == 2 else f"{n}_d3" for n in _dimension_module().targets(CONFIG, d))}
    assert want | {"site"} <= set(jobs), sorted(want | {"site"} - set(jobs))


def test_every_config_entry_declares_outputs_its_notebook_can_write():
    for name, e in CONFIG["figures"].items():
        assert e["notebook"].startswith("notebooks/") and e["notebook"].endswith(".ipynb")
        assert e["outputs"], name
        assert "params" in e, name
        assert e.get("category") in ("paper figure", "table", "simulation", "check"), \
            f"{name}: category (the Snakemake report's section) must be paper figure, table, simulation or check"
        for c in e.get("campaigns", []):
            assert c in CONFIG["dsmc_campaigns"], f"{name}: unknown campaign {c}"
    assert set(CONFIG["targets"]) <= set(CONFIG["figures"])
    for c, spec in CONFIG["dsmc_campaigns"].items():
        assert set(spec["sets"]) <= {"ci", "reference"} and spec["sets"], c


def test_notebooks_follow_the_convention():
    """Title, caption, a `parameters`-tagged first code cell, assertions at the end."""
    for name, e in CONFIG["figures"].items():
        path = REPO / e["notebook"]
        if not path.exists():
            continue
        nb = nbformat.read(path, as_version=4)
        code = [c for c in nb.cells if c.cell_type == "code"]
        assert "parameters" in code[0].metadata.get("tags", []), name
        assert "outdir" in code[0].source, f"{name}: no `outdir` default in the parameters cell"
        assert nb.cells[0].cell_type == "markdown" and nb.cells[0].source.startswith("# "), name
        checks = [n for n in ast.walk(ast.parse(code[-1].source))
                  if isinstance(n, ast.Assert) or (isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute)
                                                   and n.func.attr == "check")]
        assert checks, f"{name}: last code cell must check the claims (assert or claims.check)"
        assert not any(c.outputs for c in code), f"{name}: commit notebooks without outputs"


def test_notebook_defaults_equal_the_config_parameters():
    """Run interactively with its defaults, a notebook draws the same figure as the workflow. A
    notebook that several entries run (notebooks/marginal_curves.ipynb: fig_g0, fig3, fig4 and
    their corrected versions *_sonine) has one of them as defaults, the entry its `figure` default
    names, and every entry that runs it passes the same parameter names with its own name as
    `name` or, where `name` is null, as `figure` (notebooks/fig2_modes.ipynb: fig2_modes and
    fig2_modes_converged, by `name`)."""
    entry_params = _common_helpers(REPO)["entry_params"]     # as the ci build passes them
    by_notebook = {}
    for name, e in CONFIG["figures"].items():
        by_notebook.setdefault(e["notebook"], []).append(name)
    assert by_notebook["notebooks/marginal_curves.ipynb"] == ["fig_g0", "fig3", "fig4", "fig_g0_sonine",
                                                              "fig3_sonine", "fig4_sonine"]
    for notebook, names in by_notebook.items():
        path = REPO / notebook
        if not path.exists():
            continue
        cell = nbformat.read(path, as_version=4).cells
        source = next(c.source for c in cell if c.cell_type == "code")
        defaults = {}
        exec(source, {}, defaults)
        defaults.pop("outdir")
        params = {name: entry_params(name) for name in names}
        if len(names) == 1 and "name" not in defaults:
            # None: a value the workflow passes; run by hand, the notebook reads it from the
            # config (deltamix.workflow_config, checked against entry_params below)
            passed = {k for k, v in defaults.items() if v is None and params[names[0]].get(k) is not None}
            assert {k: v for k, v in defaults.items() if k not in passed} == \
                {k: v for k, v in params[names[0]].items() if k not in passed}, \
                f"{names[0]}: notebook defaults differ from the config"
            continue
        default_entry = defaults.get("name") or defaults.get("figure")
        assert default_entry in names, f"{notebook}: `name`/`figure` default names none of {names}"
        assert defaults == params[default_entry], f"{notebook}: defaults differ from the config"
        for name in names:
            assert params[name].keys() == defaults.keys(), f"{name}: other parameters than {notebook}'s"
            assert (params[name].get("name") or params[name].get("figure")) == name, \
                f"{name}: `name` (or, if null, `figure`) must name the entry"


def test_a_notebook_run_by_hand_reads_the_parameters_the_workflow_passes_from_the_config():
    """deltamix.workflow_config.entry_parameters (what a notebook run in JupyterLab reads for
    a parameter it leaves to the workflow) equals common.smk's entry_params for every entry,
    and the DSMC notebooks (fig_segregation_dsmc: 415 lines before) leave what restates the
    config (panels, campaigns) to it."""
    from deltamix.workflow_config import entry_parameters
    entry_params = _common_helpers(REPO)["entry_params"]
    for name in CONFIG["figures"]:
        assert entry_parameters(name) == entry_params(name), name
    with pytest.raises(ValueError, match="name must be an entry"):
        entry_parameters("fig_no_such_entry")
    for notebook, passed in (("fig_segregation_dsmc", ("panels", "campaigns")),
                             ("fig_dsmc_modes", ("campaigns",)), ("table_dsmc", ("campaigns",)),
                             ("fig_dsmc_hss", ("campaigns",)), ("fig_dsmc_finite_n", ("campaigns",))):
        source = next(c.source for c in nbformat.read(REPO / f"notebooks/{notebook}.ipynb",
                                                      as_version=4).cells if c.cell_type == "code")
        defaults = {}
        exec(source, {}, defaults)
        assert all(defaults[k] is None for k in passed), notebook
        assert len(source.splitlines()) < 20, notebook


# ----------------------------------------------------------------- library dependencies
def _common_helpers(cwd):
    """workflow/rules/common.smk's helpers (plain Python), evaluated with `cwd` as root."""
    ns = {"config": dict(CONFIG, dsmc_set="ci"), "CONFIGFILE": "config/config.yaml",
          "__file__": str(REPO / "workflow" / "rules" / "common.smk")}
    old = os.getcwd()
    os.chdir(cwd)
    try:
        exec(compile((REPO / "workflow/rules/common.smk").read_text(), "common.smk", "exec"), ns)
    finally:
        os.chdir(old)
    return ns


def test_library_inputs_are_the_import_closure_of_the_notebook(tmp_path):
    pkg = tmp_path / "lib" / "deltamix"
    (pkg / "hp").mkdir(parents=True)
    files = {
        "__init__.py": "from .base import X\n",
        "base.py": "import numpy\n",
        "physics.py": "from . import base\nfrom .hp import deep\n",
        "other.py": "import deltamix.base\n",
        "hp/__init__.py": "",
        "hp/deep.py": "from ..base import X\n",
    }
    for rel, text in files.items():
        (pkg / rel).write_text(text)
    (pkg / "table.json").write_text("{}")

    def notebook(source):
        nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(source)])
        path = tmp_path / f"nb{abs(hash(source))}.ipynb"
        nbformat.write(nb, path)
        return path

    ns = _common_helpers(tmp_path)
    old = os.getcwd()
    os.chdir(tmp_path)
    try:
        got = ns["library_inputs"](notebook("%matplotlib inline\nfrom deltamix import physics\n"))
        none = ns["library_inputs"](notebook("import numpy\n"))
    finally:
        os.chdir(old)
    p = "lib/deltamix/"
    assert got == sorted(p + f for f in ("__init__.py", "base.py", "physics.py",
                                         "hp/__init__.py", "hp/deep.py")) + [p + "table.json"]
    assert none == [], "a notebook that imports no library module must not rerun on library edits"


def test_point_jobs_depend_on_their_engine_module():
    """Engines are imported by name (deltamix.dsmc.campaigns.ENGINES), so the import closure
    of deltamix.dsmc alone would miss them: an edit of the spatial engine must rerun the
    spatial points, and only those."""
    from types import SimpleNamespace
    from deltamix.dsmc.campaigns import ENGINES
    ns = _common_helpers(REPO)
    by_engine = {}
    for c, spec in CONFIG["dsmc_campaigns"].items():
        by_engine.setdefault(spec["engine"], c)
    assert {"homogeneous", "modes"} <= set(by_engine)
    files = {e: ns["point_library"](SimpleNamespace(campaign=c)) for e, c in by_engine.items()}
    for engine, got in files.items():
        module = "lib/" + ENGINES[engine].module.replace(".", "/") + ".py"
        assert module in got, (engine, module)
        assert "lib/deltamix/dsmc/__init__.py" in got
    assert "lib/deltamix/dsmc/_spatial_kernels.py" in files["modes"]
    assert "lib/deltamix/dsmc/spatial.py" not in files["homogeneous"]


def test_an_entry_can_restrict_the_dimensions_it_is_built_for():
    """`dims: [2]` keeps an entry (and the campaigns only it reads) out of the d = 3 build;
    without `dims` the d = 3 build has every entry whose outputs depend on d; a bad `dims` is
    refused naming the key's allowed values."""
    dimension = _dimension_module()
    camp = {"engine": "homogeneous", "sets": {}}
    config = {"dimensions": {2: {"build": "all"}, 3: {"build": "dimension-dependent"}},
              "figures": {
        "theory": {"params": {"dim": 2}},
        "sketch": {"params": {}},
        "sim2": {"campaigns": ["only2", "both"], "dims": [2]},
        "sim": {"campaigns": ["both"]}},
        "dsmc_campaigns": {"only2": camp, "both": camp, "unused": camp}}
    assert dimension.entries(config, 2) == ["theory", "sketch", "sim2", "sim"]
    assert dimension.entries(config, 3) == ["theory", "sim"]
    assert dimension.campaigns(config, 2) == ["only2", "both"]
    assert dimension.campaigns(config, 3) == ["both"]
    config["figures"]["sim"]["dims"] = [4]
    with pytest.raises(ValueError, match="dims must be a non-empty list"):
        dimension.entries(config, 3)
    # the real config: the spatial modes are a d = 2 campaign
    assert "fig_dsmc_modes" in dimension.entries(CONFIG, 2)
    assert "fig_dsmc_modes" not in dimension.entries(CONFIG, 3)
    assert "modes" not in dimension.campaigns(CONFIG, 3)


def _dimension_module():
    sys.path.insert(0, str(REPO / "workflow" / "scripts"))
    try:
        import dimension
    finally:
        sys.path.pop(0)
    return dimension


def test_a_dimension_overlay_replaces_only_the_parameters_an_entry_has():
    """apply_overlay: the overlay's `params` replace an entry's parameters of the same name and
    add none; its `run` is set in every campaign parameter set; the input is not modified."""
    dimension = _dimension_module()
    shared = {"dim": 2, "n": 5}
    config = {"dimensions": {3: {"params": {"dim": 3, "results_dir": "r3"}, "run": {"dim": 3}}},
              "figures": {"theory": {"params": shared},
                          "sim": {"params": {"results_dir": "r2", "n": 1}},
                          "sketch": {"params": {"seed": 7}},
                          "panels": {"params": {"panel": shared}}},
              "dsmc_campaigns": {"c": {"sets": {"ci": {"run": {"n_particles": 10, "dim": 2}},
                                                "reference": {"alphas": [0.5]}}}}}
    before = yaml.safe_dump(config)
    got = dimension.apply_overlay(config, 3)
    assert yaml.safe_dump(config) == before
    assert got["figures"]["theory"]["params"] == {"dim": 3, "n": 5}
    assert got["figures"]["sim"]["params"] == {"results_dir": "r3", "n": 1}
    assert got["figures"]["sketch"]["params"] == {"seed": 7}
    assert got["figures"]["panels"]["params"] == {"panel": {"dim": 2, "n": 5}}, \
        "only an entry's own parameters change, not a mapping that shares them (YAML anchor)"
    assert got["dsmc_campaigns"]["c"]["sets"]["ci"]["run"] == {"n_particles": 10, "dim": 3}
    assert got["dsmc_campaigns"]["c"]["sets"]["reference"]["run"] == {"dim": 3}
    with pytest.raises(ValueError, match="no overlay for d = 2"):
        dimension.apply_overlay(config, 2)


def test_the_paper_dimension_overlay_changes_nothing_and_d3_moves_every_folder():
    """The d = 2 overlay repeats the config's values (applying it is the identity); the d = 3
    overlay gives every dimension-dependent entry d = 3 and the d = 3 folders, and every
    campaign set run.dim = 3."""
    dimension = _dimension_module()
    assert dimension.apply_overlay(CONFIG, 2) == CONFIG
    d3 = dimension.apply_overlay(CONFIG, 3)
    lay = dimension.layout(CONFIG, 3)
    assert (lay.figures, lay.results, lay.suffix) == (Path("figures/d3"), Path("results/d3"), "_d3")
    for name in dimension.entries(CONFIG, 3):
        params = d3["figures"][name]["params"]
        assert params.get("dim", 3) == 3, name
        assert params.get("results_dir", f"../{lay.dsmc_results.as_posix()}") == "../results/d3/dsmc"
        assert params.get("reference_dir", "../figures/d3/data/dsmc") == \
            f"../{lay.dsmc_committed.as_posix()}", name
    assert d3["figures"]["fig_dsmc_hss"]["params"]["results_dir"] == "../results/d3/dsmc"
    assert all(s["run"]["dim"] == 3 for c in d3["dsmc_campaigns"].values()
               for s in c["sets"].values())
    for d in dimension.DIMS:  # each overlay's folders are the ones its simulation notebooks read
        lay = dimension.layout(CONFIG, d)
        params = CONFIG["dimensions"][d]["params"]
        assert params["results_dir"] == f"../{lay.dsmc_results.as_posix()}", d
        assert params["reference_dir"] == f"../{lay.dsmc_committed.as_posix()}", d
        assert params["dim"] == d and CONFIG["dimensions"][d]["run"] == {"dim": d}


def test_papermill_arguments_are_yaml_that_round_trips():
    ns = _common_helpers(REPO)
    import shlex
    for name in CONFIG["figures"]:
        words = shlex.split(ns["papermill_args"](name))
        assert words[::3] == ["-p"] * (len(words) // 3)
        parsed = {k: yaml.safe_load(v) for k, v in zip(words[1::3], words[2::3])}
        assert parsed == ns["entry_params"](name), name


# ------------------------------------------------------------------- the notebook runner
def _runner_repo(tmp_path):
    """A scratch repository holding only the runner (so results/tmp is the scratch one)."""
    root = tmp_path / "repo"
    (root / "workflow" / "scripts").mkdir(parents=True)
    shutil.copy(RUNNER, root / "workflow" / "scripts" / "run_notebook.py")
    shutil.copy(RUNNER.parent / "workflow_io.py", root / "workflow" / "scripts" / "workflow_io.py")
    (root / "config.yaml").write_text("x: 1\n")
    return root


def _tiny_notebook(path, body):
    cells = [nbformat.v4.new_code_cell("outdir = '.'\nlabel = 'x'", metadata={"tags": ["parameters"]}),
             nbformat.v4.new_code_cell(textwrap.dedent(body))]
    nb = nbformat.v4.new_notebook(cells=cells, metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}})
    nbformat.write(nb, path)
    return path


def _runner_cmd(root, nb, label, figures="figures"):
    return [sys.executable, str(root / "workflow/scripts/run_notebook.py"), label,
            "--notebook", str(nb), "--rule", "r", "--config", str(root / "config.yaml"),
            "--inputs", str(nb), "--figures-dir", str(root / figures),
            "--outputs", str(root / figures / "out.csv"),
            "--provenance", str(root / "figures" / f"{label}.provenance.json"),
            "--executed", str(root / "results" / "notebooks" / f"{label}.ipynb"),
            "-p", "label", label]


WRITE_OUT = """
from pathlib import Path
from ipykernel import get_connection_info
info = get_connection_info(unpack=True)
Path(outdir, "out.csv").write_text(f"label,transport,ip\\n{label},{info['transport']},{info['ip']}\\n")
"""


GIT = ["git", "-c", "user.name=test", "-c", "user.email=test@localhost"]


def _git_snapshot(root):
    for cmd in (["init", "-q"], ["add", "-A"], ["commit", "-q", "-m", "snapshot"]):
        assert run(GIT + cmd, cwd=root).returncode == 0
    return run(["git", "rev-parse", "HEAD"], cwd=root).stdout.strip()


def test_runner_writes_outputs_and_a_complete_provenance_record(tmp_path):
    root = _runner_repo(tmp_path)
    nb = _tiny_notebook(root / "nb.ipynb", WRITE_OUT)
    head = _git_snapshot(root)
    res = run(_runner_cmd(root, nb, "ok"), cwd=root, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    out = root / "figures" / "out.csv"
    prov = json.loads((root / "figures" / "ok.provenance.json").read_text())
    assert prov["git"] == {"commit": head, "dirty": False, "tree_dirty": False}
    assert prov["outputs"] == {"figures/out.csv": sha256(out)}
    assert prov["parameters"] == {"label": "ok"}
    assert prov["inputs"] == {"nb.ipynb": sha256(nb)}
    assert prov["config"]["sha256"] == sha256(root / "config.yaml")
    assert prov["environment"]["packages"]["papermill"]
    assert prov["environment"]["python"].startswith(".".join(map(str, sys.version_info[:2])))
    assert prov["duration_s"] > 0 and prov["end"] >= prov["start"]
    assert (root / "results" / "notebooks" / "ok.ipynb").exists()
    assert list((root / "results" / "tmp").iterdir()) == []


def test_runner_runs_any_declared_kernel_in_its_own_interpreter(tmp_path):
    """Notebooks declare the project's kernel (deltamix), which CI never registers: the runner
    runs every notebook in this interpreter's IPython kernel, whatever its kernelspec says."""
    root = _runner_repo(tmp_path)
    nb = _tiny_notebook(root / "nb.ipynb", """
        import sys
        from pathlib import Path
        Path(outdir, 'out.csv').write_text(sys.executable)
    """)
    raw = nbformat.read(nb, as_version=4)
    raw.metadata["kernelspec"] = {"name": "no-such-kernel-registered", "display_name": "x",
                                  "language": "python"}
    nbformat.write(raw, nb)
    res = run(_runner_cmd(root, nb, "kernel"), cwd=root, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    assert (root / "figures" / "out.csv").read_text() == sys.executable
    executed = nbformat.read(root / "results" / "notebooks" / "kernel.ipynb", as_version=4)
    assert executed.metadata["kernelspec"]["name"] == "no-such-kernel-registered"


def test_provenance_marks_a_run_from_uncommitted_sources_dirty(tmp_path):
    root = _runner_repo(tmp_path)
    nb = _tiny_notebook(root / "nb.ipynb", WRITE_OUT)
    _git_snapshot(root)
    (root / "config.yaml").write_text("x: 2\n")          # an input differs from the commit
    res = run(_runner_cmd(root, nb, "dirty"), cwd=root, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    prov = json.loads((root / "figures" / "dirty.provenance.json").read_text())
    assert prov["git"]["dirty"] is True and prov["git"]["tree_dirty"] is True


@pytest.mark.parametrize("body, why", [
    ("from pathlib import Path\nPath(outdir, 'out.csv').write_text('a')\nraise RuntimeError('x')",
     "the notebook fails after writing"),
    ("from pathlib import Path\nPath(outdir, 'out.csv').write_text('a')\n"
     "Path(outdir, 'extra.csv').write_text('b')", "an undeclared output"),
    ("pass", "a declared output is missing"),
])
def test_failed_run_leaves_no_output_a_later_run_would_trust(tmp_path, body, why):
    root = _runner_repo(tmp_path)
    nb = _tiny_notebook(root / "nb.ipynb", body)
    res = run(_runner_cmd(root, nb, "bad"), cwd=root, timeout=600)
    assert res.returncode != 0, why
    assert not (root / "figures").exists() or not any((root / "figures").rglob("*")), why
    assert list((root / "results" / "tmp").iterdir()) == [], why


def test_sigterm_during_a_run_leaves_no_output(tmp_path):
    root = _runner_repo(tmp_path)
    nb = _tiny_notebook(root / "nb.ipynb", """
        from pathlib import Path
        import time
        Path(outdir, 'out.csv').write_text('partial')
        time.sleep(60)
    """)
    proc = subprocess.Popen(_runner_cmd(root, nb, "term"), cwd=root, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 600
        while not list((root / "results").glob("tmp/*/out.csv")):
            assert time.monotonic() < deadline, "notebook never started"
            assert proc.poll() is None, "runner died early"
            time.sleep(0.1)
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=300) != 0
    finally:
        if proc.poll() is None:
            proc.kill()
    assert not (root / "figures").exists() or not any((root / "figures").rglob("*"))
    assert list((root / "results" / "tmp").iterdir()) == []


def test_sigkill_leaves_no_output_and_the_next_run_clears_its_debris(tmp_path):
    """SIGKILL cannot be handled: the temporary directory stays, figures/ stays untouched,
    and the next run of the same entry removes the debris and succeeds."""
    root = _runner_repo(tmp_path)
    body = """
        from pathlib import Path
        import time
        Path(outdir, 'out.csv').write_text('partial')
        if label == 'slow':
            time.sleep(60)
    """
    nb = _tiny_notebook(root / "nb.ipynb", body)
    cmd = _runner_cmd(root, nb, "kill")
    proc = subprocess.Popen(cmd[:-1] + ["slow"], cwd=root, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 600
        while not list((root / "results").glob("tmp/*/out.csv")):
            assert time.monotonic() < deadline and proc.poll() is None, "notebook never started"
            time.sleep(0.1)
        os.killpg(proc.pid, signal.SIGKILL)      # runner and its kernel
        proc.wait(timeout=300)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert not (root / "figures").exists() or not any((root / "figures").rglob("*"))
    assert len(list((root / "results" / "tmp").iterdir())) == 1      # the debris
    res = run(cmd, cwd=root, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    assert (root / "figures" / "out.csv").read_text() == "partial"
    assert list((root / "results" / "tmp").iterdir()) == []


@pytest.mark.slow
def test_many_kernels_started_at_once_all_run_over_private_ipc_sockets(tmp_path):
    """The kernel start-up race guard (run_notebook.py docstring): 2 rounds of 6 notebooks
    started simultaneously on 2 cores; every one must succeed, each over its own ipc path."""
    root = _runner_repo(tmp_path)
    nb = _tiny_notebook(root / "nb.ipynb", WRITE_OUT)
    seen = []
    for rnd in range(2):
        labels = [f"k{rnd}_{i}" for i in range(6)]
        procs = [subprocess.Popen(_runner_cmd(root, nb, lab, figures=f"figures/{lab}"),
                                  cwd=root, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                  text=True) for lab in labels]
        for lab, p in zip(labels, procs):
            _, err = p.communicate(timeout=1200)
            assert p.returncode == 0, f"{lab}: {err[-2000:]}"
        for lab in labels:
            row = list(csv.DictReader(open(root / "figures" / lab / "out.csv")))[0]
            assert row["label"] == lab and row["transport"] == "ipc"
            seen.append(row["ip"])
    assert len(set(seen)) == len(seen), "two kernels shared an ipc endpoint"


# ------------------------------------------------------------------------ end to end
@dataclass
class E2E:
    root: Path
    full: subprocess.CompletedProcess
    full_s: float
    full_cpu_s: float
    noop: subprocess.CompletedProcess
    noop_s: float
    noop_cpu_s: float
    load: float
    env_extra: dict


def _children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _repository_files():
    res = run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=REPO)
    assert res.returncode == 0, res.stderr
    return [f for f in res.stdout.split("\0") if f and (REPO / f).is_file()]


def _copy_without_outputs(root):
    """The repository's files copied to ``root`` without any declared output (the workflow
    starts from nothing there), committed as one snapshot; returns ``root``."""
    declared = all_declared_outputs()
    for f in _repository_files():
        if f in declared:
            continue
        (root / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(REPO / f, root / f)
    _git_snapshot(root)
    return root


def _e2e(tmp_path_factory, name, env_extra=None, targets=()):
    """Copy the repository without any declared output, run the whole workflow there (2 cores;
    ``targets``, default the default target) with ``env_extra`` added to the environment, then
    a dry run of the same targets."""
    root = _copy_without_outputs(tmp_path_factory.mktemp(name) / "repo")
    profile = ["--workflow-profile", "workflow/profiles/default", "--cores", "2"]
    env = None
    if env_extra:
        env = {k: v for k, v in os.environ.items() if k not in MACHINE_SETTINGS}
        env.update(env_extra)
    load = os.getloadavg()[0]
    full, full_s, full_cpu = _timed([*SNAKEMAKE, *profile, *targets], root, E2E_TIMEOUT_S, env)
    noop, noop_s, noop_cpu = _timed([*SNAKEMAKE, *profile, "-n", *targets], root, 600, env)
    print(f"\n{name} ({' '.join(targets) or 'default target'}): full rebuild {full_s:.1f} s wall, {full_cpu:.1f} s CPU; no-op dry run "
          f"{noop_s:.2f} s wall, {noop_cpu:.2f} s CPU (load average at start {load:.1f})")
    return E2E(root, full, full_s, full_cpu, noop, noop_s, noop_cpu, load, dict(env_extra or {}))


# The `e2e` fixture (session scope, shared with tests/test_site.py) is defined in conftest.py
# with _e2e below. It is ONE rebuild from nothing of everything (`all site`: d = 2, d = 3 and the
# site, in one Snakemake run so that the two dimensions' jobs fill both cores together), under
# another machine's settings (_other_machine_env): compared with the committed outputs (made on
# another CPU), it proves reproduction and machine independence at once, in both dimensions
# (issue 15: one rebuild instead of three). The timeout only guards against a hung job: it is far above any machine's rebuild
# time (76 s quiet, ~4 min on a loaded 2-core machine), so that a slow machine never fails.
E2E_TIMEOUT_S = 3600


# Another machine played on this one (tests/test_dsmc_determinism.py shows each setting changes
# floating-point results here): numpy's dispatch off, glibc's libm without FMA/AVX2, numba for a
# generic CPU, OpenBLAS's Haswell kernels.
MACHINE_SETTINGS = {"NPY_DISABLE_CPU_FEATURES", "GLIBC_TUNABLES", "NUMBA_CPU_NAME",
                    "OPENBLAS_CORETYPE"}


def _other_machine_env():
    """Every setting this CPU has something for, at once (tests/machines.py derives them from
    the CPU: numpy's dispatch off, glibc's libm without FMA/AVX2, numba for a generic CPU, an
    older OpenBLAS core)."""
    import machines
    return machines.other_machine_env()


def _timed(cmd, cwd, timeout, env=None):
    c0, t0 = _children_cpu(), time.perf_counter()
    res = run(cmd, cwd=cwd, timeout=timeout, env=env)
    return res, time.perf_counter() - t0, _children_cpu() - c0


@pytest.mark.slow
def test_full_workflow_from_nothing_builds_every_declared_output(e2e):
    assert e2e.full.returncode == 0, e2e.full.stdout[-4000:] + e2e.full.stderr[-4000:]
    missing = [o for o in target_outputs() if not (e2e.root / o).is_file()]
    assert not missing, missing
    assert not list((e2e.root / "results" / "tmp").iterdir()), "temporary outputs left behind"


@pytest.mark.slow
def test_second_run_has_nothing_to_do(e2e):
    assert e2e.noop.returncode == 0, e2e.noop.stderr[-3000:]
    assert "Nothing to be done" in e2e.noop.stdout + e2e.noop.stderr, e2e.noop.stdout[-3000:]


@pytest.mark.slow
def test_provenance_names_commit_rule_parameters_and_hashes(e2e):
    head = run(["git", "rev-parse", "HEAD"], cwd=e2e.root).stdout.strip()
    ns = _common_helpers(REPO)
    index = (e2e.root / "figures/README.md").read_text()
    for name in CONFIG["targets"]:
        assert f"({name}.provenance.json) (commit `{head[:10]}`)" in index, name
        prov = json.loads((e2e.root / f"figures/{name}.provenance.json").read_text())
        assert prov["git"] == {"commit": head, "dirty": False, "tree_dirty": False}, name
        assert prov["rule"] == name and prov["notebook"] == CONFIG["figures"][name]["notebook"]
        # as JSON stores them (a by-dimension mapping has string keys there)
        assert prov["parameters"] == json.loads(json.dumps(ns["entry_params"](name)))
        assert prov["config"]["sha256"] == sha256(e2e.root / "config/config.yaml")
        assert prov["inputs"][prov["notebook"]] == sha256(e2e.root / prov["notebook"])
        for rel, digest in prov["inputs"].items():
            assert digest == sha256(e2e.root / rel), rel
        assert set(prov["outputs"]) == set(outputs_of(name)[:-1])
        for rel, digest in prov["outputs"].items():
            assert digest == sha256(e2e.root / rel), rel


def _read_csv(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def _as_float(text):
    try:
        return float(text)
    except ValueError:
        return None


RTOL = 1e-12          # relative to each value ...
ZERO_FLOOR = 1e-14    # ... plus ~45 ulp of the file's largest magnitude, for values that are
                      # zero up to rounding (Im s of a real mode, HSS residuals)


def _dsmc_csvs():
    """CSV outputs of the entries that read simulation campaigns: every cell must be the same
    bits (the simulation is machine independent), except rows of theory curves."""
    return {f"figures/{o}" for n in CONFIG["targets"] for o in CONFIG["figures"][n]["outputs"]
            if "campaigns" in CONFIG["figures"][n] and o.endswith(".csv")}


def _compare_csv(rel, committed_path, new_path, exact=None):
    """``exact``: every cell the same bits except theory rows (default: the DSMC entries' CSVs)."""
    old, new = _read_csv(committed_path), _read_csv(new_path)
    assert old[0] == new[0], f"{rel}: columns changed"
    assert len(old) == len(new), f"{rel}: {len(old)} rows committed, {len(new)} regenerated"
    numbers = [abs(v) for row in old[1:] for v in map(_as_float, row)
               if v is not None and math.isfinite(v)]
    scale = max(numbers, default=0.0)
    exact = rel in _dsmc_csvs() if exact is None else exact
    series = old[0].index("series") if "series" in old[0] else None
    for i, (ro, rn) in enumerate(zip(old[1:], new[1:]), start=2):
        row_exact = exact and not (series is not None and ro[series] == "theory")
        for col, a, b in zip(old[0], ro, rn):
            if row_exact:
                assert a == b, f"{rel}:{i} {col}: committed {a!r}, regenerated {b!r} (simulation: bit for bit)"
                continue
            fa, fb = _as_float(a), _as_float(b)
            if fa is None or fb is None:
                assert a == b, f"{rel}:{i} {col}: {a!r} != {b!r}"
            elif math.isnan(fa) or math.isinf(fa):
                assert a == b or (math.isnan(fa) and math.isnan(fb)), f"{rel}:{i} {col}"
            else:
                assert abs(fb - fa) <= RTOL * abs(fa) + ZERO_FLOOR * scale, \
                    f"{rel}:{i} {col}: committed {a}, regenerated {b}"


@pytest.mark.slow
def test_regenerated_figure_data_equal_the_committed_csv(e2e):
    """Numbers behind every target figure, regenerated from nothing, against figures/data/:
    theory at rtol 1e-12, simulation results bit for bit."""
    csvs = [o for o in target_outputs() if o.endswith(".csv")]
    assert csvs, "no figure data declared"
    assert _dsmc_csvs() <= set(csvs)
    for rel in csvs:
        committed = REPO / rel
        assert committed.is_file(), f"{rel} is declared but not committed: run the workflow"
        _compare_csv(rel, committed, e2e.root / rel)


@pytest.mark.slow
def test_regenerated_figures_are_byte_identical_to_the_committed_ones(e2e):
    figs = [o for o in target_outputs() if o.endswith((".png", ".pdf"))]
    assert figs
    differ = [rel for rel in figs if (REPO / rel).read_bytes() != (e2e.root / rel).read_bytes()]
    assert not differ, f"figures with other bytes than the committed ones: {differ}"


@pytest.mark.slow
def test_a_rebuild_on_another_machine_gives_the_committed_bytes(e2e):
    """The rebuild ran under another machine's numpy dispatch, libm variants, numba target and
    OpenBLAS kernels (every setting this CPU has something for, tests/machines.py), and every
    output - figures, tables, data - has the committed bytes (made on another CPU); CSV files
    are also held to the regression tolerance above, so a failure says by how much."""
    import machines
    assert e2e.full.returncode == 0, e2e.full.stdout[-4000:] + e2e.full.stderr[-4000:]
    assert e2e.env_extra == machines.other_machine_env(), "the rebuild did not play another machine"
    assert set(e2e.env_extra) & set(MACHINE_SETTINGS), e2e.env_extra
    outs = [o for o in target_outputs() if not o.endswith(".provenance.json") and o != "figures/README.md"]
    for rel in outs:
        if rel.endswith(".csv"):
            _compare_csv(rel, REPO / rel, e2e.root / rel)
    differ = [rel for rel in outs if (e2e.root / rel).read_bytes() != (REPO / rel).read_bytes()]
    assert not differ, f"outputs with other bytes than the committed ones: {differ}"
