"""Many command lines from one warm interpreter, each in a process of its own.

A cold ``python studies/<name>.py`` spends about 5 s importing torch, scipy and matplotlib before it
reads its first argument: 48 bad-input cases cost about 5 min of a 12.7 min suite. ``run_many``
starts one runner (this file), which imports the scripts' modules once and then forks a child per
call; the child runs the script as ``__main__`` exactly as ``python studies/<name>.py ARGS`` would
(argv, working folder, ``sys.path[0]``), so its exit status, stdout and stderr are a real
process's. A child that runs past ``timeout`` is killed and reported with exit status -9.
"""

from __future__ import annotations

import importlib
import json
import os
import runpy
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Mapping, Sequence
from pathlib import Path

RUNNER = Path(__file__).resolve()


def run_many(calls: Sequence[tuple[Path, Sequence[str], Path]], env: Mapping[str, str] | None = None,
             timeout: float = 120.0) -> list[subprocess.CompletedProcess]:
    """Run each ``(script, argv, cwd)``; results in the order given."""
    payload = json.dumps({"timeout": timeout,
                          "calls": [{"script": str(s), "argv": list(a), "cwd": str(c)} for s, a, c in calls]})
    proc = subprocess.run([sys.executable, str(RUNNER)], input=payload, capture_output=True, text=True,
                          timeout=60 + timeout * len(calls), env=None if env is None else dict(env))
    if proc.returncode != 0:
        raise RuntimeError(f"the command-line runner failed ({proc.returncode}): {proc.stderr}")
    return [subprocess.CompletedProcess([str(s), *a], r["returncode"], r["stdout"], r["stderr"])
            for (s, a, _), r in zip(calls, json.loads(proc.stdout), strict=True)]


def _exit_status(code: object) -> int:
    """What the interpreter makes of ``SystemExit(code)``: None is 0, an int itself, anything else is
    printed to stderr and gives 1."""
    if code is None:
        return 0
    if isinstance(code, int):
        return code
    print(code, file=sys.stderr)
    return 1


def _child(call: Mapping[str, object], out: int, err: int) -> None:
    code = 1
    try:
        os.dup2(out, 1)
        os.dup2(err, 2)
        os.chdir(str(call["cwd"]))
        script = str(call["script"])
        sys.argv = [script, *call["argv"]]  # type: ignore[misc]
        sys.path.insert(0, str(Path(script).parent))
        try:
            runpy.run_path(script, run_name="__main__")
            code = 0
        except SystemExit as exc:
            code = _exit_status(exc.code)
    except BaseException:
        traceback.print_exc()
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)


def _wait(pid: int, timeout: float) -> int:
    deadline = time.monotonic() + timeout
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            return os.waitstatus_to_exitcode(status)
        if time.monotonic() > deadline:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            return -9
        time.sleep(0.01)


def _serve(calls: Sequence[Mapping[str, object]], timeout: float) -> list[dict[str, object]]:
    for name in sorted({Path(str(c["script"])).stem for c in calls}):
        importlib.import_module(f"studies.{name}")
    results = []
    for call in calls:
        with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
            sys.stdout.flush()
            sys.stderr.flush()
            pid = os.fork()
            if pid == 0:
                _child(call, out.fileno(), err.fileno())
            code = _wait(pid, timeout)
            texts = []
            for f in (out, err):
                f.seek(0)
                texts.append(f.read().decode("utf-8", errors="replace"))
        results.append({"returncode": code, "stdout": texts[0], "stderr": texts[1]})
    return results


if __name__ == "__main__":
    del sys.path[0]  # this file's folder: tests/sim would shadow the sim package as a namespace
    request = json.loads(sys.stdin.read())
    json.dump(_serve(request["calls"], float(request["timeout"])), sys.stdout)
