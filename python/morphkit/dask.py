"""morphkit.dask: a batch manifest on a dask.distributed cluster (docs/batch.md).

``run(manifest, client)`` checks the manifest here, then submits one task per valid line; each
task runs that line on a worker exactly as ``morphkit batch MANIFEST --line N`` does (in a child
process of its own, skipped when its outputs are up to date), reading the inputs and writing the
outputs at the manifest's paths, so the workers must share the manifest's folder (a cluster's
shared file system). Outputs are written atomically and are the same bytes wherever a job runs, so
a task the scheduler runs again (its worker died) writes the same file. Needs Debian's
python3-distributed (or ``pip install distributed``).
"""

import json as _json
import os as _os

from . import UsageError, _finish, _morphkit, _path, batch as _batch

__all__ = ["run"]


def _job(manifest, line, force, cores, job_timeout, job_memory):
    """One manifest line on a worker: its report dict."""
    return _batch(manifest, jobs=1, force=force, lines=[line], cores=cores, job_timeout=job_timeout,
                  job_memory=job_memory)[0]


def _lost(manifest, line, error):
    """The report line of a task that never returned one (its workers kept dying)."""
    message = f"the Dask task of this line failed: {error!r}"
    return {"line": line, "command": "", "status": "failed", "exitCode": 1, "output": "",
            "message": f"{manifest}:{line}: {message}",
            "error": {"kind": "input", "file": manifest, "line": line, "option": "", "message": message,
                      "advice": "see the Dask worker logs"},
            "hash": "", "files": [], "outputBytes": 0, "warnings": [], "seconds": 0.0, "threads": 0}


def run(manifest, client, *, force=False, retries=2, job_timeout=0, job_memory=0, cores=None):
    """Run every line of ``manifest`` (a .jsonl path on the shared file system) as one task on
    ``client`` (a dask.distributed Client). Returns the report dicts in manifest order, as
    morphkit.batch() and ``morphkit batch --report`` give them; bad lines are reported as there.

    force: rebuild up-to-date outputs. retries: how often a task whose worker failed is run again
    (on top of the scheduler's own rescheduling of tasks on a worker that died). job_timeout,
    job_memory: as morphkit.batch(). cores: what each job's threads x the cluster's worker threads
    stay within (default: this machine's cores divided by the cluster's threads, at least 1)."""
    manifest = _os.path.abspath(_path(manifest, "manifest"))
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise UsageError(f"retries must be an int >= 0, not {retries!r}", option="retries")
    valid, invalid = _finish(_morphkit.batch_plan(manifest))
    if not (hasattr(client, "submit") and hasattr(client, "nthreads")):
        raise UsageError(f"client must be a dask.distributed Client, not {type(client).__name__} {client!r}",
                         option="client")
    reports = {r["line"]: r for r in map(_json.loads, invalid)}
    if cores is None:
        threads = sum(client.nthreads().values()) or 1
        cores = max(1, (_os.cpu_count() or 1) // threads)
    futures = [client.submit(_job, manifest, line, bool(force), int(cores), float(job_timeout), int(job_memory),
                             key=f"morphkit-batch-line-{line}-{_os.getpid()}-{id(valid)}", pure=False,
                             retries=retries)
               for line in valid]
    for line, future in zip(valid, futures):
        try:
            reports[line] = future.result()
        except Exception as e:  # noqa: BLE001 - KilledWorker, a lost scheduler: the line is failed, not lost
            reports[line] = _lost(manifest, line, e)
    return [reports[n] for n in sorted(reports)]
