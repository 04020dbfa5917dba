"""The Python package against the command line: the same numbers to the bit, the same errors,
Ctrl-C that leaves nothing half-written, Parquet that pyarrow reads as the CSV.

Run by `cargo test` (tests/python.rs builds the wheel into a fresh virtual environment and
sets HEAVECOMP_BIN to the CLI it built), or by hand: `pip install ./python pytest pyarrow
pandas`, then `HEAVECOMP_BIN=target/release/heavecomp pytest python/tests`.
"""

from __future__ import annotations

import _thread
import csv
import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import heavecomp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("HEAVECOMP_BIN", os.path.join(ROOT, "target", "release", "heavecomp"))
TMS = os.path.join(ROOT, "studies", "tms_rotational.toml")


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([BIN, *args], capture_output=True, text=True)


def short_tms(tmp_path, seconds: float = 60.0, extra: str = "") -> str:
    text = open(TMS, encoding="utf-8").read().replace("duration_s = 300.0", f"duration_s = {seconds}", 1)
    path = tmp_path / "tms.toml"
    path.write_text(text.replace("[simulation]\n", "[simulation]\n" + extra, 1), encoding="utf-8")
    return str(path)


def read_csv(path: str):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def test_simulate_gives_the_cli_summary_to_the_bit(tmp_path):
    path = short_tms(tmp_path)
    out = tmp_path / "out"
    r = cli("simulate", path, "--out", str(out))
    assert r.returncode == 0, r.stderr
    runs = heavecomp.load_study(path).simulate()
    assert [(x.design, x.case) for x in runs] == [("pd", "3000m-30t"), ("pd-ff", "3000m-30t"), ("pd-ff-tension", "3000m-30t")]
    for run in runs:
        with open(out / run.design / run.case / "summary.json", encoding="utf-8") as f:
            expected = json.load(f)
        # every key and every number: float equality is bit equality here (no NaN in a stable run)
        assert run.summary == expected
        assert list(run.summary) == list(expected)
        # the time series: the CSV's 10-digit rounding of the arrays
        head, values = read_csv(str(out / run.design / run.case / "timeseries.csv"))
        assert head == run.columns
        for k, c in enumerate(head):
            a = run.series[c]
            assert a.dtype == np.float64 and a.shape == (values.shape[0],)
            assert np.allclose(a, values[:, k], rtol=1e-9, atol=1e-12), c


def test_threads_do_not_change_the_numbers(tmp_path):
    s = heavecomp.load_study(short_tms(tmp_path, 30.0))
    one = s.simulate(threads=1)
    two = s.simulate(threads=2)
    for a, b in zip(one, two):
        assert a.summary == b.summary
        for c in a.columns:
            assert np.array_equal(a.series[c], b.series[c])


def test_values_are_read_and_set_by_key_path(tmp_path):
    s = heavecomp.load_study(TMS)
    assert s.designs == ["pd", "pd-ff", "pd-ff-tension"] and s.cases == ["3000m-30t"]
    assert s.get("controller.tension_gain", design="pd-ff-tension") == 1.0
    assert s.get("controller.cycle_time_s", design="pd") == 0.0  # a declared default
    assert s.get("controller.force_low_pass_hz", design="pd") is None  # unset by default
    assert s.get("sea.hs_m") == 1.5
    t = s.set("controller.tension_gain", 2.0, design="pd-ff-tension")
    assert t.get("controller.tension_gain", design="pd-ff-tension") == 2.0
    assert s.get("controller.tension_gain", design="pd-ff-tension") == 1.0  # unchanged
    # the set study runs as the same study written out and run by the CLI
    path = tmp_path / "set.toml"
    path.write_text(t.set("simulation.duration_s", 30.0).to_toml(), encoding="utf-8")
    out = tmp_path / "out"
    assert cli("simulate", str(path), "--design", "pd-ff-tension", "--out", str(out)).returncode == 0
    run = heavecomp.load_study(str(path)).simulate(design="pd-ff-tension")[0]
    with open(out / "pd-ff-tension" / "3000m-30t" / "summary.json", encoding="utf-8") as f:
        assert run.summary == json.load(f)


def test_bad_input_raises_study_error_naming_the_key(tmp_path):
    s = heavecomp.load_study(TMS)
    with pytest.raises(heavecomp.StudyError) as e:
        s.set("cylinder.bore_mmm", 200.0, design="pd")
    assert any("bore_mmm" in k for k in e.value.keys), e.value.errors
    assert e.value.exit_code == 2 and isinstance(e.value, ValueError)
    with pytest.raises(heavecomp.StudyError) as e:
        s.set("controller.tension_gain", -1.0, design="pd-ff-tension")
    assert any(k.endswith("controller.tension_gain") for k in e.value.keys), e.value.errors
    assert "0 … 100" in str(e.value) or "0" in str(e.value)
    with pytest.raises(heavecomp.StudyError, match="no design named `nope`"):
        s.set("controller.kp_v_per_m", 1.0, design="nope")
    with pytest.raises(heavecomp.StudyError) as e:
        s.get("controller.no_such_key", design="pd")
    assert e.value.keys == ["controller.no_such_key"]
    # a study text with an unknown key: the file name and the key, as the CLI says it
    text = open(TMS, encoding="utf-8").read().replace("[sea]\n", "[sea]\nhs_meters = 2.0\n", 1)
    with pytest.raises(heavecomp.StudyError) as e:
        heavecomp.load_study(text)
    assert e.value.file == "<string>.toml" and e.value.keys == ["sea.hs_meters"], e.value.errors
    bad = tmp_path / "bad.toml"
    bad.write_text(text, encoding="utf-8")
    r = cli("run", str(bad), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "sea.hs_meters" in r.stderr
    with pytest.raises(heavecomp.StudyError):
        heavecomp.load_study(str(bad))
    # a failing run: an unknown design to simulate
    with pytest.raises(heavecomp.HeavecompError):
        s.simulate(design="nope")


def test_ctrl_c_interrupts_a_run_and_leaves_nothing_half_written(tmp_path):
    # 24 h of the three TMS designs: tens of seconds of work, interrupted after one
    path = short_tms(tmp_path, 86400.0)
    out = tmp_path / "out"
    timer = threading.Timer(1.0, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            heavecomp.run(path, out=str(out))
    finally:
        timer.cancel()
    files = [os.path.join(d, f) for d, _, fs in os.walk(out) for f in fs]
    # inspect, the first task, may have finished whole; no run of the simulate task is written
    assert not [f for f in files if f.endswith(".partial") or "timeseries" in f or "summary" in f], files
    for f in files:
        if f.endswith(".json"):
            with open(f, encoding="utf-8") as fh:
                json.load(fh)
    # the interpreter goes on, and so does the next run
    assert heavecomp.load_study(short_tms(tmp_path, 10.0)).simulate(design="pd")[0].summary["stable"]


def test_parquet_reads_back_with_pyarrow_and_polars_as_the_csv(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    path = short_tms(tmp_path, 60.0)
    a, b = tmp_path / "csv", tmp_path / "pq"
    assert cli("simulate", path, "--out", str(a)).returncode == 0
    assert cli("simulate", path, "--out", str(b), "--format", "parquet").returncode == 0
    for design in ["pd", "pd-ff", "pd-ff-tension"]:
        head, values = read_csv(str(a / design / "3000m-30t" / "timeseries.csv"))
        t = pq.read_table(str(b / design / "3000m-30t" / "timeseries.parquet"))
        assert t.column_names == head
        for k, c in enumerate(head):
            col = t.column(c).to_numpy()
            assert col.dtype == np.float64
            # the same f64 bits
            assert np.array_equal(col.view(np.uint64), values[:, k].view(np.uint64)), c
        pl = pytest.importorskip("polars")
        frame = pl.read_parquet(str(b / design / "3000m-30t" / "timeseries.parquet"))
        assert frame.columns == head
        assert np.array_equal(frame.to_numpy().view(np.uint64), values.view(np.uint64))
        units = json.loads(t.schema.metadata[b"heavecomp.units"])
        assert units["time_s"] == "s" and units["p1_bar"] == "bar" and units["drum_speed_rad_s"] == "rad/s"
        assert sorted(units) == sorted(head)


def test_to_pandas_and_polars(tmp_path):
    run = heavecomp.load_study(short_tms(tmp_path, 10.0)).simulate(design="pd")[0]
    pd = pytest.importorskip("pandas")
    df = run.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == run.columns and len(df) == 101
    assert np.array_equal(df["p1_bar"].to_numpy(), run.series["p1_bar"])
    pl = pytest.importorskip("polars")
    frame = run.to_polars()
    assert isinstance(frame, pl.DataFrame) and frame.shape == (101, len(run.columns))
    assert frame.columns == run.columns
    assert np.array_equal(frame["p1_bar"].to_numpy(), run.series["p1_bar"])


def test_inspect_size_and_optimise_with_progress(tmp_path):
    s = heavecomp.load_study(TMS)
    figures = s.inspect()
    r = cli("inspect", TMS, "--json")
    assert r.returncode == 0
    assert figures == json.loads(r.stdout)
    sized = heavecomp.load_study(os.path.join(ROOT, "studies", "sizing_table7.toml")).size(tmp_path / "size")
    with open(os.path.join(ROOT, "reports", "sizing_table7", "sizing.json"), encoding="utf-8") as f:
        assert sized == json.load(f)
    seen = []
    o = heavecomp.load_study(os.path.join(ROOT, "studies", "optimise_quick.toml")).optimise(
        tmp_path / "opt", progress=seen.append
    )
    # the callback saw the count of evaluations rise, polled every 50 ms, up to the last
    assert len(seen) >= 2 and seen == sorted(set(seen)) and seen[-1] == o["evaluations"], seen
    assert os.path.exists(tmp_path / "opt" / "optimise.json") and os.path.exists(tmp_path / "opt" / "report.md")
    # the same optimum as the CLI
    r = cli("run", os.path.join(ROOT, "studies", "optimise_quick.toml"), "--out", str(tmp_path / "cli"))
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "cli" / "optimise.json", encoding="utf-8") as f:
        assert json.load(f) == o


def test_the_example_gives_the_cli_numbers(tmp_path):
    last = tmp_path / "last.toml"
    r = subprocess.run(
        [sys.executable, os.path.join(ROOT, "examples", "tension_gain_sweep.py"), "--duration", "60", "--write-last", str(last)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    lines = [l for l in r.stdout.splitlines() if not l.startswith("#")]
    assert lines[0] == "tension_gain,load_error_rms_m,pump_energy_kwh"
    rows = [tuple(float(x) for x in l.split(",")) for l in lines[1:]]
    assert [g for g, _, _ in rows] == [0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0]
    # more tension feedback, less load error on this crane (docs/validation.md)
    assert rows[-1][1] < rows[0][1]
    out = tmp_path / "out"
    assert cli("simulate", str(last), "--design", "pd-ff-tension", "--out", str(out)).returncode == 0
    with open(out / "pd-ff-tension" / "3000m-30t" / "summary.json", encoding="utf-8") as f:
        s = json.load(f)
    assert (s["load_error_m"]["rms"], s["pump_energy_kwh"]) == rows[-1][1:]
