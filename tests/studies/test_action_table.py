"""chasebench action-table: a controller flown as it is and confined to the 13 actions, on held-out seeds."""


from cli_scripts import ROOT, script
from forked_cli import run_many

from studies.tools.action_table import fly


def test_confining_the_pid_to_the_table_changes_what_it_flies():
    own = fly("pid", None, [10000], 60)
    confined = fly("pid", 0.5, [10000], 60)
    assert own.kept == confined.kept == 1  # both keep the target over 6 s
    assert own != confined  # the nearest action is not the PID's command: the episode differs
    assert own.mean_abs_error < confined.mean_abs_error  # and the tuned command holds d* more closely
    assert sum(n for _, n in own.kept_by_plane.values()) == 1 and set(own.kept_by_plane) <= {"xy", "yz"}


def test_a_faster_turning_table_is_another_table():
    assert fly("pid", 1.0, [10000], 60) != fly("pid", 0.5, [10000], 60)


def test_cli_prints_both_rows_and_refuses_bad_input_in_one_line():
    ok, bad, fraction = run_many([
        (script("tools/action_table.py"), ["--controllers", "pid", "--episodes", "1", "--max-steps", "20"], ROOT),
        (script("tools/action_table.py"), ["--controllers", "nope"], ROOT),
        (script("tools/action_table.py"), ["--yaw-fractions", "0.5,2"], ROOT)])
    assert ok.returncode == 0, ok.stderr
    assert "| pid | its own | 1/1 |" in ok.stdout and "| pid | nearest of the 13 actions | 1/1 |" in ok.stdout
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "nope" in bad.stderr
    assert fraction.returncode == 2 and fraction.stderr.count("\n") == 1 and "'0.5,2'" in fraction.stderr
    assert "(0, 1]" in fraction.stderr
