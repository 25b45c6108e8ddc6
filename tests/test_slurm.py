"""The cluster path on a real Slurm, not only as a dry run (issue 15 item 3).

A single-node Slurm 22.05 (munged, slurmctld, slurmd; tests/slurm_cluster.py) is started for
this module with its files under a temporary directory and this machine's real CPU count and
memory (`slurmd -C`). In a copy of the repository (git ls-files, as the end-to-end test does),
`snakemake --workflow-profile workflow/profiles/slurm --jobs 3` builds a few points of the ci
simulation set, each its own `sbatch` job with its campaign's resources, in the partition that
the profile names (the copy's profile gets `slurm_partition`, the line a user fills in for their
cluster, and `slurm-status-command: squeue` for a cluster without an accounting database; no
account); the test partition is not a default one, so a job reaches it only through the
profile).
The same points are run locally by the rule's script (workflow/scripts/dsmc_point.py) and the
result files must be the same bytes. Then the daemons are stopped by their pids.

Slurm and munge come from Debian (`make slurm`, run by `make test`; this module runs it too when
the programs are missing and this is root with apt-get). Without them the tests are skipped with
a loud reason; on CI (CI set) that is a failure instead.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import pytest
import yaml

from slurm_cluster import SingleNodeSlurm, missing_programs  # noqa: E402
from test_workflow import SNAKEMAKE, _repository_files, run  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "workflow" / "scripts"))
import dimension  # noqa: E402  (workflow/scripts/dimension.py)

CONFIG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
PROFILE = "workflow/profiles/slurm"
PARTITION = "deltamix"
# Three cheap points of the ci set (about 2-5 s of CPU each), two mixtures.
CAMPAIGN = "hss"
POINTS = ("b_alpha0.5_N1000", "b_alpha0.7_N1000", "c_alpha0.5_N1000")
SNAKEMAKE_TIMEOUT_S = 600


def result_file(point):
    return f"results/dsmc/ci/{CAMPAIGN}/{point}.json"


# ------------------------------------------------------------------------- installation
def need_slurm():
    """Install Debian's Slurm and munge with `make slurm` when they are missing and this is root
    with apt-get; skip loudly (fail on CI) if they are still missing or this is not root.
    Returns the install's wall time (0 if nothing was installed)."""
    t0 = time.perf_counter()
    installed = 0.0
    root_with_apt = os.geteuid() == 0 and shutil.which("apt-get") and shutil.which("make")
    if missing_programs() and root_with_apt:
        res = subprocess.run(["make", "-s", "slurm"], cwd=REPO, capture_output=True, text=True,
                             timeout=600, stdin=subprocess.DEVNULL)
        installed = time.perf_counter() - t0
        print(f"\nmake slurm ({installed:.1f} s): {res.stdout.strip()} {res.stderr.strip()}")
    missing = missing_programs()
    reason = None
    if missing:
        reason = (f"{', '.join(missing)} not installed, so the Slurm test cannot run; `make test` "
                  "installs Debian's slurmctld, slurmd, slurm-client and munge with apt-get when "
                  "it runs as root (`make slurm`), or run `apt-get install slurmctld slurmd "
                  "slurm-client munge`")
    elif os.geteuid() != 0:
        reason = "the Slurm test starts slurmd, which must run as root; run it as root"
    if reason:
        if os.environ.get("CI"):
            pytest.fail(f"{reason}. On CI this is an error, not a skip.")
        pytest.skip(f"SLURM TEST SKIPPED: {reason}.")
    return installed


# ------------------------------------------------------------------------------ the run
@dataclass
class SlurmRun:
    root: Path                        # the copy of the repository
    local: Path                       # the points run locally (dsmc_point.py)
    smk: SnakemakeRun                 # snakemake with the slurm profile
    submitted: dict                   # Slurm job id -> Snakemake job id (the executor's log)
    jobs: dict                        # Slurm job id -> `scontrol show job` fields
    completed: list                   # `sacct -c` (jobcomp/filetxt) rows
    submit_rpcs: list                 # job ids of slurmctld's "_slurm_rpc_submit_batch_job"
    node: dict                        # the node's `slurmd -C` description
    pids: dict                        # daemon -> pid
    stopped: dict = field(default_factory=dict)   # daemon -> exit code after stop()
    alive: dict = field(default_factory=dict)     # daemon -> still running after stop()
    times: dict = field(default_factory=dict)


def _copy_repository(root):
    for f in _repository_files():
        (root / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(REPO / f, root / f)


# The copy's profile is filled in as README "Running on a cluster" tells a user to: this cluster's
# partition, and the status command of a cluster without an accounting database (no account is
# set: the executor then submits without -A).
PROFILE_SITE_LINES = {
    "  # slurm_partition: <partition>": f"  slurm_partition: {PARTITION}",
    "# slurm-status-command: squeue": "slurm-status-command: squeue",
}


def _point_the_profile_at_this_cluster(root):
    path = root / PROFILE / "config.yaml"
    text = path.read_text()
    for commented, line in PROFILE_SITE_LINES.items():
        assert commented in text, f"{PROFILE}/config.yaml has no line {commented.strip()!r}"
        text = text.replace(commented, line)
    path.write_text(text)


def local_run(root, point, out_dir, env):
    """The point run by the rule's script, without Slurm; returns its wall time."""
    t0 = time.perf_counter()
    res = run([sys.executable, "workflow/scripts/dsmc_point.py", "--config", "config/config.yaml",
               "--campaign", CAMPAIGN, "--set", "ci", "--dim", "2", "--point", point,
               "--out", str(out_dir / f"{point}.json")], cwd=root, env=env)
    assert res.returncode == 0, res.stderr[-3000:]
    return time.perf_counter() - t0


class SnakemakeRun:
    """`snakemake --workflow-profile workflow/profiles/slurm --jobs 3 <the points' files>` in
    the background; `wait()` ends it (SIGTERM, our own pid: Snakemake then cancels its jobs)
    if it is not done within the timeout (at once with timeout 0)."""

    def __init__(self, root, env):
        self.cmd = [*SNAKEMAKE, "--workflow-profile", PROFILE, "--jobs", "3",
                    # the first status check after 2 s, not 40 (the jobs take seconds here)
                    "--slurm-init-seconds-before-status-checks", "2",
                    *map(result_file, POINTS)]
        self.output = root.parent / "snakemake.log"
        self.t0 = time.perf_counter()
        with open(self.output, "w") as f:
            self.proc = subprocess.Popen(self.cmd, cwd=root, env=env, stdout=f,
                                         stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)

    def wait(self, timeout):
        try:
            if timeout <= 0:
                raise subprocess.TimeoutExpired(self.cmd, 0)
            self.proc.wait(max(1.0, timeout - (time.perf_counter() - self.t0)))
        except subprocess.TimeoutExpired:
            self.proc.terminate()
            try:
                self.proc.wait(60)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.seconds = time.perf_counter() - self.t0
        self.returncode = self.proc.returncode
        self.log = self.output.read_text(errors="replace")


@pytest.fixture(scope="module")
def slurm_run(tmp_path_factory):
    install_s = need_slurm()
    root = tmp_path_factory.mktemp("slurm") / "repo"
    local = root.parent / "local"
    local.mkdir(parents=True)
    _copy_repository(root)
    _point_the_profile_at_this_cluster(root)
    cluster = SingleNodeSlurm(partition=PARTITION)
    # both runs compile (or load) the numba kernels into the same cache
    env = dict(cluster.env, NUMBA_CACHE_DIR=str(cluster.base / "numba-cache"))
    times = {"install": install_s}
    try:
        times["start"] = cluster.start()
        # first alone: it fills the numba cache for all runs; then the other two side by side
        times["local"] = [local_run(root, POINTS[0], local, env)]
        with ThreadPoolExecutor(max_workers=2) as pool:
            times["local"] += list(pool.map(lambda p: local_run(root, p, local, env), POINTS[1:]))
        # then Slurm alone: the plugin checks the jobs' status at 2, 14, 36, 68, ... s (each
        # interval 10 s longer than the last while no job has finished), so jobs that do not
        # compete with the local runs are seen done one or two checks earlier
        smk = SnakemakeRun(root, env)
        smk.wait(SNAKEMAKE_TIMEOUT_S)
        times["slurm"] = smk.seconds
        submitted = {s: j for j, s in re.findall(
            r"Job (\d+) has been submitted with SLURM jobid (\d+)", smk.log)}
        jobs = {s: cluster.job(s) for s in submitted}
        completed = cluster.completed_jobs()
        rpcs = re.findall(r"_slurm_rpc_submit_batch_job: JobId=(\d+)",
                          (cluster.base / "log" / "slurmctld.log").read_text())
        out = SlurmRun(root, local, smk, submitted, jobs, completed, rpcs, dict(cluster.node),
                       {n: p.pid for n, p in cluster.procs.items()}, times=times)
        if smk.returncode != 0:
            print(smk.log[-5000:], cluster.logs())
    finally:
        t0 = time.perf_counter()
        stopped = cluster.stop()
        times["stop"] = time.perf_counter() - t0
    out.stopped, out.alive = stopped, cluster.alive()
    print(f"\nSlurm test: install {install_s:.1f} s, cluster start {times['start']:.1f} s, "
          f"{len(POINTS)} points locally {', '.join(f'{t:.1f}' for t in times['local'])} s, "
          f"on Slurm {times['slurm']:.1f} s (snakemake --jobs 3; the jobs' run times "
          f"{', '.join(j.get('RunTime', '?') for j in out.jobs.values())}), stop "
          f"{times['stop']:.1f} s; load average {os.getloadavg()[0]:.1f}; files under "
          f"{cluster.base}")
    if out.smk.returncode == 0:
        shutil.rmtree(cluster.base, ignore_errors=True)   # else kept: the daemons' logs
    return out


# ------------------------------------------------------------------------------ the tests
def _resources(campaign):
    """threads, mem_mb, runtime of a point of the campaign's ci set (dsmc.smk point_resource)."""
    spec = CONFIG["dsmc_campaigns"][campaign]["sets"]["ci"]["resources"]
    want = dict(CONFIG["default_resources"], **spec)
    return want["threads"], want["mem_mb"], want["runtime"]


def test_the_chosen_points_are_points_of_the_ci_set():
    from deltamix.dsmc.campaigns import points
    spec = dimension.campaign_spec(CONFIG, CAMPAIGN, 2)
    names = {p.name for p in points(CAMPAIGN, spec, "ci")}
    assert set(POINTS) <= names and len(set(POINTS)) >= 3, sorted(names)


@pytest.mark.slow
def test_the_slurm_profile_builds_the_points(slurm_run):
    r = slurm_run
    assert r.smk.returncode == 0, r.smk.log[-6000:]
    missing = [p for p in POINTS if not (r.root / result_file(p)).is_file()]
    assert not missing, missing


@pytest.mark.slow
def test_every_point_was_its_own_sbatch_job_with_its_campaigns_resources(slurm_run):
    r = slurm_run
    threads, mem_mb, runtime = _resources(CAMPAIGN)
    assert threads <= int(r.node["CPUs"]) and mem_mb <= int(r.node["RealMemory"]), r.node
    # the executor's log: one Slurm job per point; slurmctld received each as a batch job
    assert len(r.submitted) == len(POINTS), r.smk.log[-3000:]
    assert sorted(r.submit_rpcs) == sorted(r.submitted), (r.submit_rpcs, r.submitted)
    seen = set()
    for jobid, job in r.jobs.items():
        assert job["JobState"] == "COMPLETED" and job["ExitCode"] == "0:0", job
        assert job["Partition"] == PARTITION and job["Account"] == "(null)", job
        assert job["NumCPUs"] == str(threads), job
        assert job["MinMemoryNode"] == f"{mem_mb}M", job
        assert job["TimeLimit"] == f"00:{runtime:02d}:00", job
        assert job["NodeList"] == r.node["NodeName"], job
        # the executor's comment names the rule and the wildcards (campaign_point)
        m = re.fullmatch(rf"rule_dsmc_point_wildcards_{CAMPAIGN}_(\S+)", job["Comment"])
        assert m, job["Comment"]
        seen.add(m.group(1))
    assert seen == set(POINTS), seen
    # the job completion log (jobcomp/filetxt, read by `sacct -c`) lists the same jobs
    done = {row["JobID"]: row for row in r.completed}
    assert set(done) == set(r.submitted), (sorted(done), sorted(r.submitted))
    for row in done.values():
        assert row["State"] == "COMPLETED" and row["Partition"] == PARTITION, row
        assert row["NCPUS"] == str(threads) and row["Timelimit"] == str(runtime), row


@pytest.mark.slow
def test_points_run_on_slurm_are_the_same_bytes_as_run_locally(slurm_run):
    r = slurm_run
    for p in POINTS:
        on_slurm = (r.root / result_file(p)).read_bytes()
        local = (r.local / f"{p}.json").read_bytes()
        assert on_slurm == local, f"{p}: the Slurm job's result differs from the local run's"


@pytest.mark.slow
def test_the_daemons_started_for_the_test_are_stopped_by_pid(slurm_run):
    r = slurm_run
    assert set(r.stopped) == {"munged", "slurmctld", "slurmd"}, r.stopped
    assert r.alive == {"munged": False, "slurmctld": False, "slurmd": False}, r.alive
    for name, pid in r.pids.items():
        assert not Path(f"/proc/{pid}").exists(), f"{name} (pid {pid}) still exists"
    assert r.stopped == {"munged": 0, "slurmctld": 0, "slurmd": 0}, r.stopped
