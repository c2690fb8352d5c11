"""``robotsp`` command lines as a user runs them. ``run_cli``: ``main(argv)`` in this process, with what it
writes on stdout and stderr and its exit code (argparse's exits included), warnings shown as a fresh
interpreter shows them. ``run_cli_process``: the same in a new interpreter, for what only a process shows
(the entry point, start-up, the environment, output from compiled code)."""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import threading
import time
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


def _command(args) -> list[str]:
    return [sys.executable, "-m", "robotsp.cli", *map(str, args)]


def run_cli_process(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    """As ``run_cli``, in a new interpreter."""
    return subprocess.run(_command(args), capture_output=True, text=True, env=env)


def start_cli_process(*args: str) -> subprocess.Popen:
    """As ``run_cli_process``, started and left running (``communicate()`` for its output)."""
    return subprocess.Popen(_command(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def at_half_speed(process: subprocess.Popen, period: float = 0.01) -> threading.Thread:
    """Keep ``process`` stopped every other ``period`` seconds until it ends, as a machine busy with another
    job would, so that it takes twice the wall-clock time for its work, on any machine, with no core spent
    on it (Linux: signals go through a pidfd, so they reach this process and no other). Join the returned
    thread after the process ends."""
    pidfd = os.pidfd_open(process.pid)

    def duty():
        try:
            while process.poll() is None:
                signal.pidfd_send_signal(pidfd, signal.SIGSTOP)
                time.sleep(period)
                signal.pidfd_send_signal(pidfd, signal.SIGCONT)
                time.sleep(period)
        except ProcessLookupError:  # it ended and was reaped between two signals
            pass
        finally:
            os.close(pidfd)

    thread = threading.Thread(target=duty, daemon=True)
    thread.start()
    return thread
