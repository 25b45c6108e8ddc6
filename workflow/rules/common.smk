# Helpers shared by the rules: which library files a notebook depends on, the entry's
# parameters and resources, and the papermill command line.
import ast
import functools
import json
import shlex
import sys
from pathlib import Path

import yaml

PYTHON = sys.executable  # kernels run in this interpreter too (papermill's native kernel)
LIB = Path("lib")
PACKAGE = "deltamix"
RUNNER = "workflow/scripts/run_notebook.py"

try:
    _ROOT = Path(workflow.basedir)
except NameError:  # common.smk executed on its own (tests pass __file__)
    _ROOT = Path(__file__).resolve().parents[2]
if str(_ROOT / "workflow" / "scripts") not in sys.path:
    sys.path.insert(0, str(_ROOT / "workflow" / "scripts"))
import dimension  # noqa: E402  (workflow/scripts/dimension.py: the d = 2 / d = 3 overlays)

# `snakemake --config dim=3` selects what `rule all` builds; the rules of both dimensions are
# always defined (the site shows both), each dimension with its own folders and parameters:
# the config's overlay `dimensions: {d: ...}` applied (dimension.apply_overlay).
DIM = dimension.check_dim(config.get("dim", dimension.PAPER_DIM))
DIMS = dimension.DIMS
LAYOUT = {d: dimension.layout(config, d) for d in DIMS}
CONFIG_FOR = {d: dimension.apply_overlay(config, d) for d in DIMS}


# ---------------------------------------------------------------- library dependencies
def _module_of(path):
    """lib/deltamix/a/b.py -> 'deltamix.a.b'; lib/deltamix/a/__init__.py -> 'deltamix.a'."""
    parts = list(path.relative_to(LIB).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imported(tree, modname, is_package):
    """Absolute names of every module that the statements in `tree` import."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:  # relative import, resolved against the importing module
                base = modname.split(".")
                base = base[: len(base) - node.level + (1 if is_package else 0)]
                stem = ".".join(base + ([node.module] if node.module else []))
            else:
                stem = node.module or ""
            names.add(stem)
            names.update(f"{stem}.{alias.name}" for alias in node.names)
    return names


def _library_graph():
    """{modname: (path, imported names)} for every module of the package."""
    graph = {}
    for path in sorted((LIB / PACKAGE).rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        modname = _module_of(path)
        try:
            tree = ast.parse(path.read_text(), str(path))
        except (SyntaxError, UnicodeDecodeError):
            tree = ast.Module(body=[], type_ignores=[])  # still an input; imports unknown
        graph[modname] = (path, _imported(tree, modname, path.name == "__init__.py"))
    return graph


LIBRARY = _library_graph()
LIBRARY_DATA = sorted(  # non-Python files shipped in the package (tables, ...)
    str(p) for p in (LIB / PACKAGE).rglob("*")
    if p.is_file() and p.suffix not in (".py", ".pyc") and "__pycache__" not in p.parts
)


def library_closure(names):
    """Library files that importing `names` executes (packages' __init__ included)."""
    seen, todo = set(), list(names)
    while todo:
        name = todo.pop()
        parts = name.split(".")
        for i in range(1, len(parts) + 1):  # importing a.b.c runs a, a.b, a.b.c
            modname = ".".join(parts[:i])
            if modname in LIBRARY and modname not in seen:
                seen.add(modname)
                todo.extend(LIBRARY[modname][1])
    return sorted(str(LIBRARY[m][0]) for m in seen)


def notebook_code(notebook):
    """The Python source of a notebook's code cells, IPython magics and shell lines dropped."""
    cells = json.loads(Path(notebook).read_text())["cells"]
    lines = []
    for cell in cells:
        if cell["cell_type"] == "code":
            source = "".join(cell["source"])
            lines += [l for l in source.splitlines() if not l.lstrip().startswith(("%", "!"))]
    return "\n".join(lines)


def library_inputs(notebook):
    """Library files a notebook depends on: editing one reruns exactly the affected outputs.

    A notebook that cannot be read or parsed depends on the whole library (safe side).
    """
    try:
        tree = ast.parse(notebook_code(notebook))
    except (OSError, ValueError, KeyError, SyntaxError):
        return sorted(str(p) for p, _ in LIBRARY.values()) + LIBRARY_DATA
    names = {n for n in _imported(tree, "", False) if n.split(".")[0] == PACKAGE}
    return library_closure(names) + (LIBRARY_DATA if names else [])


# ---------------------------------------------------------------- entries of the config
def entry(name):
    return config["figures"][name]


def entry_names(d):
    """The entries built for dimension d (dimension.entries)."""
    return dimension.entries(config, d)


def entry_targets(d):
    """config['targets'] that are built for dimension d."""
    return dimension.targets(config, d)


def rule_name(name, d):
    return f"{name}{LAYOUT[d].suffix}"


def campaign(c, d=dimension.PAPER_DIM):
    """A campaign's definition for dimension d (its overlay applied)."""
    return CONFIG_FOR[d]["dsmc_campaigns"][c]


def entry_params(name, d=dimension.PAPER_DIM):
    """The papermill parameters of an entry for dimension d (its overlay applied). Entries
    that read simulation campaigns also get `dsmc_set` (the active parameter set) and
    `campaigns` (the definitions they read)."""
    e = entry(name)
    params = dict(CONFIG_FOR[d]["figures"][name].get("params", {}))
    if "campaigns" in e:
        params["dsmc_set"] = config["dsmc_set"]
        params["campaigns"] = {c: campaign(c, d) for c in e["campaigns"]}
    return params


def entry_resources(name):
    res = dict(config["default_resources"])
    res.update(entry(name).get("resources", {}))
    return res


@functools.cache
def declared_outputs():
    """Every output any entry declares, in every dimension (computed once per parse)."""
    return frozenset(o for d in DIMS for n in entry_names(d) for o in entry_outputs(n, d))


def entry_extra_inputs(name):
    """Files an entry depends on besides its notebook and the library: `extra_inputs`, a list
    of paths or glob patterns relative to the repository (e.g. a committed reference run). A
    path that another entry declares as an output is taken as it is, so that Snakemake builds
    that entry first (also from nothing, when the file does not exist yet). A pattern that
    matches no file is an error (the dependency would silently vanish)."""
    files = []
    generated = entry_generated_inputs(name)
    for pattern in entry(name).get("extra_inputs", []):
        if pattern in generated:
            files.append(pattern)
            continue
        found = sorted(str(p) for p in Path().glob(pattern) if p.is_file())
        if not found:
            raise ValueError(f"{name}: extra_inputs pattern {pattern!r} matches no file")
        files += found
    return files


def entry_generated_inputs(name):
    """The extra inputs of an entry that other entries of the workflow write (not sources)."""
    return [p for p in entry(name).get("extra_inputs", []) if p in declared_outputs()]


# ------------------------------------------------------------------ simulation campaigns
DSMC_SET = config["dsmc_set"]
if DSMC_SET not in ("ci", "reference"):
    raise ValueError(f"config dsmc_set must be 'ci' or 'reference'; got {DSMC_SET!r}")
# d = 2: results/dsmc/<set>/<campaign>/<point>.json, committed figures/data/dsmc/<campaign>/;
# d = 3: the same below results/d3/ and figures/d3/ (LAYOUT).


def campaign_points(c, set_name, d=dimension.PAPER_DIM):
    """The points (deltamix.dsmc.campaigns.Point) of a campaign's parameter set in dimension
    d; [] if the campaign has no such set."""
    from deltamix.dsmc.campaigns import points
    spec = campaign(c, d)
    if set_name not in spec.get("sets", {}):
        return []
    return points(c, spec, set_name)


def point_output(c, set_name, point_name, d=dimension.PAPER_DIM):
    return str(LAYOUT[d].dsmc_results / set_name / c / f"{point_name}.json")


def committed_point(c, point_name, d=dimension.PAPER_DIM):
    return str(LAYOUT[d].dsmc_committed / c / f"{point_name}.json")


def dsmc_inputs(name, d=dimension.PAPER_DIM):
    """Simulation results an entry reads: the point files of the active set (made by the
    dsmc_point jobs) and, in the ci build, the committed reference results (source files; an
    error if one is missing)."""
    files = []
    for c in entry(name).get("campaigns", []):
        files += [point_output(c, DSMC_SET, p.name, d) for p in campaign_points(c, DSMC_SET, d)]
        if DSMC_SET == "ci":
            for p in campaign_points(c, "reference", d):
                path = committed_point(c, p.name, d)
                if not Path(path).is_file():
                    dims = "" if d == dimension.PAPER_DIM else f" dim={d}"
                    raise ValueError(f"{name}: committed reference result {path} is missing "
                                     f"(run: snakemake publish_dsmc_reference --config "
                                     f"dsmc_set=reference{dims})")
                files.append(path)
    return files


def dsmc_all_points(set_name, d=dimension.PAPER_DIM):
    """[(campaign, Point)] of every campaign with that parameter set that an entry built for d
    reads (dimension.campaigns)."""
    return [(c, p) for c in dimension.campaigns(config, d) for p in campaign_points(c, set_name, d)]


DSMC_POINTS = {(d, c, p.name): p for d in DIMS for c, p in dsmc_all_points(DSMC_SET, d)}


def point_parameters(d):
    """params function of dimension d's dsmc_point rule: everything that determines a point's
    result (a change reruns the job)."""
    def params(wildcards):
        p = DSMC_POINTS[(d, wildcards.campaign, wildcards.point)]
        return json.dumps({"engine": p.engine, "spec": p.spec, "alpha": p.alpha, "run": p.run},
                          sort_keys=True)
    return params


def point_library(wildcards):
    """Library files a point's job executes: deltamix.dsmc and its campaign's engine module
    (imported by name, so not in the import closure of deltamix.dsmc). Editing one engine
    reruns that engine's points only."""
    from deltamix.dsmc.engine import ENGINES
    engine = config["dsmc_campaigns"][wildcards.campaign]["engine"]
    return library_closure(["deltamix.dsmc", ENGINES[engine].module])


def point_resource(key):
    """threads / mem_mb / runtime of a point's job: its campaign set's `resources`."""
    def resource(wildcards):
        spec = config["dsmc_campaigns"][wildcards.campaign]["sets"][DSMC_SET].get("resources", {})
        return spec.get(key, config["default_resources"][key])
    return resource


def entry_outputs(name, d=dimension.PAPER_DIM):
    """Declared outputs of an entry, its provenance record last."""
    return [str(LAYOUT[d].figures / o) for o in entry(name)["outputs"]] + [provenance(name, d)]


def provenance(name, d=dimension.PAPER_DIM):
    return str(LAYOUT[d].figures / f"{name}.provenance.json")


def executed_notebook(name, d=dimension.PAPER_DIM):
    return str(LAYOUT[d].notebooks / f"{name}.ipynb")


def figures_index(d=dimension.PAPER_DIM):
    return str(LAYOUT[d].figures / "README.md")


def target_outputs(d=dimension.PAPER_DIM):
    """Every output of every entry listed in config['targets'] that is built for d."""
    unknown = [t for t in config["targets"] if t not in config["figures"]]
    if unknown:
        raise ValueError(f"config targets {unknown} have no entry under 'figures'")
    return [o for t in entry_targets(d) for o in entry_outputs(t, d)]


# ------------------------------------------------------------- the papermill command line
def papermill_args(name, d=dimension.PAPER_DIM):
    """`-p name value` for each parameter, each value as one-line YAML, shell-quoted."""
    args = []
    for key, value in entry_params(name, d).items():
        text = yaml.safe_dump(value, default_flow_style=True, sort_keys=False, width=10**9).strip()
        text = text.removesuffix("\n...").removesuffix(" ...")  # scalar document end
        args += ["-p", key, text]
    return " ".join(shlex.quote(a) for a in args)


# A constant: Snakemake evaluates a rule's `shell:` expression when the job runs, so
# everything entry-specific reaches it through {params}, never through a loop variable.
NOTEBOOK_COMMAND = (
    f"{shlex.quote(PYTHON)} {RUNNER} {{params.name}} --rule {{params.rule}}"
    f" --notebook {{input.notebook:q}} --config {shlex.quote(CONFIGFILE)}"
    " --inputs {input:q} --generated-inputs {params.generated:q} --outputs {params.outputs:q}"
    ' --figures-dir "$(dirname {output.provenance:q})"'  # figures/ or figures/d3/
    " --provenance {output.provenance:q} --executed {log.notebook:q}"
    " --executed-output {output.executed:q}"
    " {params.papermill}"
)


# ------------------------------------------------------------------ the Snakemake report
# `snakemake --report results/report.html`: every figure (PNG) and every table or figure data
# (CSV) of every entry, with the caption workflow/report/entry.rst (the entry's caption, its
# notebook and the parameters it was made with), its category (config `category`: paper
# figure, table, simulation, check) and the dimension as subcategory.
REPORT_CAPTION = "../report/entry.rst"   # relative to workflow/rules/ (where the rules are)
CATEGORIES = {"paper figure": "Paper figures", "table": "Tables", "simulation": "Simulations",
              "check": "Checks"}


def report_category(name):
    cat = entry(name).get("category")
    if cat not in CATEGORIES:
        raise ValueError(f"{name}: config category must be one of {sorted(CATEGORIES)}; got {cat!r}")
    return CATEGORIES[cat]


def report_outputs(name, d=dimension.PAPER_DIM):
    """The entry's declared outputs (provenance excluded), PNGs and CSVs marked for the report."""
    out = []
    for rel, path in zip(entry(name)["outputs"], entry_outputs(name, d)[:-1]):
        kind = {".png": "figure", ".csv": "data"}.get(Path(rel).suffix)
        if kind is None:
            out.append(path)
            continue
        # "kind" first: the report turns any later label with exactly two values, each on half
        # of a subcategory's files, into a toggle, which breaks its page when the values do not
        # pair up (Tables: two entries, two files); entry and file always vary together, so
        # neither is made a toggle alone.
        out.append(report(path, caption=REPORT_CAPTION, category=report_category(name),
                          subcategory=f"d = {d}",
                          labels={"kind": kind, "entry": name, "file": Path(rel).name,
                                  "d": str(d)}))
    return out


def parameter_summary(name, d=dimension.PAPER_DIM):
    """{parameter: short text} for the report's caption: campaign definitions by name."""
    out = {}
    for key, value in entry_params(name, d).items():
        if key == "campaigns":
            runs = sorted({json.dumps(s.get("run", {}), sort_keys=True)
                           for spec in value.values() for s in spec.get("sets", {}).values()})
            value = f"{', '.join(value)} (runs: {'; '.join(runs)})"
        out[key] = yaml.safe_dump(value, default_flow_style=True, width=10**9).strip().removesuffix("\n...")
    return out


# ----------------------------------------------------------------------------- the site
def site_inputs():
    """What the site shows, both dimensions: executed notebooks, provenance, every output."""
    files = {"executed": [], "provenance": [], "outputs": []}
    for d in DIMS:
        for t in entry_targets(d):
            files["executed"].append(executed_notebook(t, d))
            files["provenance"].append(provenance(t, d))
            files["outputs"] += entry_outputs(t, d)[:-1]
    return files
