"""``railbridge sweep``: grid, table, resuming after a kill, and a Dask cluster on loopback."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from railbridge.cli.main import main
from railbridge.errors import InputError
from railbridge.studies.sweep import JOURNAL, expand_range, grid_cases

ROOT = Path(__file__).resolve().parents[2]


def test_grid_and_ranges() -> None:
    assert expand_range("speed", "10:30:10 mph") == ["10 mph", "20 mph", "30 mph"]
    cases = grid_cases({"speed": ["1:3:1 mph"], "fidelity": ["physical", "dytmopn-1990"]})
    assert len(cases) == 6
    assert len({case.key for case in cases}) == 6
    with pytest.raises(InputError, match=r"grid\.sped"):
        grid_cases({"sped": [1]})


def test_sweep_table_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    code = main(
        [
            "sweep",
            "--speed",
            "30 mph",
            "50 mph",
            "--vehicles",
            "1",
            "4",
            "--out",
            str(out),
            "--workers",
            "2",
            "--quiet",
            "--plot",
            str(tmp_path / "f.png"),
        ]
    )
    assert code == 0
    table = pd.read_csv(out / "sweep.csv")
    assert len(table) == 4
    assert set(pd.read_parquet(out / "sweep.parquet")["case"]) == set(table["case"])
    full = table[(table["vehicles"] == 4) & (table["speed"] == "50 mph")].iloc[0]
    # The same case as `railbridge run --speed "50 mph"` (physical, standard gravity).
    assert 1.0 < full["dynamic_displacement_factor_1"] < 1.2
    assert (tmp_path / "f.png").stat().st_size > 1000


def test_killed_sweep_resumes_without_recomputing(tmp_path: Path) -> None:
    out = tmp_path / "out"
    arguments = ["sweep", "--speed", "2:24:2 mph", "--out", str(out), "--workers", "1", "--quiet"]
    code = f"from railbridge.cli.main import main; main({arguments!r})"
    process = subprocess.Popen(
        [sys.executable, "-c", code], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    journal = out / JOURNAL
    deadline = time.time() + 120
    while time.time() < deadline:
        if journal.exists() and len(journal.read_text().splitlines()) >= 3:
            break
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    before = [json.loads(line) for line in journal.read_text().splitlines() if line.strip()]
    assert 3 <= len(before) < 12, "the sweep must have been stopped halfway"
    assert main(arguments) == 0
    after = [json.loads(line) for line in journal.read_text().splitlines() if line.strip()]
    keys = [row["case"] for row in after]
    assert len(keys) == len(set(keys)) == 12  # every case once: none recomputed
    assert after[: len(before)] == before  # what was done is kept as it was
    assert len(pd.read_csv(out / "sweep.csv")) == 12


def test_sweep_on_a_local_dask_cluster(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        protocol="tcp",
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        out = tmp_path / "dask"
        assert (
            main(
                [
                    "sweep",
                    "--speed",
                    "30 mph",
                    "50 mph",
                    "--out",
                    str(out),
                    "--scheduler",
                    cluster.scheduler_address,
                    "--quiet",
                ]
            )
            == 0
        )
    assert len(pd.read_csv(out / "sweep.csv")) == 2


def test_unreachable_scheduler_is_a_clean_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("distributed")
    assert (
        main(
            [
                "sweep",
                "--speed",
                "30 mph",
                "--out",
                str(tmp_path),
                "--scheduler",
                "tcp://127.0.0.1:9",
                "--quiet",
            ]
        )
        == 2
    )
    assert "--scheduler" in capsys.readouterr().err
