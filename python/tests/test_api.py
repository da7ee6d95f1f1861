"""The selfright package against the command line it binds: same rows, same errors, typed tables.

Run by ctest (python.api) with PYTHONPATH at the build's python/ folder and SELFRIGHT_EXE at the
selfright executable of the same build.
"""

import json
import math
import os
import signal
import subprocess
import threading
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import selfright

EXE = os.environ.get("SELFRIGHT_EXE", "selfright")
SOURCE = os.environ.get("SELFRIGHT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

# A small sweep: 2 x 2 cells at one phase, the template and Bullet, both attempts, no variants.
SMALL = {
    "engines.run": ["template", "bullet"],
    "engines.variants": [],
    "grid.wing_amplitude_deg": [72, 76],
    "grid.leg_amplitude_deg": [30, 50],
    "grid.phase": [0.5],
}


def cli_sets(settings):
    out = []
    for key, value in settings.items():
        out += ["--set", f"{key}={json.dumps(value)}"]
    return out


def cli(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def small_runs(tmp_path_factory):
    """The same run from the CLI and from Python."""
    base = tmp_path_factory.mktemp("runs")
    a, b = base / "cli", base / "python"
    done = cli("run", "--out", str(a), "--quiet", *cli_sets(SMALL))
    assert done.returncode == 0, done.stderr
    return a, selfright.run(out=b, settings=SMALL, progress=False)


def test_the_readme_line_prints_success():
    assert selfright.trial(wing_amplitude_deg=76, leg_amplitude_deg=40, phase=0.5).outcome == (
        "success"
    )


def test_a_trial_is_the_cli_trial_json_field_for_field():
    for engine in ("template", "mujoco"):
        t = selfright.trial(wing_amplitude_deg=70, leg_amplitude_deg=30, phase=0.25,
                            engine=engine, single_stroke=True)
        done = cli("trial", "--engine", engine, "--wing-amplitude-deg", "70",
                   "--leg-amplitude-deg", "30", "--phase", "0.25", "--single-stroke", "--json")
        assert done.returncode == 0, done.stderr
        assert t.json == json.loads(done.stdout)
        assert t.energy["E_cum_J"] == t.json["energy"]["E_cum_J"]
        assert t.success is (t.outcome == "success")
        assert list(t.events.columns)[:3] == ["t_s", "step", "kind"]
        assert len(t.events) == len(t.json["events"])


def test_a_trial_has_its_trajectory_as_arrays():
    t = selfright.trial(wing_amplitude_deg=76, leg_amplitude_deg=40, phase=0.5, sample_hz=100)
    traj = t.trajectory
    assert list(traj.columns[:3]) == ["t_s", "mode", "x_B_m"]
    ts = traj["t_s"].to_numpy()
    assert np.all(np.diff(ts) >= 0)
    # Uniform samples 10 ms apart; an event's two rows (before and after it) at its own instant.
    on_grid = np.isclose(ts * 100, np.round(ts * 100), rtol=0, atol=1e-9)
    assert np.allclose(np.diff(np.unique(ts[on_grid])), 0.01)
    _, counts = np.unique(ts[~on_grid], return_counts=True)
    assert len(counts) > 0 and (counts >= 2).all()
    assert traj["t_s"].iloc[-1] <= t.t_end_s + 1e-12
    # Energy: the columns add up.
    total = traj["kinetic_J"] + traj["potential_J"]
    assert np.allclose(total, traj["total_J"], rtol=0, atol=1e-12)


def test_settings_change_the_trial_as_set_does():
    low = selfright.trial(wing_amplitude_deg=76, leg_amplitude_deg=40, phase=0.5,
                          engine="bullet", settings={"robot.friction_coefficient": 0.3})
    done = cli("trial", "--engine", "bullet", "--wing-amplitude-deg", "76",
               "--leg-amplitude-deg", "40", "--phase", "0.5", "--json",
               "--set", "robot.friction_coefficient=0.3")
    assert low.json == json.loads(done.stdout)
    default = selfright.trial(wing_amplitude_deg=76, leg_amplitude_deg=40, phase=0.5,
                              engine="bullet")
    assert low.energy["W_wing_J"] != default.energy["W_wing_J"]


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: selfright.trial(wing_amplitude_deg=95),
         "<python>: wing_amplitude_deg (trial.wing_amplitude_deg) = 95: outside the allowed "
         "range (allowed: (0, 90))"),
        (lambda: selfright.trial(settings={"robot.friction": 0.6}),
         "<python>: settings['robot.friction'] (robot.friction) = 0.6: unknown key (did you "
         "mean robot.friction_coefficient?)"),
        (lambda: selfright.trial(engine="ode"),
         "<python>: engine = ode: unknown engine (allowed: template, bullet, mujoco)"),
        (lambda: selfright.trial(sample_hz=0),
         "<python>: sample_hz = 0: outside the allowed range (allowed: [1, 100000])"),
        (lambda: selfright.check(settings={"robot.friction_coefficient": math.nan}),
         "<python>: settings['robot.friction_coefficient'] (robot.friction_coefficient) = nan"),
        (lambda: selfright.check("/nonexistent.toml"), "/nonexistent.toml"),
        (lambda: selfright.compare("/nonexistent", "/nonexistent"), "DIR_A = /nonexistent"),
    ],
)
def test_bad_input_is_an_input_error_with_the_cli_message(call, message):
    with pytest.raises(selfright.InputError) as e:
        call()
    assert message in str(e.value)
    assert isinstance(e.value, ValueError)


def test_check_gives_the_effective_config_as_the_cli():
    c = selfright.check(settings={"grid.phase": [0.5]})
    done = cli("check", os.path.join(SOURCE, "configs", "paper.toml"), "--set", "grid.phase=[0.5]")
    assert done.returncode == 0, done.stderr
    assert done.stdout == f"{c}# config_hash = {c.config_hash}, cells = {c.cells}\n"
    assert c.cells == selfright.check().cells // 2  # one of the paper grid's two phases
    assert c.toml == str(c)


def test_a_run_from_python_writes_the_cli_run_row_for_row(small_runs):
    a, results = small_runs
    assert (a / "results.csv").read_bytes() == (results.folder / "results.csv").read_bytes()
    assert json.loads((a / "agreement.json").read_text()) == results.agreement
    assert results.exit_code == 0
    assert results.report_path.is_file()


def test_rows_are_typed_by_the_column_dictionary(small_runs):
    _, results = small_runs
    rows = results.rows
    assert len(rows) == 4 * 4
    for name in ("engine", "attempt", "variant", "outcome", "predicted_outcome"):
        assert isinstance(rows[name].dtype, pd.CategoricalDtype), name
    assert set(rows["engine"].cat.categories) == {"template", "bullet"}
    assert rows["success"].dtype == bool
    assert rows["budget_complete"].dtype == bool
    assert rows["cell_index"].dtype == np.int64
    assert rows["W_wing_J"].dtype == np.float64
    # Empty only where a value is missing: the template has no wing-tip lift-off count.
    liftoffs = rows["wing_tip_liftoffs_before_wing_stop"]
    assert str(liftoffs.dtype) == "Int64"
    assert liftoffs[rows["engine"] == "template"].isna().all()
    assert liftoffs[rows["engine"] == "bullet"].notna().all()
    assert not rows["W_wing_J"].isna().any()
    # Every column the dictionary lists is there, in order.
    names = list(selfright.columns()["name"])
    assert [c for c in rows.columns if c in names] == names


def test_load_reads_a_cli_folder_as_run_returns_it(small_runs):
    a, results = small_runs
    pd.testing.assert_frame_equal(selfright.load(a).rows, results.rows)
    with pytest.raises(selfright.InputError, match="not a finished results folder"):
        selfright.load(a / "figures")


def test_a_run_without_out_says_where_it_went(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = selfright.run(settings={**SMALL, "engines.run": ["template"]}, progress=False)
    assert r.folder.parent == Path("results") and r.folder.name.startswith("paper-")
    assert len(r.rows) == 4 * 2


def test_compare_is_the_cli_compare(small_runs, tmp_path):
    a, results = small_runs
    c = selfright.compare(a, results, engine_a="template", engine_b="bullet")
    done = cli("compare", str(a), str(results.folder), "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert c.text == done.stdout
    assert c.json == json.loads((tmp_path / "agreement.json").read_text())
    assert list(c.table["phase"]) == [0.5]
    assert len(c.shifts) == 2  # one per leg amplitude
    same = selfright.compare(a, results, engine_b="template")
    assert same.table["agreement"].iloc[0] == 1.0
    with pytest.raises(selfright.InputError, match="unknown attempt"):
        selfright.compare(a, results, attempt="both")


def test_progress_is_reported_and_a_false_stops_the_run_for_resume(tmp_path):
    seen = []

    def stop_after_three(done, total):
        seen.append((done, total))
        return done < 3

    out = tmp_path / "stopped"
    with pytest.raises(selfright.RunStopped, match="resume"):
        selfright.run(out=out, settings=SMALL, threads=1, progress=stop_after_three)
    assert seen[-1][0] == 3 and seen[0][1] == 16
    assert not (out / "results.csv").exists()
    assert (out / "cells.partial.csv").exists()
    finished = selfright.run(out=out, settings=SMALL, resume=True, progress=False)
    ref = tmp_path / "whole"
    assert cli("run", "--out", str(ref), "--quiet", *cli_sets(SMALL)).returncode == 0
    assert (ref / "results.csv").read_bytes() == (finished.folder / "results.csv").read_bytes()


def test_ctrl_c_stops_the_run_cleanly(tmp_path):
    def interrupt(done, total):
        if done == 2:
            os.kill(os.getpid(), signal.SIGINT)
        return True

    out = tmp_path / "interrupted"
    with pytest.raises(KeyboardInterrupt, match="resume"):
        selfright.run(out=out, settings=SMALL, threads=1, progress=interrupt)
    rows = (out / "cells.partial.csv").read_text().splitlines()
    assert 2 <= len([r for r in rows if r and not r.startswith("cell_index")]) < 16
    finished = selfright.run(out=out, settings=SMALL, resume=True, progress=False)
    assert len(finished.rows) == 16


def test_a_long_call_releases_the_gil():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    th = threading.Thread(target=count)
    th.start()
    try:
        selfright.trial(wing_amplitude_deg=76, leg_amplitude_deg=40, phase=0.5, engine="bullet")
    finally:
        stop.set()
        th.join()
    assert len(ticks) > 10


def test_the_dictionaries_are_the_docs_pages():
    cols = selfright.columns()
    assert {"name", "unit", "type", "meaning"} <= set(cols.columns)
    assert set(cols["type"]) <= {"integer", "number", "boolean", "category", "text", "list"}
    schema = selfright.trial_schema()
    assert "energy.W_wing_J" in set(schema["path"])
    assert selfright.ENGINES == ("template", "bullet", "mujoco")
    # help() reads the same dictionaries.
    for name in cols["name"]:
        assert f"    {name} (" in selfright.Results.__doc__
    for path in schema["path"]:
        assert f"    {path} (" in selfright.Trial.__doc__


def test_without_a_callback_a_tqdm_bar_shows_the_run(tmp_path, monkeypatch):
    # tqdm is not a Debian dependency here: a stand-in with its interface records what the run
    # draws when tqdm is importable.
    import sys
    import types

    bars = []

    class FakeBar:
        def __init__(self, total, unit):
            self.total, self.unit, self.n, self.closed = total, unit, 0, False
            bars.append(self)

        def update(self, k):
            self.n += k

        def close(self):
            self.closed = True

    auto = types.ModuleType("tqdm.auto")
    auto.tqdm = FakeBar
    monkeypatch.setitem(sys.modules, "tqdm", types.ModuleType("tqdm"))
    monkeypatch.setitem(sys.modules, "tqdm.auto", auto)
    selfright.run(out=tmp_path / "bar", settings=SMALL)
    assert len(bars) == 1
    assert (bars[0].total, bars[0].n, bars[0].unit, bars[0].closed) == (16, 16, "trial", True)


def test_repeated_attempts_and_measured_trials_as_dataframes(tmp_path):
    """Results.probabilities and Results.measured: probabilities.csv and measured_comparison.csv,
    P within its Wilson bounds, the replicates' phases as lists."""
    trials = tmp_path / "trials.csv"
    trials.write_text(
        "wing_amplitude_deg,leg_amplitude_deg,trial,attempt,outcome\n"
        "72,30,a,1,failure\n72,30,a,2,success\n72,30,b,1,success\n"
    )
    config = tmp_path / "repeated.toml"
    config.write_text(
        '[grid]\nwing_amplitude_deg = [72.0]\nleg_amplitude_deg = [30.0]\nphase = [0.3]\n'
        '[engines]\nrun = ["template"]\nattempts = ["repeated"]\nvariants = []\n'
        '[repeated]\nnoise = "uniform"\nwing_period_noise_sd_s = 0.2309\nreplicates = 6\n'
        '[measured]\nfile = "trials.csv"\n'
    )
    results = selfright.run(config, out=tmp_path / "out", progress=False)
    p = results.probabilities
    assert list(p["attempt_k"]) == [1, 2, 3, 4, 5]
    assert (p["trials"] == 6).all()
    assert ((p["P_lo"] <= p["P_righted"]) & (p["P_righted"] <= p["P_hi"])).all()
    assert p["P_righted"].is_monotonic_increasing
    rows = results.rows
    assert all(len(v) == 5 for v in rows["attempt_phases"])
    assert rows["replicate"].tolist() == list(range(6))
    m = results.measured
    assert set(m["source"]) == {"measured", "template"}
    got = m[(m["source"] == "measured") & (m["attempt_k"] == 2)]
    assert got["righted"].item() == 2 and got["trials"].item() == 2
    scores = results.agreement["repeated"]["measured"]["engines"][0]
    assert scores["engine"] == "template" and 0 <= scores["brier"] <= 1
    plain = selfright.run(
        out=tmp_path / "plain",
        settings={"engines.run": ["template"], "engines.variants": [],
                  "grid.wing_amplitude_deg": [72], "grid.leg_amplitude_deg": [30],
                  "grid.phase": [0.5]},
        progress=False,
    )
    with pytest.raises(selfright.InputError, match="has no probabilities.csv"):
        plain.probabilities


def test_a_trial_can_be_one_replicate_of_repeated_attempts():
    """trial(repeated=R) is `selfright trial --repeated R`: every wing cycle in json["attempts"];
    a replicate that is not an integer in range is refused as the CLI refuses it."""
    point = dict(wing_amplitude_deg=66, leg_amplitude_deg=30, phase=0.25)
    t = selfright.trial(**point, repeated=0)
    assert [round(a["phase"], 9) for a in t.json["attempts"]] == [0.25, 0.75, 0.25, 0.75, 0.25]
    assert t.json["success_attempt"] == 0 and t.outcome == "failure"
    done = cli("trial", "--json", "--wing-amplitude-deg", "66", "--leg-amplitude-deg", "30",
               "--phase", "0.25", "--repeated", "0")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == t.json
    assert selfright.trial(**point).json["attempts"] == []
    for bad in (True, 1.0, "0"):
        with pytest.raises(selfright.InputError, match="not a replicate number"):
            selfright.trial(**point, repeated=bad)
    with pytest.raises(selfright.InputError, match=r"repeated = 1: outside the allowed range"):
        selfright.trial(**point, repeated=1)
    bad = cli("trial", "--repeated", "-1")
    assert bad.returncode == 2 and "--repeated = -1: outside the allowed range" in bad.stderr
