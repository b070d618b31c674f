"""morphkit.batch() and morphkit.dask.run() against `morphkit batch` (docs/batch.md): the same
manifest gives the same bytes and the same report lines (but for the timings), on a LocalCluster
with 2 workers too, and a worker killed during the run still leaves every job done or reported."""

import json
import os
import pathlib
import subprocess
import threading

import pytest

import morphkit

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("MORPHKIT_BIN", str(ROOT / "build" / "morphkit"))


def sample(dirpath, variants, jobs=None):
    args = ["node", str(ROOT / "tools/batch_sample.mjs"), str(dirpath), "--variants", str(variants), "--expressions", "1"]
    if jobs:
        args += ["--jobs", str(jobs)]
    subprocess.run(args, check=True, capture_output=True)
    manifest = dirpath / "manifest.jsonl"
    with open(manifest, "a") as f:
        f.write('{"command": "build", "neutral": "heads/h001/missing.obj", "output": "out/missing.glb"}\n')
        f.write("not json\n")
    return manifest


def comparable(report):
    """A report line without what differs from run to run (wall time)."""
    return {k: v for k, v in report.items() if k != "seconds"}


def outputs(dirpath):
    return {p.name: p.read_bytes() for p in sorted((dirpath / "out").glob("*.glb"))}


def test_batch_is_the_cli_batch(tmp_path):
    manifest = sample(tmp_path, 3)
    r = subprocess.run([BIN, "batch", str(manifest), "--jobs", "2", "--report", str(tmp_path / "r.jsonl")],
                       capture_output=True, text=True)
    assert r.returncode == 3, r.stderr  # the first failed job: an input error
    cli = [json.loads(line) for line in (tmp_path / "r.jsonl").read_text().splitlines()]
    before = outputs(tmp_path)
    reports = morphkit.batch(manifest, jobs=2, force=True)
    assert [comparable(x) for x in reports] == [comparable(x) for x in cli]
    assert outputs(tmp_path) == before
    assert [x["status"] for x in reports] == ["ok", "ok", "ok", "failed", "failed"]
    assert "missing.obj" in reports[3]["message"]
    assert reports[4]["message"].endswith("5: the line is not a JSON object")
    # Again: every good job is up to date.
    assert [x["status"] for x in morphkit.batch(manifest)][:3] == ["skipped"] * 3
    # A list of requests, paths relative to root.
    line = json.loads(manifest.read_text().splitlines()[0])
    line["output"], line["name"] = "out/from-list.glb", "j001"  # the mesh is named after the output otherwise
    [one] = morphkit.batch([line], root=tmp_path)
    assert one["status"] == "ok" and before["j001.glb"] == (tmp_path / "out/from-list.glb").read_bytes()
    with pytest.raises(morphkit.UsageError):
        morphkit.batch(["not json"], root=tmp_path)


distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=40) as c, distributed.Client(c) as client:
        yield c, client


def test_dask_gives_the_same_bytes_and_reports(tmp_path, cluster):
    import morphkit.dask

    _, client = cluster
    manifest = sample(tmp_path, 4)
    local = morphkit.batch(manifest, jobs=2, cores=2)
    before = outputs(tmp_path)
    dask = morphkit.dask.run(manifest, client, force=True, cores=1)
    # threads differ by design (each job's share of the cores); everything else is the same.
    strip = lambda r: {k: v for k, v in comparable(r).items() if k != "threads"}  # noqa: E731
    assert [strip(x) for x in dask] == [strip(x) for x in local]
    assert outputs(tmp_path) == before
    assert [x["status"] for x in morphkit.dask.run(manifest, client)][:4] == ["skipped"] * 4


def test_dask_survives_a_killed_worker(tmp_path, cluster):
    import morphkit.dask

    c, client = cluster
    manifest = sample(tmp_path, 4, jobs=16)
    victim = next(iter(c.workers.values()))
    killed = []

    # Kill one worker's process once the first jobs have ended: its running task is rescheduled.
    def kill():
        out = tmp_path / "out"
        while len(list(out.glob("*.glb"))) < 2:
            threading.Event().wait(0.05)
        os.kill(victim.process.process.pid, 9)
        killed.append(True)

    killer = threading.Thread(target=kill, daemon=True)
    killer.start()
    reports = morphkit.dask.run(manifest, client)
    killer.join(timeout=60)
    assert killed, "a worker was killed during the run"
    assert len(reports) == 18
    # A job whose worker died is run again; when the dead worker's child process had already
    # finished it, the rerun finds it up to date: skipped. Either way the output is there.
    assert all(r["status"] in ("ok", "skipped") for r in reports[:16]), [r.get("message") for r in reports]
    assert [r["status"] for r in reports[16:]] == ["failed"] * 2
    for r in reports[:16]:
        assert (tmp_path / r["output"]).is_file() and (tmp_path / (r["output"] + ".morphkit-hash")).is_file()
