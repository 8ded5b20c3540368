"""Campaigns on Dask (issue 17): the same campaign file run by `batch` (rayon) and by
`quadrotor_fmu.campaign` on a LocalCluster of 2 worker processes gives the same per-run rows, also
when a worker is killed mid-campaign or the campaign is interrupted and resumed; a failing run is a
row with the FMU's message and the campaign goes on."""

from __future__ import annotations

import json
import os
import signal
import tempfile
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from distributed import Client, LocalCluster

from quadrotor_fmu import ScenarioError, campaign, results
from quadrotor_fmu.summary import format_summary

from bindings import ROOT, assert_same_rows, batch_rows, parquet_rows, write_campaign

FMU_DIR = ROOT / "dist"

# 2 x 2 grid points x 12 draws = 48 runs of 6 s (std_ss needs t >= 5 s).
CAMPAIGN = """duration = 6.0
seed = 11
samples = 12
gain_units = "rad"
metrics = ["std_all_deg_1", "std_ss_deg_2", "conv_time_s_3", "iau_1", "iadu_2", "tv_3"]
[vary]
"plant.I_xx" = { uniform = [0.22, 0.30] }
"controller.k" = { normal = [0.05, 0.004] }
[grid]
step = [0.001, 0.002]
"controller.controller" = [0, 5]
"""
N_RUNS = 48


@pytest.fixture(scope="module")
def client():
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def spec(tmp_path_factory):
    d = tmp_path_factory.mktemp("campaign")
    path = write_campaign(d, CAMPAIGN)
    return path, batch_rows(path, d / "batch.csv")


def run(path, out, **kw):
    kw.setdefault("progress", False)
    kw.setdefault("print_summary", False)
    return campaign.run(path, out, fmu_dir=FMU_DIR, **kw)


def test_dask_campaign_equals_batch(client, spec, tmp_path):
    path, expected = spec
    assert len(expected) == N_RUNS and all(r["error"] is None for r in expected.values())
    s = run(path, tmp_path / "out.parquet", client=client)
    assert s["runs"] == s["new_runs"] == N_RUNS and s["failed"] == 0
    table = results.read(tmp_path / "out.parquet")
    assert table.column_names[:5] == ["run", "controller.controller", "step", "controller.k", "plant.I_xx"]
    assert_same_rows(parquet_rows(table), expected)
    # The grid and the draws are what the file says.
    steps = sorted(set(table.column("step").to_pylist()))
    assert steps == [0.001, 0.002]
    assert all(0.22 <= x < 0.30 for x in table.column("plant.I_xx").to_pylist())
    meta = results.file_metadata(next((tmp_path / "out.parquet").glob("part-*.parquet")))
    assert set(meta["fmu_guids"]) == {"QuadrotorAttitude.fmu", "UsdeSmcController.fmu"}
    assert all(g.startswith("{") for g in meta["fmu_guids"].values()), meta["fmu_guids"]
    assert meta["runs"] == N_RUNS and len(meta["commit"]) >= 7
    # The summary's quantiles come from the rows.
    iau = sorted(table.column("iau_1").to_pylist())
    assert s["quantiles"]["iau_1"][0.0] == iau[0] and s["quantiles"]["iau_1"][1.0] == iau[-1]


def test_a_killed_worker_loses_no_run_and_duplicates_none(spec, tmp_path):
    path, expected = spec
    killed = {}

    def kill_one(done, client):
        if done == 6 and not killed:
            pid = next(iter(client.run(os.getpid).values()))
            os.kill(pid, signal.SIGKILL)
            killed["pid"] = pid

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    with Client(cluster) as c:
        s = run(path, tmp_path / "out.parquet", client=c, on_result=kill_one)
    cluster.close()
    assert killed, "no worker was killed"
    with pytest.raises(ProcessLookupError):
        os.kill(killed["pid"], 0)
    assert s["new_runs"] == N_RUNS and s["runs"] == N_RUNS
    table = pq.read_table(tmp_path / "out.parquet")  # every file, duplicates included
    assert sorted(table.column("run").to_pylist()) == list(range(N_RUNS))
    assert_same_rows(parquet_rows(results.read(tmp_path / "out.parquet")), expected)


def test_an_interrupted_campaign_resumes_and_skips_finished_runs(client, spec, tmp_path):
    path, expected = spec
    out = tmp_path / "out.parquet"

    def interrupt(done, _):
        if done == 20:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run(path, out, client=client, on_result=interrupt)
    first = results.read(out).column("run").to_pylist()
    assert len(first) == 20  # everything that completed is on disk, nothing else
    s = run(path, out, client=client)
    assert s["new_runs"] == N_RUNS - 20 and s["runs"] == N_RUNS
    assert_same_rows(parquet_rows(results.read(out)), expected)
    # Nothing left: a third run does nothing.
    assert run(path, out, client=client)["new_runs"] == 0
    # Results of other FMUs are refused: rewrite a file as if another controller GUID made it.
    part = next(out.glob("part-*.parquet"))
    t = pq.read_table(part)
    meta = json.loads(t.schema.metadata[results.META_KEY])
    meta["fmu_guids"]["UsdeSmcController.fmu"] = "{00000000-0000-0000-0000-000000000000}"
    pq.write_table(t.replace_schema_metadata({results.META_KEY: json.dumps(meta).encode()}), part)
    with pytest.raises(results.ResumeError, match="UsdeSmcController.fmu GUID"):
        run(path, out, client=client)


def test_a_failing_run_is_recorded_with_its_message_and_the_campaign_goes_on(client, tmp_path):
    # q_0 = 30 rad/s pitches the plant past 89 deg at once: gimbal lock.
    path = write_campaign(tmp_path, 'duration = 1.0\nsamples = 3\n[grid]\n"plant.q_0" = [0.0, 30.0]\n'
                                    '[vary]\n"plant.I_yy" = { uniform = [0.17, 0.19] }\n', name="lock")
    expected = batch_rows(path, tmp_path / "batch.csv")
    s = run(path, tmp_path / "out.parquet", client=client)
    assert s["runs"] == 6 and s["failed"] == 3
    rows = parquet_rows(results.read(tmp_path / "out.parquet"))
    assert_same_rows(rows, expected)
    for rid, r in rows.items():
        if r["plant.q_0"] == 0.0:
            assert r["error"] is None and r["iau_1"] > 0
        else:
            assert "FMU says:" in r["error"] and "89" in r["error"], r["error"]
            assert r["iau_1"] is None
    assert sum(n for _, n, _ in s["failures"]) == 3  # grouped by message (the times differ per run)
    text = format_summary(s)
    assert text.startswith("6 runs, 3 failed") and text.count("FMU says:") == len(s["failures"])
    # 1 s runs define no steady-state std (t >= 5 s): said so, not "no successful run".
    assert s["undefined"] == ["std_ss_deg_1", "std_ss_deg_2", "std_ss_deg_3"]
    assert text.count("(undefined for runs this short)") == 3 and "no successful run" not in text


def test_default_chunks_spread_a_campaign_over_every_worker_and_large_ones_over_several_runs():
    assert campaign.auto_chunk(N_RUNS, 2) == 1  # the tests' campaigns: one run per task
    assert campaign.auto_chunk(400, 2) == 4 and campaign.auto_chunk(1000, 2) == 10
    assert campaign.auto_chunk(10**6, 2) == campaign.MAX_AUTO_CHUNK and campaign.auto_chunk(5, 0) == 1


def test_any_fmu_parameter_varies_by_name_and_the_fmus_check_it_first(client, tmp_path):
    """`<fmu>.<name>` for a parameter the scenario types do not hold: set on the FMU by name, with its
    type (a Boolean from a grid of 0 and 1, a Real gust of the wind FMU); the same rows as batch; a name
    the FMU does not have is refused before any run."""
    scenario = tmp_path / "gusty.toml"
    scenario.write_text('base = "paper-simulation"\nname = "gusty"\nrecord = "wired"\n'
                        '[sources]\ndisturbance = "fmu"\n[wind]\ngust_start = 0.5\ngust_duration = 0.5\n')
    path = tmp_path / "typed.toml"
    path.write_text(f'scenario = "{scenario.name}"\nduration = 2.0\nsamples = 3\nmetrics = ["iau_1", "iau_2", "tv_2"]\n'
                    '[grid]\n"controller.wrap_angle_errors" = [0, 1]\n[vary]\n"wind.D_y_gust" = { uniform = [0.0, 2.0] }\n')
    expected = batch_rows(path, tmp_path / "batch.csv")
    s = run(path, tmp_path / "out.parquet", client=client)
    assert s["runs"] == 6 and s["failed"] == 0
    rows = parquet_rows(results.read(tmp_path / "out.parquet"))
    assert_same_rows(rows, expected)
    # The gust reached the plant: a larger one costs more pitch torque.
    by_gust = sorted((r["wind.D_y_gust"], r["iau_2"]) for r in rows.values() if r["controller.wrap_angle_errors"] == 0)
    assert by_gust[0][1] < by_gust[-1][1], by_gust
    bad = tmp_path / "bad.toml"
    bad.write_text(path.read_text().replace("wind.D_y_gust", "wind.D_y_gusty"))
    with pytest.raises(ScenarioError, match=r"field `vary.wind.D_y_gusty`: FMU wind has no variable named"):
        run(bad, tmp_path / "bad.parquet", client=client)


def test_writer_keeps_each_run_once(tmp_path):
    meta = {"fmu_guids": {"A.fmu": "{a}"}, "spec_sha256": "x", "runs": 3}
    w = results.ResultWriter(tmp_path / "r", meta, ["x"], ["m"], batch_rows=1)
    assert w.add([(0, [1.0], [2.0], None, 0.1), (1, [1.5], None, "boom", 0.1)]) == 2
    assert w.add([(0, [1.0], [2.0], None, 0.1)]) == 0  # a task that ran twice
    w.close()
    t = results.read(tmp_path / "r")
    assert t.column("run").to_pylist() == [0, 1] and w.duplicates == 1
    assert t.column("m").to_pylist() == [2.0, None] and t.column("error").to_pylist() == [None, "boom"]
    assert results.ResultWriter(tmp_path / "r", meta, ["x"], ["m"]).done == {0, 1}


def test_bad_campaign_file_is_a_clear_error(tmp_path):
    path = write_campaign(tmp_path, '[vary]\n"controller.kk" = { uniform = [0, 1] }\n', name="bad")
    with pytest.raises(ScenarioError, match=r"^campaign .*line 4: field `vary.controller.kk`: FMU controller has no variable named \"kk\""):
        run(path, tmp_path / "out.parquet")
    assert campaign.main([str(path), "--no-progress", "--fmu-dir", str(FMU_DIR)]) == 2


def test_the_command_line_runs_on_a_given_scheduler(client, spec, tmp_path, capsys):
    """`python -m quadrotor_fmu.campaign FILE --scheduler ADDRESS`, here the test cluster's address."""
    path, expected = spec
    out = tmp_path / "cli.parquet"
    code = campaign.main([str(path), "--scheduler", client.scheduler.address, "--out", str(out),
                          "--no-progress", "--fmu-dir", str(FMU_DIR), "--chunk", "5"])
    assert code == 0
    assert_same_rows(parquet_rows(results.read(out)), expected)
    printed = capsys.readouterr().out
    assert f"{N_RUNS} runs, 0 failed" in printed and "iau_1" in printed


def _our_temp_files() -> set[str]:
    """What our FMU loading may leave in the temp folder: the fmi crate's old per-run folders, the
    Dask bundle folders, and the per-process folders of the native module."""
    tmp = Path(tempfile.gettempdir())
    loaded = tmp / "quadrotor-fmu-loaded"
    return ({p.name for p in tmp.glob("fmi-rs*")} | {p.name for p in tmp.glob("quadrotor-fmu-*") if p != loaded}
            | {f"loaded/{p.name}" for p in loaded.glob("*")})


def test_a_finished_campaign_leaves_nothing_in_the_temp_folder(spec, tmp_path):
    """Each worker unpacks each FMU once; when the campaign's own LocalCluster closes, the workers'
    cleanup plugin unloads the FMUs and deletes every folder they made."""
    path, expected = spec
    before = _our_temp_files()
    s = run(path, tmp_path / "out.parquet")
    assert s["new_runs"] == N_RUNS
    assert_same_rows(parquet_rows(results.read(tmp_path / "out.parquet")), expected)
    left = _our_temp_files() - before - {f"loaded/{os.getpid()}"}
    assert not left, f"left in {tempfile.gettempdir()}: {sorted(left)}"
