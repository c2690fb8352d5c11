"""``robotsp`` command lines as a user runs them. ``run_cli``: ``main(argv)`` in this process, with what it
writes on stdout and stderr and its exit code (argparse's exits included), warnings shown as a fresh
interpreter shows them. ``run_cli_process``: the same in a new interpreter, for what only a process shows
(the entry point, start-up, the environment, output from compiled code)."""

from __future__ import annotations

import io
import os
import subprocess
import sys
import warnings
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass

from robotsp.cli import main


@dataclass(frozen=True)
class Completed:
    """What a command line left: its exit code and its output streams (as ``subprocess.CompletedProcess``)."""

    returncode: int
    stdout: str
    stderr: str


def run_cli(*args: str) -> Completed:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err), warnings.catch_warnings():
        warnings.simplefilter("default")
        try:
            code = main([str(a) for a in args])
        except SystemExit as e:  # argparse's usage errors and --help
            code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    return Completed(code, out.getvalue(), err.getvalue())


def pinned_to(cores: set[int] | None):
    """A ``preexec_fn`` that keeps a new process on ``cores`` (Linux), or None for no restriction."""
    return None if cores is None else (lambda: os.sched_setaffinity(0, cores))


def run_cli_process(
    *args: str, env: dict | None = None, cores: set[int] | None = None
) -> subprocess.CompletedProcess:
    """As ``run_cli``, in a new interpreter (on ``cores`` only, if given)."""
    return subprocess.run(
        [sys.executable, "-m", "robotsp.cli", *map(str, args)],
        capture_output=True,
        text=True,
        env=env,
        preexec_fn=pinned_to(cores),
    )
