"""Every CLI command at a tiny budget."""

from __future__ import annotations

import argparse
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import rrl
from rrl import cli
from rrl.runs import load


def test_run_then_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r"
    args = ["run", "collision", "--steps", "80", "--seed", "2", "--set", "network.alpha=0.2"]
    assert cli.main([*args, "--out", str(out), "--no-plots"]) == 0
    assert "80 steps" in capsys.readouterr().out
    assert cli.main(["plot", str(out), "--gif"]) == 0
    assert (out / "figures" / "paths.png").exists()
    assert (out / "figures" / "animation.gif").exists()


def test_sweep_then_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "s"
    args = ["sweep", "collision", "--seeds", "2", "--steps", "50", "--workers", "2"]
    assert cli.main([*args, "--grid", "network.alpha=0.1,0.2", "--out", str(out), "--quiet"]) == 0
    assert "network.alpha=0.2" in capsys.readouterr().out
    assert cli.main(["plot", str(out)]) == 0
    assert (out / "figures" / "reinforcement.png").exists()


def test_reproduce_writes_a_report(tmp_path: Path) -> None:
    out = tmp_path / "rep"
    assert cli.main(["reproduce", "--out", str(out), "--seeds", "1", "--steps", "150"]) == 0
    text = (out / "report.md").read_text()
    assert "| experiment | claim | paper | ours | matched | rule |" in text
    assert (out / "figures" / "policies.png").stat().st_size > 0


def test_bad_arguments_and_configs_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["demo", "--steps", "0"]) == 2
    assert cli.main(["run", "collision", "--set", "network.alpha=-1", "--steps", "5"]) == 1
    assert "alpha" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main(["no-such-command"])


def test_python_dash_m_and_help() -> None:
    for cmd in ("run", "sweep", "plot", "reproduce", "demo"):
        out = subprocess.run(
            [sys.executable, "-m", "rrl", cmd, "--help"], capture_output=True, text=True, check=True
        )
        assert "usage: rrl" in out.stdout, cmd


def test_run_with_a_preset_writes_it_into_the_resolved_config(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    out = tmp_path / "fast"
    args = ["run", "collision", "--steps", "20", "--preset", "fast-predictor", "--no-plots"]
    assert cli.main([*args, "--out", str(out)]) == 0
    saved = json.loads((out / "config.json").read_text())
    assert saved["preset"] == "fast-predictor" and saved["network"]["mu"] == 0.05
    assert cli.main(["run", "collision", "--steps", "2", "--preset", "nope"]) == 1
    assert "unknown preset `nope`" in capsys.readouterr().err


def test_two_runs_into_one_folder_do_not_replace_each_other(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The second `rrl run` replaced the first; with --no-plots the first's figures
    # stayed beside the second's metrics.
    out = str(tmp_path / "r")
    base = ["run", "collision", "--steps", "60", "--out", out]
    assert cli.main([*base, "--seed", "1"]) == 0
    assert (tmp_path / "r" / "figures" / "paths.png").exists()
    capsys.readouterr()
    assert cli.main([*base, "--seed", "2", "--no-plots"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds a different run" in err and "--overwrite" in err
    assert load(out).config.seed == 1
    assert cli.main([*base, "--seed", "2", "--no-plots", "--overwrite"]) == 0
    assert load(out).config.seed == 2 and not (tmp_path / "r" / "figures").exists()


def test_default_folders_tell_presets_steps_and_settings_apart(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # runs/collision-seed0 was shared by `paper` and `fast-predictor`; a sweep with
    # other --steps replaced the default sweep folder.
    monkeypatch.chdir(tmp_path)
    run = ["run", "collision", "--steps", "40", "--no-plots"]
    assert cli.main(run) == 0
    assert cli.main([*run, "--preset", "fast-predictor"]) == 0
    assert cli.main([*run, "--set", "network.alpha=0.2"]) == 0
    assert cli.main(["run", "collision", "--steps", "2000", "--no-plots"]) == 0
    sweep = ["sweep", "collision", "--seeds", "1", "--workers", "1", "--quiet"]
    assert cli.main([*sweep, "--steps", "30"]) == 0
    assert cli.main([*sweep, "--steps", "40"]) == 0
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == [
        "collision-fast-predictor-seed0-steps40",
        "collision-robust-seed0",
        "collision-robust-seed0-steps40",
        "collision-robust-seed0-steps40-network.alpha=0.2",
        "sweep-collision-robust-steps30",
        "sweep-collision-robust-steps40",
    ]


def test_errors_of_the_file_system_are_one_line_not_a_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert cli.main(["run", "collision", "--steps", "20", "--out", "/dev/null/x"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("rrl: cannot write run folder /dev/null/x") and err.count("\n") == 1
    (tmp_path / "half").mkdir()
    (tmp_path / "half" / "config.json").write_text("{}")
    assert cli.main(["plot", str(tmp_path / "half")]) == 1
    assert "not a whole run" in capsys.readouterr().err


def test_a_config_with_python_code_needs_allow_python(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "cli_teacher.py").write_text("def teach(a, r):\n    return 0.5\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    exp = tmp_path / "exp.toml"
    exp.write_text('steps = 20\n[teacher]\npython = "cli_teacher:teach"\n')
    out = str(tmp_path / "r")
    assert cli.main(["run", str(exp), "--out", out, "--no-plots"]) == 1
    assert "--allow-python" in capsys.readouterr().err
    assert cli.main(["run", str(exp), "--out", out, "--no-plots", "--allow-python"]) == 0
    assert set(load(out).metrics["reward"]) == {0.5}


CTRL_C = """
import sys
from rrl import cli
sys.exit(cli.main(sys.argv[1:]))
"""


@pytest.mark.skipif(sys.platform == "win32", reason="process groups and SIGINT")
def test_ctrl_c_stops_a_sweep_keeps_its_runs_and_says_how_to_resume(tmp_path: Path) -> None:
    # Ctrl-C printed a 22-line traceback, no word about resuming, and took ~10 s (this
    # checks the behaviour, not the time).
    out = tmp_path / "S"
    args = ["sweep", "collision", "--seeds", "16", "--steps", "20000", "--workers", "2"]
    args += ["--out", str(out), "--quiet"]
    proc = subprocess.Popen(
        [sys.executable, "-c", CTRL_C, *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group: the signal a terminal sends
    )
    deadline = time.monotonic() + 300
    while not list(out.glob("base/seed-*/manifest.json")) and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)  # a hung sweep must not outlive the test
        proc.communicate()
        raise
    assert proc.returncode == 130, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    m = re.fullmatch(r"rrl: interrupted: (\d+) of 16 runs done; resume: (.*)\n", err)
    assert m, err
    finished = sorted(out.glob("base/seed-*"))
    assert int(m.group(1)) == len(finished) >= 1
    for d in finished:
        load(d)  # every folder in place is a whole run
    assert m.group(2).split()[:2] == ["rrl", "sweep"] and str(out) in m.group(2)
    stamps = {d: (d / "manifest.json").stat().st_mtime_ns for d in finished}
    assert cli.main(args) == 0  # the command it printed
    assert len(list(out.glob("base/seed-*/manifest.json"))) == 16
    assert all((d / "manifest.json").stat().st_mtime_ns == t for d, t in stamps.items())


def test_set_keys_are_config_fields_only_and_flags_win(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # `--set steps=...` beside --steps raised TypeError (a traceback), and `--set`
    # keys reached rrl.run's own arguments (`teacher`, `allow_python`).
    out = str(tmp_path / "r")
    assert (
        cli.main(
            ["run", "collision", "--set", "steps=30", "--steps", "20", "--out", out, "--no-plots"]
        )
        == 0
    )
    assert len(load(out).metrics) == 20
    capsys.readouterr()
    for bad in ("teacher=policy2", "allow_python=true", "source=x", "steps=abc"):
        args = ["run", "collision", "--set", bad, "--no-plots", "--out", str(tmp_path / "x")]
        assert cli.main(args) == 1, bad
        err = capsys.readouterr().err
        assert err.startswith("rrl: ") and err.count("\n") == 1, err


def _all_parsers() -> list[argparse.ArgumentParser]:
    top = cli.parser()
    subs = next(a for a in top._actions if isinstance(a, argparse._SubParsersAction))
    return [top, *subs.choices.values()]


def test_every_command_and_option_is_described() -> None:
    for p in _all_parsers():
        assert p.description, p.prog
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                assert all(c.help for c in action._choices_actions)
                continue
            assert action.help and action.help != argparse.SUPPRESS, (p.prog, action.dest)
            assert "rrl." not in action.help and "MODEL.md" not in action.help, action.help


@pytest.mark.parametrize("cmd", ["run", "sweep"])
def test_run_and_sweep_help_list_what_ships(cmd: str) -> None:
    from rrl.experiment import shipped_experiments

    text = " ".join(_help(cmd).split())
    for name in [*shipped_experiments(), *rrl.PRESETS, *rrl.Arena.names(), *rrl.arenas.FAMILIES]:
        assert f" {name} " in f" {text} ".replace(",", " "), (cmd, name)
    for name in rrl.Teacher.names():
        assert name in text, name
    assert "Experiment 1 of the paper" in text and "robust (default)" in text
    for reference in ("(B.5)", "docs/RESULTS.md,", "rrl.PRESETS", "MODEL.md"):
        assert reference not in text, reference


def _help(cmd: str) -> str:
    sub = next(p for p in _all_parsers() if p.prog == f"rrl {cmd}")
    return sub.format_help()


def test_reproduce_writes_under_runs_unless_doc_is_given(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import rrl.study.results as results

    seen: dict[str, object] = {}

    def fake(doc: Path | None, runs: Path, **kw: object) -> Path:
        seen.update(doc=doc, runs=runs, **kw)
        return runs / "RESULTS.md" if doc is None else doc

    monkeypatch.setattr(results, "write_results", fake)
    assert cli.main(["reproduce", "--full"]) == 0
    assert seen["doc"] is None and seen["runs"] == Path("runs/results") and seen["bar"] is None
    assert cli.main(["reproduce", "--full", "--doc", "d.md", "--no-progress"]) == 0
    assert seen["doc"] == Path("d.md") and seen["bar"] is False
    assert cli.parser().parse_args(["reproduce"]).out == "runs/reproduce"


def test_the_study_bar_is_drawn_only_when_asked(capsys: pytest.CaptureFixture[str]) -> None:
    from rrl.study.progress import StudyBar

    with StudyBar(4, show=True, desc="study") as bar:
        bar(1)
        bar(3)
        bar.say("phase two")
    captured = capsys.readouterr()
    assert "study" in captured.err and "4/4" in captured.err and "phase two" in captured.out
    with StudyBar(4) as quiet:  # stderr is not a terminal under pytest
        quiet(2)
        quiet.say("alone")
    captured = capsys.readouterr()
    assert quiet.done == 2 and not quiet.shown and captured.err == "" and "alone" in captured.out


@pytest.mark.skipif(sys.platform == "win32", reason="needs a pty")
def test_the_study_bar_is_drawn_on_a_terminal_of_unknown_size() -> None:
    import pty

    code = (
        "from rrl.study.progress import StudyBar\n"
        "with StudyBar(4, desc='study') as bar:\n"
        "    bar(4)\n"
    )
    pid, fd = pty.fork()
    if pid == 0:  # the child: its stderr is the pty, whose size is 0 x 0
        os.execv(sys.executable, [sys.executable, "-c", code])
    out = b""
    while True:
        try:
            chunk = os.read(fd, 4096)
        except OSError:
            break
        if not chunk:
            break
        out += chunk
    os.waitpid(pid, 0)
    assert "study: 100%" in out.decode(errors="replace") and "4/4" in out.decode()


def test_reproduce_help_names_the_presets_it_accepts() -> None:
    from rrl.study import design

    text = " ".join(_help("reproduce").split())
    for name in design.PRESET_NAMES:
        assert name in text
    for name in set(rrl.PRESETS) - set(design.PRESET_NAMES):  # robust: not in the study
        assert f" {name}" not in text.split("--preset NAME")[-1].split("--no-progress")[0]
