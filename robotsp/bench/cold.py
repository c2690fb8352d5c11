"""`robotsp solve --no-plan` in a fresh process (245 holes, the paper's cell, π/4): Steps 1–2 CPU and wall on
the kernels compiled ahead of time and on numba's JIT kernels (loaded from its cache), and the command's wall
time."""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: runs ``robotsp solve --no-plan`` in this fresh process, timing its Steps 1-2 calls (make_problem, solve)
_PROBE = """
import contextlib, io, json, sys, time
import robotsp.methods, robotsp.problem
from robotsp.cli import main
from robotsp.tsp.ahead_of_time import jit_kernels
spent = [0.0, 0.0]
def timed(fn):
    def call(*args, **kwargs):
        c0, w0 = time.process_time(), time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            spent[0] += time.process_time() - c0
            spent[1] += time.perf_counter() - w0
    return call
robotsp.problem.make_problem = timed(robotsp.problem.make_problem)
robotsp.methods.solve = timed(robotsp.methods.solve)
with jit_kernels() if sys.argv[1] == "jit" else contextlib.nullcontext():
    with contextlib.redirect_stdout(io.StringIO()):
        code = main(["solve", "--no-plan", "--out", sys.argv[2]])
sol = json.load(open(sys.argv[2]))
print(json.dumps({"code": code, "cpu": spent[0], "wall": spent[1], "recorded": sol["cpu_time"],
                  "stages": sol["stage_cpu_time"], "numba": "numba" in sys.modules}))
"""


def _probe(kernels: str) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "s.json")
        r = subprocess.run(
            [sys.executable, "-c", _PROBE, kernels, out], capture_output=True, text=True, check=True
        )
    result = json.loads(r.stdout.strip().splitlines()[-1])
    if result["code"] != 0:
        raise RuntimeError(f"robotsp solve exited {result['code']}: {r.stderr.strip()[-500:]}")
    return result


def _command_wall() -> float:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        out = str(Path(tmp) / "s.json")
        cmd = [str(Path(sys.executable).with_name("robotsp")), "solve", "--no-plan", "--quiet", "--out", out]
        subprocess.run(cmd, check=True, capture_output=True)
        return time.perf_counter() - t0


def run(repeats: int = 3) -> list[str]:
    lines = []
    for kernels, label in (("compiled", "compiled ahead of time"), ("jit", "numba JIT, from its cache")):
        runs = sorted((_probe(kernels) for _ in range(repeats)), key=lambda r: r["cpu"])
        cpu = "–".join(f"{r['cpu']:.2f}" for r in (runs[0], runs[-1]))
        wall = "–".join(f"{w:.2f}" for w in (min(r["wall"] for r in runs), max(r["wall"] for r in runs)))
        st = runs[0]["stages"]
        lines.append(
            f"{label}: Steps 1-2 {cpu} s CPU, {wall} s wall over {repeats} fresh processes "
            f"(best: ik {st['ik']:.2f}, tsp {st['tsp']:.2f}, sequence {st['sequence']:.2f} s; the solution "
            f"file's {runs[0]['recorded']:.2f} s); numba started: {runs[0]['numba']}"
        )
    walls = sorted(_command_wall() for _ in range(repeats))
    lines.append(
        f"`robotsp solve --no-plan` on 245 holes: {walls[0]:.2f}–{walls[-1]:.2f} s wall, whole command"
    )
    return lines
