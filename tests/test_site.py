"""The reproduction as a reader sees it, in a real browser (issue 12).

* The site (`snakemake site`, `make site`) is built in the end-to-end copy of the repository
  (tests/conftest.py::e2e, where the d = 2 workflow already ran): this also runs the d = 3
  build from nothing, whose figures must be the committed figures/d3/ bytes.
* Headless Chromium (Debian's package, driven over the DevTools protocol, tests/browser.py)
  loads every page from file:// and requires no console error, no failed load, every formula
  typeset by MathJax (no raw "$" left in the visible text, no MathJax error) and every internal
  link resolving to a file of the site.
* `make lab` on a free port with a token: JupyterLab opens a notebook with the project's kernel,
  runs all its cells through the UI, and the figure appears with no error output.

Screenshots (results/screenshots/) are kept as artefacts. Without chromium (not root, no apt)
these tests are skipped with a loud reason; on CI (CI set) that is a failure instead.
"""
from __future__ import annotations

import json
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.parse
import urllib.request
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "workflow" / "scripts"))

from browser import Chromium, chromium_path  # noqa: E402
from deltamix.claims import MIME_TYPE as CLAIMS_MIME  # noqa: E402
from dimension import targets  # noqa: E402  (workflow/scripts/dimension.py)
from test_workflow import SNAKEMAKE, _compare_csv, _dsmc_csvs, run  # noqa: E402

CONFIG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
ARTEFACTS = REPO / "results" / "screenshots"


def need_chromium():
    if chromium_path() is None:
        msg = ("chromium is not installed, so the browser tests cannot run; `make test` installs "
               "Debian's chromium with apt-get when it runs as root (`make browser`), or run "
               "`apt-get install chromium`")
        if os.environ.get("CI"):
            pytest.fail(f"{msg}. On CI this is an error, not a skip.")
        pytest.skip(f"BROWSER TESTS SKIPPED: {msg}.")


def d3_targets():
    return targets(CONFIG, 3)


# ------------------------------------------------------------------------------- the site
@pytest.fixture(scope="session")
def site(e2e):
    """The copy in which the e2e rebuild (targets `all site`) built d = 2, d = 3 and the site."""
    assert e2e.full.returncode == 0, e2e.full.stdout[-4000:] + e2e.full.stderr[-4000:]
    assert (e2e.root / "results" / "site" / "index.html").is_file()
    return e2e.root


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    need_chromium()
    with Chromium(tmp_path_factory.mktemp("chromium")) as b:
        yield b


@pytest.mark.slow
def test_d3_build_from_nothing_gives_the_committed_d3_outputs(site):
    """`--config dim=3`'s outputs (built from nothing by the e2e rebuild, under another machine's
    settings, together with d = 2 and the site) are the committed figures/d3/:
    figures byte for byte, data at the regression test's tolerance (simulations bit for bit)."""
    dsmc = {Path(p).name for p in _dsmc_csvs()}
    for name in d3_targets():
        for out in CONFIG["figures"][name]["outputs"]:
            rel = f"figures/d3/{out}"
            committed, new = REPO / rel, site / rel
            assert committed.is_file(), f"{rel} is not committed: run snakemake --config dim=3"
            if out.endswith((".png", ".pdf")):
                assert committed.read_bytes() == new.read_bytes(), f"{rel}: other bytes"
            elif out.endswith(".csv"):
                _compare_csv(rel, committed, new, exact=Path(out).name in dsmc)
        prov = json.loads((site / f"figures/d3/{name}.provenance.json").read_text())
        assert prov["rule"] == f"{name}_d3"
        if "dim" in prov["parameters"]:
            assert prov["parameters"]["dim"] == 3, name
        for c in prov["parameters"].get("campaigns", {}).values():
            assert {s["run"]["dim"] for s in c["sets"].values()} == {3}, name


def _claims(executed):
    nb = json.loads(Path(executed).read_text())
    last = [c for c in nb["cells"] if c["cell_type"] == "code"][-1]
    for out in last.get("outputs", []):
        if CLAIMS_MIME in out.get("data", {}):
            return out["data"][CLAIMS_MIME]
    return None


@pytest.mark.slow
def test_claims_are_asserted_for_d2_and_reported_for_d3(site):
    """The paper's claims hold, asserted, in d = 2 and are reported in d = 3; an entry that
    re-evaluates them with another theory (the converged Sonine figures: a `mode` saying so)
    reports them in both dimensions, the same claims."""
    seen = reevaluated = 0
    for name in d3_targets():
        v2 = _claims(site / "results" / "notebooks" / f"{name}.ipynb")
        v3 = _claims(site / "results" / "d3" / "notebooks" / f"{name}.ipynb")
        assert (v2 is None) == (v3 is None), name
        if v2 is None:
            continue
        assert [c["claim"] for c in v3["claims"]] == [c["claim"] for c in v2["claims"]], name
        if v2["mode"] and "re-evaluated" in v2["mode"]:
            reevaluated += 1
            assert not v2["enforced"] and not v3["enforced"] and v3["n"] == v2["n"] > 0, name
            assert "re-evaluated" in (v3["mode"] or ""), (name, v3["mode"])
            continue
        seen += 1
        assert v2["enforced"] and v2["n_hold"] == v2["n"] > 0, (name, v2)
        assert not v3["enforced"] and v3["n"] == v2["n"], (name, v3)
    assert seen >= 7 and reevaluated >= 4, (seen, reevaluated)


def _pages(root):
    """Every HTML page of the site built in ``root``, relative to the site."""
    site_dir = root / "results" / "site"
    return sorted(p.relative_to(site_dir).as_posix() for p in site_dir.rglob("*.html"))


@pytest.mark.slow
def test_site_has_every_page(site):
    pages = set(_pages(site))
    want = {"index.html", "findings.html", "docs/index.html"}
    want |= {f"notebooks/{t}.html" for t in CONFIG["targets"]}
    want |= {f"d3/notebooks/{t}.html" for t in d3_targets()}
    want |= {f"docs/{p.stem}.html" for p in (REPO / "docs").glob("*.md") if p.name != "findings.md"}
    assert want <= pages, sorted(want - pages)


# what the page shows, as text, with code, typeset math and scripts removed
VISIBLE_TEXT = """(() => {
  const body = document.body.cloneNode(true);
  body.querySelectorAll('pre, code, script, style, mjx-container, .jp-InputArea, .site-provenance')
      .forEach(e => e.remove());
  return body.innerText;
})()"""
LINKS = """Array.from(document.querySelectorAll('a[href], img[src], script[src], link[href]'))
  .map(e => e.href || e.src).filter(u => u.startsWith('file:'))"""
MATH = """({containers: document.querySelectorAll('mjx-container').length,
  errors: Array.from(document.querySelectorAll('[data-mjx-error], mjx-merror'))
               .map(e => e.getAttribute('data-mjx-error') || e.textContent)})"""
BLOCK_STARTS = """Array.from(document.querySelectorAll(
  '.jp-RenderedMarkdown p, .jp-RenderedMarkdown li, .jp-RenderedMarkdown h1, .jp-RenderedMarkdown h2, '
  + '.jp-RenderedMarkdown h3, .site-main p, .site-main li'))
  .map(e => e.innerText.trim()).filter(t => t.startsWith('#') || t.startsWith('>'))"""


@pytest.mark.slow
def test_every_page_loads_from_file_with_math_typeset_and_links_resolving(site, browser):
    root = site / "results" / "site"
    page = browser.page()
    failures = []
    for rel in _pages(site):
        url = (root / rel).as_uri()
        page.goto(url)
        page.wait_for("document.body && document.body.dataset.math", timeout=300)
        state = page.eval("document.body.dataset.math")
        text = page.eval(VISIBLE_TEXT)
        math = page.eval(MATH)
        if state != "done":
            failures.append(f"{rel}: MathJax {state}")
        failures += [f"{rel}: {p}" for p in page.problems]
        raw = re.findall(r"\$[^$\n]{0,40}", text)
        if raw:
            failures.append(f"{rel}: raw math in the visible text: {raw[:3]}")
        if math["errors"]:
            failures.append(f"{rel}: MathJax errors {math['errors'][:3]}")
        failures += [f"{rel}: a paragraph starts with a literal mark: {t[:50]!r}"
                     for t in page.eval(BLOCK_STARTS)]
        for link in page.eval(LINKS):
            path = Path(urllib.parse.unquote(urllib.parse.urlsplit(link).path))
            if not path.is_file():
                failures.append(f"{rel}: link to a missing file {path}")
            elif root.resolve() not in path.resolve().parents:
                failures.append(f"{rel}: link leaves the site: {path}")
        if rel in ("index.html", "notebooks/fig2_modes.html", "d3/notebooks/fig2_modes.html"):
            name = rel.replace("/", "-").removesuffix(".html")
            page.screenshot(ARTEFACTS / f"site-{name}.png")
    assert not failures, "\n".join(failures[:40])


@pytest.mark.slow
def test_the_gallery_shows_every_figure_with_its_claims_verdict_and_links(site, browser):
    page = browser.page()
    page.goto((site / "results" / "site" / "index.html").as_uri())
    page.wait_for("document.body.dataset.math === 'done'", timeout=300)
    info = page.eval("""Array.from(document.querySelectorAll('section.entry')).map(s => ({
        id: s.id, title: s.querySelector('h2').innerText,
        dims: Array.from(s.querySelectorAll('.dim')).map(d => ({
          head: d.querySelector('h3').innerText,
          img: d.querySelectorAll('img').length,
          imgs_loaded: Array.from(d.querySelectorAll('img')).every(i => i.complete && i.naturalWidth > 0),
          links: Array.from(d.querySelectorAll('a')).map(a => a.getAttribute('href')),
          verdict: (d.querySelector('.verdict, p') || {}).innerText || ''})),
        docs: Array.from(s.querySelectorAll('.docs-links a')).map(a => a.getAttribute('href'))}))""")
    by_id = {s["id"]: s for s in info}
    assert list(by_id) == CONFIG["targets"]
    page.eval("window.scrollTo(0, document.body.scrollHeight)")
    for name in CONFIG["targets"]:
        e, s = CONFIG["figures"][name], by_id[name]
        assert s["title"] == e["caption"]
        assert len(s["dims"]) == (2 if name in d3_targets() else 1), name
        for d, dim in zip((2, 3), s["dims"]):
            prefix = "" if d == 2 else "d3/"
            assert dim["head"].startswith(f"d = {d}"), (name, dim["head"])
            assert f"{prefix}notebooks/{name}.html" in dim["links"], (name, d)
            assert f"figures/{prefix}{name}.provenance.json" in dim["links"], (name, d)
            for out in e["outputs"]:
                if out.endswith(".csv"):
                    assert f"figures/{prefix}{out}" in dim["links"], (name, d, out)
            if any(o.endswith(".png") for o in e["outputs"]):
                assert dim["img"] >= 1, (name, d)
        if name not in ("fig_sketch",):
            assert s["docs"], f"{name}: no docs/ derivation linked"


@pytest.mark.slow
def test_a_notebook_page_shows_its_figure_outputs_and_provenance(site, browser):
    head = run(["git", "rev-parse", "HEAD"], cwd=site).stdout.strip()
    page = browser.page()
    for rel in ("notebooks/fig2_modes.html", "d3/notebooks/fig2_modes.html"):
        page.goto((site / "results" / "site" / rel).as_uri())
        page.wait_for("document.body.dataset.math === 'done'", timeout=300)
        got = page.eval("""({imgs: document.querySelectorAll('.jp-OutputArea-output img').length,
            errors: document.querySelectorAll('.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]').length,
            h1: document.querySelectorAll('.jp-RenderedMarkdown h1').length,
            prov: document.querySelector('.site-provenance').innerText})""")
        assert got["imgs"] >= 1 and got["errors"] == 0 and got["h1"] == 1, (rel, got)
        assert head in got["prov"] and "numpy" in got["prov"] and "parameters" in got["prov"]


# ------------------------------------------------------------------------- Snakemake report
REPORT_CATEGORIES = {"paper figure": "Paper figures", "table": "Tables", "simulation": "Simulations",
                     "check": "Checks"}
CLICK = """(label) => { const a = Array.from(document.querySelectorAll('a'))
    .find(e => e.innerText.trim() === label); if (a) a.click(); return !!a; }"""
ROWS = """Array.from(document.querySelectorAll('tbody tr')).map(r => Array.from(r.cells).map(c => c.innerText.trim()))
    .filter(c => c.length >= 4)"""


@pytest.mark.slow
def test_the_snakemake_report_lists_every_figure_and_table_by_category_and_dimension(site, browser):
    res = run([*SNAKEMAKE, "--report", "results/report.html", "site"], cwd=site, timeout=1800)
    assert res.returncode == 0, res.stderr[-3000:]
    want = {(name, str(d), Path(o).name, REPORT_CATEGORIES[CONFIG["figures"][name]["category"]])
            for d in (2, 3) for name in (CONFIG["targets"] if d == 2 else d3_targets())
            for o in CONFIG["figures"][name]["outputs"] if o.endswith((".png", ".csv"))}
    got = set()
    page = browser.page()
    url = (site / "results" / "report.html").as_uri()
    for category in sorted({w[3] for w in want}):
        for d in (2, 3):
            page.goto(url, timeout=300)
            page.wait_for(f"({CLICK})('{category}')", timeout=300)
            page.wait_for(f"({CLICK})('d = {d}')", timeout=300)
            page.wait_for(f"({ROWS}).length > 0", timeout=300)
            assert page.problems == [], (category, d, page.problems)
            for row in page.eval(ROWS):
                header = page.eval("Array.from(document.querySelectorAll('th')).map(t => t.innerText.trim().toLowerCase())")
                cells = dict(zip(header, row))
                got.add((cells["entry"], cells["d"], cells["file"], category))
            if (category, d) == ("Paper figures", 2):
                page.screenshot(ARTEFACTS / "report-paper-figures-d2.png")
    assert got == want, (sorted(want - got)[:10], sorted(got - want)[:10])


# ----------------------------------------------------------------------------- JupyterLab
def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


LAB_NOTEBOOK = "fig1_B.ipynb"


@pytest.mark.slow
def test_make_lab_runs_a_notebook_with_the_projects_kernel(tmp_path, browser):
    """`make lab` (the README's command) on a free port with a token; the notebook (a copy, so
    that nothing is saved into notebooks/) runs all its cells from JupyterLab's UI."""
    work = tmp_path / "lab" / "notebooks"
    work.mkdir(parents=True)
    shutil.copy(REPO / "notebooks" / LAB_NOTEBOOK, work / LAB_NOTEBOOK)
    port, token = _free_port(), secrets.token_hex(16)
    env = {k: v for k, v in os.environ.items() if not k.startswith("JUPYTER")}
    env.update(JUPYTER_CONFIG_DIR=str(tmp_path / "cfg"), JUPYTER_RUNTIME_DIR=str(tmp_path / "rt"),
               JUPYTER_DATA_DIR=str(tmp_path / "data"))
    lab_args = (f"--no-browser --ip=127.0.0.1 --port={port} --ServerApp.port_retries=0 "
                f"--IdentityProvider.token={token} --LabApp.expose_app_in_browser=True")
    log = open(tmp_path / "lab.log", "w")
    proc = subprocess.Popen(["make", "lab", f"LAB_DIR={work}", f"LAB_ARGS={lab_args}"], cwd=REPO, env=env,
                            stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 600
        while True:
            assert proc.poll() is None, (tmp_path / "lab.log").read_text()[-3000:]
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/status?token={token}", timeout=2):
                    break
            except OSError:
                assert time.monotonic() < deadline, "JupyterLab did not start"
                time.sleep(0.5)
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/kernelspecs?token={token}") as r:
            specs = json.load(r)
        assert "deltamix" in specs["kernelspecs"], specs["kernelspecs"].keys()

        page = browser.page()
        page.goto(f"http://127.0.0.1:{port}/lab/tree/{LAB_NOTEBOOK}?token={token}", timeout=300)
        panel = "window.jupyterapp && jupyterapp.shell.currentWidget"
        page.wait_for(f"{panel} && jupyterapp.shell.currentWidget.context && "
                      f"jupyterapp.shell.currentWidget.context.path === '{LAB_NOTEBOOK}' && "
                      "jupyterapp.shell.currentWidget.sessionContext.session && "
                      "jupyterapp.shell.currentWidget.sessionContext.session.kernel && "
                      "jupyterapp.shell.currentWidget.sessionContext.session.kernel.status === 'idle'",
                      timeout=600)
        kernel = page.eval("[jupyterapp.shell.currentWidget.sessionContext.session.kernel.name, "
                           "jupyterapp.shell.currentWidget.sessionContext.kernelDisplayName]")
        assert kernel[0] == "deltamix", kernel
        # the narrative as JupyterLab renders it: no literal marks, the math typeset
        page.wait_for("document.querySelectorAll('.jp-MarkdownCell mjx-container').length > 0", timeout=300)
        assert page.eval(BLOCK_STARTS) == []
        assert page.eval("document.querySelectorAll('.jp-RenderedMarkdown h1').length") == 1

        page.eval("jupyterapp.commands.execute('notebook:run-all-cells')")
        done = """(() => { const w = jupyterapp.shell.currentWidget, cells = w.content.model.cells;
            let n = 0;
            for (let i = 0; i < cells.length; i++) { const c = cells.get(i);
              if (c.type === 'code' && !c.executionCount) return false; if (c.type === 'code') n++; }
            return n > 0 && w.sessionContext.session.kernel.status === 'idle'; })()"""
        page.wait_for(done, timeout=600)
        outputs = page.eval("""(() => { const cells = jupyterapp.shell.currentWidget.content.model.cells, out = [];
            for (let i = 0; i < cells.length; i++) { const c = cells.get(i);
              if (c.type === 'code') out.push(...c.outputs.toJSON().map(o => o.output_type)); }
            return out; })()""")
        assert "error" not in outputs, outputs
        page.wait_for("document.querySelectorAll('.jp-OutputArea-output img').length > 0", timeout=300)
        time.sleep(1)
        page.screenshot(ARTEFACTS / "lab-fig1_B.png")
        assert (work.parent / "results" / "interactive" / "fig1_B.png").is_file()
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)      # make, jupyter lab and its kernels
            try:
                proc.wait(timeout=300)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=300)
        log.close()


def test_gallery_text_of_every_notebook_links_only_to_pages_of_the_site():
    """The gallery (index.html) shows each notebook's caption and claims (for
    notebooks/marginal_curves.ipynb, those it displays for each figure); their links to
    docs/ (written relative to notebooks/) must point to the site's pages, and no other
    relative link may leave the site. Fast: reads the notebooks, builds nothing (the
    end-to-end site build found this only after minutes)."""
    import nbformat

    import build_site as B
    from deltamix import marginal_figures as MF
    seen = 0
    texts = []
    for p in sorted((REPO / "notebooks").glob("*.ipynb")):
        nb = nbformat.read(p, as_version=4)
        texts += [(p.name, B.paper_caption(nb)), (p.name, B.claims_text(nb))]
    # what notebooks/marginal_curves.ipynb displays for each of its figures
    texts += [(f"marginal_curves.ipynb ({f})", str(t(f))) for f in MF.FIGURES
              for t in (MF.figure_text, MF.claims_text)]
    for name, text in texts:
        for href in re.findall(r"\]\(([^)\s]+)\)", B.gallery_links(text or "")):
            if re.match(r"^[a-z][a-z0-9+.-]*:", href) or href.startswith("#"):
                continue
            seen += 1
            target = href.split("#")[0]
            assert not target.startswith("../"), f"{name}: {href}"
            assert target == "findings.html" or (
                target.startswith("docs/") and target.endswith(".html")), f"{name}: {href}"
            if target.startswith("docs/"):
                assert (REPO / "docs" / (Path(target).stem + ".md")).exists(), href
    assert seen >= 3          # the heat-flux captions and the stability-scan claims link docs/
    assert B.gallery_links("[a](../docs/heat_flux.md#s7)") == "[a](docs/heat_flux.html#s7)"


def test_the_gallery_reads_the_caption_and_claims_a_shared_notebook_displays_for_its_figure():
    """notebooks/marginal_curves.ipynb runs for Figs. figg0, 3 and 4: its executed copy shows
    the figure's own caption and claims (deltamix.report.GalleryText), which the gallery takes
    as if they were Markdown cells; other displayed Markdown (tables) is not gallery text.
    Fast: a notebook made here, nothing executed."""
    import nbformat
    from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

    import build_site as B
    from deltamix import marginal_figures as MF

    def shown(obj):
        return new_output("display_data", data=obj._repr_mimebundle_())
    table = new_output("display_data", data={"text/markdown": "## A checks table\n> not a caption"})
    nb = new_notebook(cells=[
        new_markdown_cell("# Marginal curves\n\nNo caption here."),
        new_code_cell("display(figure_text(figure))", outputs=[table, shown(MF.figure_text("fig4"))]),
        new_markdown_cell("## The paper's claims\ngeneric"),
        new_code_cell("display(claims_text(figure))", outputs=[shown(MF.claims_text("fig4"))]),
    ])
    nb = nbformat.from_dict(nb)
    assert B.paper_caption(nb) == f"> *{MF.FIGURES['fig4'].caption}*"
    assert B.claims_text(nb) == MF.FIGURES["fig4"].claims
