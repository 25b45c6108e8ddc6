#!/usr/bin/env python
"""Run one figure notebook with papermill and write its provenance record.

    python workflow/scripts/run_notebook.py NAME --notebook notebooks/NAME.ipynb \
        --rule RULE --config config/config.yaml --inputs FILE... \
        --outputs figures/a.pdf ... --provenance figures/NAME.provenance.json \
        --executed results/logs/notebooks/NAME.ipynb \
        [--executed-output results/notebooks/NAME.ipynb] -p key value -p key value ...

Values after ``-p name`` are YAML (``-p alphas "[0.3, 0.5]"``, ``-p g_star .inf``).

Atomic outputs
--------------
The notebook never writes into ``figures/``. It gets one extra parameter, ``outdir``: a
fresh directory under ``results/tmp/`` on the same file system, where it writes its files
under the same relative names they have below ``figures/``. Only when the whole notebook
has run and the set of files it wrote is exactly the declared one are they moved into
place with ``os.replace`` (atomic per file), the provenance record last, itself written
to a temporary name and renamed. A failing notebook, a missing or an unexpected file, an
exception, SIGINT or SIGTERM leave ``figures/`` untouched and the temporary directory
removed. The one window left, a hard kill (SIGKILL, power loss) between two renames, is
closed by Snakemake: it records every running job's outputs as incomplete in
``.snakemake/incomplete/`` before the job starts and clears the mark only after the job
succeeded, so a later run reruns such a job (``rerun-incomplete: true`` in the profiles)
instead of trusting its outputs; and it deletes the outputs of a job that failed.

Pinned numerical environment
----------------------------
numpy, glibc's libm and OpenBLAS pick their floating-point kernels by CPU at run time (numpy's
AVX-512 or AVX2 loops, glibc's FMA or non-FMA exp/log/sin/pow, OpenBLAS's Haswell, SkylakeX or
Zen kernels), and the kernels differ in the last bits. So that every output is the same bits on
every x86-64 machine, the kernel runs with one choice for all of them (``pinned_numerics_env``):
numpy's baseline loops (every dispatched feature switched off), glibc's generic libm (no FMA,
AVX2), OpenBLAS's Nehalem kernels and one BLAS thread. The DSMC does not need this (its bits do
not depend on any of these, tests/test_dsmc_determinism.py); the theory's float path does.
What is left to the machine is the glibc version (libm's algorithms), which the lock cannot pin.

The kernel
----------
Whatever kernel a notebook declares (the project's ``deltamix``, for readers in JupyterLab), it
runs in an IPython kernel of the interpreter that runs this script (``sys.executable``, the
venv's Python): every kernel name resolves to that one (``ThisInterpreterKernelSpecs``), so no
kernel spec needs to be registered for the workflow, and a user's own ``python3`` spec cannot
redirect it. Figures are also shown inline in the executed notebook (matplotlib's inline
backend, which changes no rcParams: the saved PDF and PNG files are the same bytes as with Agg).

Kernel start-up race
--------------------
jupyter_client picks TCP ports for a new kernel by binding to port 0, reading the port and
closing the socket; the kernel binds it later. Two notebooks started at once by different
processes can be handed the same port in that window (jupyter_client issue #487; its
``LocalPortCache`` only protects kernels of one process), and one kernel then dies at
start-up. Here kernels talk over ZeroMQ ``ipc`` (Unix-domain sockets) whose endpoints are
files in a private directory made for this one run (``mkdtemp``), so there is no shared
name space to race for, and no lock is needed. tests/test_workflow.py starts many kernels
at once to check it.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import hashlib
import importlib.metadata
import os
import platform
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path

import yaml

from workflow_io import REPO, git_state, write_json_atomic  # this script's folder

TMP_ROOT = REPO / "results" / "tmp"


# ----------------------------------------------------------------------------- kernels
def this_interpreter_kernel_specs():
    """A kernel spec manager that resolves every kernel name to an IPython kernel of this
    interpreter (ipykernel's own spec: ``sys.executable -m ipykernel_launcher``)."""
    from ipykernel.kernelspec import RESOURCES, get_kernel_dict
    from jupyter_client.kernelspec import KernelSpec, KernelSpecManager

    class ThisInterpreterKernelSpecs(KernelSpecManager):
        def get_kernel_spec(self, kernel_name):
            return KernelSpec(resource_dir=RESOURCES, **get_kernel_dict())

    return ThisInterpreterKernelSpecs()


def ipc_kernel_manager_class(private_dir):
    """An ``AsyncKernelManager`` whose channels are Unix sockets in ``private_dir`` and whose
    kernel is this interpreter's."""
    from jupyter_client.manager import AsyncKernelManager

    class PrivateIPCKernelManager(AsyncKernelManager):
        def __init__(self, **kwargs):
            kwargs.setdefault("transport", "ipc")
            kwargs.setdefault("ip", os.path.join(private_dir, "k"))
            kwargs.setdefault("connection_file", os.path.join(private_dir, "kernel.json"))
            kwargs.setdefault("kernel_spec_manager", this_interpreter_kernel_specs())
            super().__init__(**kwargs)

    return PrivateIPCKernelManager


def pinned_numerics_env():
    """Environment variables that make numpy, libm and OpenBLAS use the same kernels on every
    x86-64 CPU (module docstring): numpy's dispatch switched off down to its baseline, glibc's
    libm variants without FMA/AVX2, OpenBLAS's Nehalem kernels, single-threaded BLAS/OpenMP."""
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:  # pragma: no cover - numpy < 2
        from numpy.core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    # what this CPU offers, plus what the caller already switched off (numpy reports those as
    # absent)
    found = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    found += [f for f in os.environ.get("NPY_DISABLE_CPU_FEATURES", "").replace(",", " ").split()
              if f not in found]
    env = {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4,-AVX512F",
           "OPENBLAS_CORETYPE": "Nehalem", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
           "MKL_NUM_THREADS": "1"}
    if found:
        env["NPY_DISABLE_CPU_FEATURES"] = " ".join(found)
    return env


def execute(notebook, executed, parameters, cwd):
    """Execute ``notebook`` with papermill, saving the executed copy to ``executed``."""
    import papermill

    # short path: AF_UNIX socket names are limited to 107 bytes
    with tempfile.TemporaryDirectory(prefix="nbk-") as private_dir:
        papermill.execute_notebook(
            str(notebook),
            str(executed),
            parameters=parameters,
            cwd=str(cwd),
            progress_bar=False,
            log_output=False,
            kernel_manager_class=ipc_kernel_manager_class(private_dir),
            # concurrent kernels must not share IPython's sqlite history file
            extra_arguments=["--HistoryManager.hist_file=:memory:"],
            shutdown_kernel="immediate",  # all cells are done; skip the graceful wait
        )


# -------------------------------------------------------------------------- provenance
def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def environment():
    packages = {}
    for dist in importlib.metadata.distributions():
        name = dist.metadata["Name"]
        if name:
            packages[name] = dist.version
    return {
        "python": sys.version,
        "implementation": platform.python_implementation(),
        "executable": sys.executable,
        "platform": platform.platform(),
        "machine": platform.machine(),
        "packages": dict(sorted(packages.items(), key=lambda kv: kv[0].lower())),
    }


def _rel(path):
    path = Path(path).resolve()
    try:
        return str(path.relative_to(REPO))
    except ValueError:
        return str(path)


# -------------------------------------------------------------------------------- main
def _split_parameters(argv):
    """Take every ``-p NAME VALUE`` out of argv verbatim (argparse would read a VALUE such
    as ``-.inf`` as an option)."""
    rest, params, i = [], [], 0
    while i < len(argv):
        if argv[i] in ("-p", "--parameter"):
            if i + 2 >= len(argv):
                raise SystemExit(f"run_notebook.py: {argv[i]} needs NAME and VALUE")
            params.append((argv[i + 1], argv[i + 2]))
            i += 3
        else:
            rest.append(argv[i])
            i += 1
    return rest, params


def parse_args(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    argv, params = _split_parameters(argv)
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                epilog="-p NAME VALUE (repeatable): papermill parameter, VALUE in YAML")
    p.add_argument("name", help="config entry (figures.<name>)")
    p.add_argument("--notebook", required=True)
    p.add_argument("--rule", required=True)
    p.add_argument("--config", required=True, help="the workflow's config file (hashed)")
    p.add_argument("--inputs", nargs="*", default=[], help="every rule input (hashed)")
    p.add_argument("--generated-inputs", nargs="*", default=[],
                   help="the inputs that are other entries' outputs of the workflow (hashed, "
                        "but not sources: they do not make the provenance dirty)")
    p.add_argument("--outputs", nargs="+", required=True,
                   help="declared outputs below --figures-dir, provenance excluded")
    p.add_argument("--figures-dir", default="figures")
    p.add_argument("--provenance", required=True)
    p.add_argument("--executed", required=True,
                   help="where papermill writes the executed notebook (kept if the run fails)")
    p.add_argument("--executed-output", default=None,
                   help="where a copy of the executed notebook goes when the run succeeded")
    args = p.parse_args(argv)
    args.parameter = params
    return args


def _raise_on_sigterm(signum, frame):
    raise SystemExit(128 + signum)


def main(argv=None):
    args = parse_args(argv)
    signal.signal(signal.SIGTERM, _raise_on_sigterm)  # run the clean-up below
    parameters = {k: yaml.safe_load(v) for k, v in args.parameter}
    if "outdir" in parameters:
        raise ValueError("parameter 'outdir' is reserved for run_notebook.py")

    figures_dir = Path(args.figures_dir).resolve()
    targets = [Path(o).resolve() for o in args.outputs]
    relnames = [t.relative_to(figures_dir) for t in targets]  # ValueError if outside
    executed = Path(args.executed).resolve()
    executed.parent.mkdir(parents=True, exist_ok=True)
    executed_out = Path(args.executed_output).resolve() if args.executed_output else executed

    # Library imports in the kernel: the checkout's lib/ first; a headless backend.
    env_path = os.environ.get("PYTHONPATH", "")
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO / "lib"), env_path) if p)
    os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"  # headless, inline
    os.environ.setdefault("SOURCE_DATE_EPOCH", "0")  # reproducible PDF metadata
    pinned = pinned_numerics_env()
    os.environ.update(pinned)                          # the kernel inherits them

    TMP_ROOT.mkdir(parents=True, exist_ok=True)
    # debris of an earlier run of this entry killed by SIGKILL (Snakemake's lock on the
    # working directory means no other run of this entry is going on now)
    prefix = f"{args.rule}-{args.name}-"  # one job of the workflow (both d = 2 and d = 3 run)
    for stale in TMP_ROOT.glob(f"{prefix}*"):
        shutil.rmtree(stale, ignore_errors=True)
    outdir = Path(tempfile.mkdtemp(prefix=prefix, dir=TMP_ROOT))
    start_wall = _dt.datetime.now(_dt.timezone.utc)
    t0 = time.perf_counter()
    try:
        generated = set(args.generated_inputs)
        git = git_state([*(i for i in args.inputs if i not in generated), args.notebook,
                         args.config, __file__, REPO / "Snakefile", REPO / "workflow"])
        # hashed before the run: what was executed, even if a file changes meanwhile
        inputs = {_rel(i): sha256(i) for i in sorted(set(args.inputs) | {args.notebook})}
        config = {"path": _rel(args.config), "sha256": sha256(args.config)}
        execute(args.notebook, executed, {**parameters, "outdir": str(outdir)},
                cwd=Path(args.notebook).resolve().parent)
        written = {p.relative_to(outdir) for p in outdir.rglob("*") if p.is_file()}
        missing = sorted(map(str, set(relnames) - written))
        extra = sorted(map(str, written - set(relnames)))
        if missing or extra:
            raise RuntimeError(f"{args.notebook}: outputs differ from the declared ones in "
                               f"the config: missing {missing}, undeclared {extra}")
        end_wall = _dt.datetime.now(_dt.timezone.utc)
        record = {
            "name": args.name,
            "rule": args.rule,
            "notebook": _rel(args.notebook),
            "executed_notebook": _rel(executed_out),
            "git": git,
            "parameters": parameters,
            "config": config,
            "inputs": inputs,
            "runner": {"path": _rel(__file__), "sha256": sha256(__file__)},
            "environment": {**environment(), "pinned_numerics": pinned},
            "start": start_wall.isoformat(),
            "end": end_wall.isoformat(),
            "duration_s": round(time.perf_counter() - t0, 3),
            "outputs": {_rel(t): sha256(outdir / r) for t, r in zip(targets, relnames)},
        }
        for target, rel in zip(targets, relnames):
            target.parent.mkdir(parents=True, exist_ok=True)
            os.replace(outdir / rel, target)
        if executed_out != executed:
            executed_out.parent.mkdir(parents=True, exist_ok=True)
            tmp = executed_out.with_name(f".{executed_out.name}.tmp{os.getpid()}")
            shutil.copyfile(executed, tmp)
            os.replace(tmp, executed_out)
        write_json_atomic(args.provenance, record)
    finally:
        shutil.rmtree(outdir, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
