"""OMPL benchmark logs: the ones ompl::tools::Benchmark wrote with HPPM beside RRTConnect and KPIECE1
(tst_ompl_planner, into HPPM_OMPL_LOG_DIR) and the ones `hppm bench --ompl-log` writes, read with the
format's documented grammar (ompl_log.py) and by OMPL's own reader (ompl_benchmark_statistics, Debian's
ompl-demos) into its SQLite database."""

import os
import shutil
import sqlite3
import subprocess

import pytest

from ompl_log import ParseError, parse

LOG_DIR = os.environ.get("HPPM_OMPL_LOG_DIR")
OMPL_READER = shutil.which("ompl_benchmark_statistics")


def benchmark_log(name):
    if not LOG_DIR:
        pytest.skip("HPPM_OMPL_LOG_DIR is not set (a build without OMPL)")
    path = os.path.join(LOG_DIR, name)
    assert os.path.exists(path), f"{path}: tst_ompl_planner did not write it"
    return path


def read_into_db(tmp_path, *logs):
    """OMPL's own reader: the log files into a database; returns a connection."""
    if not OMPL_READER:
        pytest.fail("ompl_benchmark_statistics not found: install ompl-demos (scripts/deps.sh)")
    db = tmp_path / "benchmark.db"
    r = subprocess.run([OMPL_READER, *map(str, logs), "-d", str(db)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    return sqlite3.connect(db)


def solved_by_planner(con):
    rows = con.execute(
        "SELECT plannerConfigs.name, COUNT(*), SUM(runs.solved), AVG(runs.time) FROM runs "
        "JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id GROUP BY plannerConfigs.name"
    ).fetchall()
    return {name: (n, solved, t) for name, n, solved, t in rows}


@pytest.mark.parametrize("name", ["case2.log", "horn6.log"])
def test_benchmark_log_follows_the_grammar(name):
    exp = parse(open(benchmark_log(name)).read())
    names = [p["name"] for p in exp["planners"]]
    assert names[0] == "geometric_HPPM" and "geometric_RRTConnect" in names and "geometric_KPIECE1" in names
    hppm = exp["planners"][0]
    assert len(hppm["runs"]) == exp["runs_per_planner"]
    assert all(r["time"] is not None and r["time"] >= 0 for r in hppm["runs"])
    assert exp["properties"]["links"][0] == "INTEGER"
    if name == "case2.log":
        assert all(r["solved"] == 1 for r in hppm["runs"])
        assert hppm["progress"] is not None and "spheres" in [p for p, _ in hppm["progress"]["properties"]]


def test_ompls_reader_takes_the_benchmark_logs(tmp_path):
    con = read_into_db(tmp_path, benchmark_log("case2.log"), benchmark_log("horn6.log"))
    assert sorted(n for (n,) in con.execute("SELECT name FROM experiments")) == ["case2", "horn6"]
    solved = solved_by_planner(con)
    n, ok, t = solved["geometric_HPPM"]
    assert n == 5 + 3 and ok == 5 and t > 0  # every case2 run, no plain horn run
    assert {"geometric_RRTConnect", "geometric_KPIECE1", "geometric_HPPM-tune"} <= set(solved)
    # HPPM's progress properties reach the progress table.
    cols = [c[1] for c in con.execute("PRAGMA table_info(progress)")]
    assert "spheres" in cols and "lambda" in cols


def test_hppm_bench_writes_an_ompl_log(tmp_path, cli):
    log = tmp_path / "bench.log"
    r = cli("bench", "case1", "case2", "--repeat", 3, "--ompl-repeat", 2, "--planner", "hppm-fast",
            "--planner", "hppm-plane", "--planner", "ompl:RRTConnect", "--ompl-log", log)
    assert r.returncode == 0, r.stderr
    files = [tmp_path / "bench-case1.log", tmp_path / "bench-case2.log"]
    for f in files:
        exp = parse(f.read_text())
        assert [p["name"] for p in exp["planners"]] == ["hppm-fast", "hppm-plane", "ompl:RRTConnect"]
        assert exp["library"] == "HPPM" and exp["enums"]["hppm_status"][0] == "verified"
        fast = exp["planners"][0]
        assert len(fast["runs"]) == 3 and all(run["solved"] == 1 for run in fast["runs"])
        assert all(run["hppm_status"] == 0 for run in fast["runs"])
    con = read_into_db(tmp_path, *files)
    solved = solved_by_planner(con)
    assert solved["hppm-fast"][:2] == (6, 6) and solved["hppm-plane"][:2] == (6, 6)
    assert solved["ompl:RRTConnect"][0] == 4


def test_the_grammar_reader_rejects_a_broken_log(tmp_path, cli):
    log = tmp_path / "one.log"
    assert cli("bench", "case1", "--repeat", 1, "--planner", "hppm-fast", "--ompl-log", log).returncode == 0
    text = log.read_text()
    parse(text)
    with pytest.raises(ParseError, match="seconds per run"):
        parse(text.replace(" seconds per run", " s per run"))
    with pytest.raises(ParseError, match="'<data>; ' for each property"):
        parse(text.replace("; \n.", "\n.", 1))  # a run line without its closing "; "
    with pytest.raises(ParseError, match="values for 13 properties"):
        parse(text.replace("; \n.", "; 7; \n.", 1))  # one value too many
