"""Many command lines from one warm interpreter, each in a process of its own.

A cold ``python studies/<name>.py`` spends about 5 s importing torch, scipy and matplotlib before it
reads its first argument: 48 bad-input cases cost about 5 min of a 12.7 min suite. ``run_many``
starts one runner (this file), which imports the scripts' modules once and then forks a child per
call; the child runs the script as ``__main__`` exactly as ``python studies/<name>.py ARGS`` would
(argv, working folder, ``sys.path[0]``), so its exit status, stdout and stderr are a real
process's. A call whose script is a subcommand's name (``"case-study"``) runs it as ``chasebench
case-study ARGS`` would (``chasebench.console.main``). A child that runs past ``timeout`` is killed
and reported with exit status -9.
"""

from __future__ import annotations

import ast
import contextlib
import importlib
import importlib.util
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
from typing import Any

RUNNER = Path(__file__).resolve()


def run_many(calls: Sequence[tuple[Path | str, Sequence[str], Path]], env: Mapping[str, str] | None = None,
             timeout: float = 120.0) -> list[subprocess.CompletedProcess]:
    """Run each ``(script, argv, cwd)``, ``script`` a path or a ``chasebench`` subcommand's name;
    results in the order given."""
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
        try:
            if script in _commands():
                from chasebench.console import main as console_main

                sys.argv = ["chasebench", script, *call["argv"]]  # type: ignore[misc]
                code = console_main(sys.argv[1:])
            else:
                sys.argv = [script, *call["argv"]]  # type: ignore[misc]
                sys.path.insert(0, str(Path(script).parent))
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


def _commands() -> dict[str, Any]:
    """The console's subcommands; imported only once the runner's own folder has left sys.path (its
    tests/sim would shadow the sim package as a namespace)."""
    from chasebench.console import COMMANDS

    return COMMANDS


def _source(script: str) -> Path:
    """The file a call runs: the script, or a subcommand's module."""
    if script in _commands():
        name = _commands()[script].module
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            raise FileNotFoundError(f"no module {name} for chasebench {script}")
        return Path(spec.origin)
    return Path(script)


def _warm(path: Path) -> None:
    """Import every module the file imports, at its top or inside its functions (the commands load
    torch, pybullet and the simulator only once their arguments are read): the children start warm."""
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        for name in names:
            with contextlib.suppress(ImportError):  # an optional extra (ray, onnx): the command says so itself
                importlib.import_module(name)


def _serve(calls: Sequence[Mapping[str, object]], timeout: float) -> list[dict[str, object]]:
    for path in sorted({_source(str(c["script"])) for c in calls}):
        _warm(path)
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
