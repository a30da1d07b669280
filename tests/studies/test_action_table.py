"""studies/action_table.py: a controller flown as it is and confined to the 13 actions, on held-out seeds."""


from cli_scripts import ROOT, script
from forked_cli import run_many

from studies.action_table import fly


def test_confining_the_pid_to_the_table_changes_what_it_flies():
    own = fly("pid", False, [10000], 60)
    confined = fly("pid", True, [10000], 60)
    assert own[0] == confined[0] == 1  # both keep the target over 6 s
    assert own != confined  # the nearest action is not the PID's command: the episode differs
    assert own[1] < confined[1]  # and the tuned command holds d* more closely


def test_cli_prints_both_rows_and_refuses_bad_input_in_one_line():
    ok, bad = run_many([(script("action_table.py"), ["--controllers", "pid", "--episodes", "1", "--max-steps", "20"],
                         ROOT), (script("action_table.py"), ["--controllers", "nope"], ROOT)])
    assert ok.returncode == 0, ok.stderr
    assert "| pid | its own | 1/1 |" in ok.stdout and "| pid | nearest of the 13 actions |" in ok.stdout
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "nope" in bad.stderr
