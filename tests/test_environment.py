"""The locked environment: requirements.lock pins every package with hashes and satisfies pyproject.toml's
ranges (checked with `packaging`), environment.md's versions are the lock's, the Makefile installs the lock
and re-installs when it changes, and the nbstripout git filter strips outputs (in a throw-away repository)."""

import importlib.metadata
import importlib.util
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import tomllib
import urllib.request
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

from robotsp.paths import project_root

REPO_ROOT = project_root(Path(__file__).parent)

LOCK = REPO_ROOT / "requirements.lock"
ENV_MD = REPO_ROOT / "environment.md"
needs_make = pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")


def _lock() -> dict[str, tuple[str, list[str]]]:
    """name -> (version, hashes) from the lock, each requirement being `name==version \\` + hash lines."""
    entries: dict[str, tuple[str, list[str]]] = {}
    for block in re.split(r"\n(?=[^\s#])", LOCK.read_text()):
        if block.startswith("#") or not block.strip():
            continue
        head = block.split("\\")[0].strip()
        m = re.fullmatch(r"([A-Za-z0-9][A-Za-z0-9._-]*)==(\S+)", head)
        assert m, f"requirements.lock: not an exact pin: {head!r}"
        name = canonicalize_name(m.group(1))
        assert name not in entries, f"requirements.lock: {name} pinned twice"
        entries[name] = (m.group(2), re.findall(r"--hash=sha256:([0-9a-f]{64})", block))
    return entries


def _direct() -> list[Requirement]:
    project = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["project"]
    return [Requirement(r) for r in project["dependencies"] + project["optional-dependencies"]["dev"]]


def _table() -> list[tuple[list[str], str]]:
    """(backticked package names, version cell) of each row of environment.md's generated table."""
    text = ENV_MD.read_text()
    block = text[text.index("<!-- lock-versions:begin") : text.index("<!-- lock-versions:end -->")]
    rows = [line.split("|") for line in block.splitlines() if line.startswith("| `")]
    return [(re.findall(r"`([^`]+)`", cells[1]), cells[2].strip()) for cells in rows]


def test_lock_pins_every_package_exactly_with_hashes():
    """Every entry of the lock is one `name==version` with at least one SHA-256 hash, no package twice, and
    the
    header names `make lock` as the command that made it."""
    lock = _lock()
    assert len(lock) > 50
    assert all(hashes for _, hashes in lock.values()), [n for n, (_, h) in lock.items() if not h]
    assert "make lock" in LOCK.read_text().split("\n", 3)[1]


def test_lock_satisfies_every_direct_dependency():
    """Each dependency of pyproject.toml (runtime and dev, extras' packages included) is in the lock at a
    version
    inside its range, so the lock is not stale after a pyproject edit."""
    lock = _lock()
    for req in _direct():
        name = canonicalize_name(req.name)
        assert name in lock, f"{req.name} is in pyproject.toml but not in requirements.lock: run `make lock`"
        assert req.specifier.contains(Version(lock[name][0]), prereleases=True), (str(req), lock[name][0])
    assert "distributed" in lock  # dask[distributed]'s extra


def test_environment_md_versions_are_the_locks():
    """environment.md's table gives, for every row, exactly the locked versions of the packages it names,
    lists
    every direct dependency, and states the lock's package count."""
    lock = _lock()
    rows = _table()
    for names, cell in rows:
        assert cell == ", ".join(lock[canonicalize_name(n)][0] for n in names), (names, cell)
    listed = {canonicalize_name(n) for names, _ in rows for n in names}
    missing = {canonicalize_name(r.name) for r in _direct()} - listed
    assert not missing, f"environment.md's table lacks {sorted(missing)}"
    assert f"pins **{len(lock)}** packages" in ENV_MD.read_text()


def test_installed_packages_are_the_locked_versions():
    """In the repository's own .venv (what make installs), every locked package is installed at its pinned
    version."""
    if sys.prefix != str(REPO_ROOT / ".venv"):
        pytest.skip(f"running in {sys.prefix}, not the repository's .venv installed from the lock")
    wrong = {}
    for name, (version, _) in _lock().items():
        try:
            installed = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            installed = None
        if installed is None or Version(installed) != Version(version):
            wrong[name] = (version, installed)
    assert not wrong, f"locked vs installed: {wrong}"


def test_lock_versions_script_fills_the_table():
    """tools/lock_versions.py writes each row's versions in the order of its names, leaves the rest of the
    file as
    is, updates the count, and stops naming a package the lock lacks."""
    spec = importlib.util.spec_from_file_location("lock_versions", REPO_ROOT / "tools" / "lock_versions.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    md = (
        "intro\n<!-- lock-versions:begin -->\nthe lock pins **0** packages\n\n| package | version | role |\n"
        "|---|---|---|\n| `PyYAML`, `numpy` (np) | 1 | files |\n<!-- lock-versions:end -->\n"
        "outro | `x` | 1 |\n"
    )
    versions = tool.pins("numpy==2.4.6 \\\n    --hash=sha256:00\npyyaml==6.0.4\n    # via x\n")
    assert versions == {"numpy": "2.4.6", "pyyaml": "6.0.4"}
    out = tool.fill(md, versions)
    assert "| `PyYAML`, `numpy` (np) | 6.0.4, 2.4.6 | files |" in out and "pins **2** packages" in out
    assert out.startswith("intro\n") and out.endswith("outro | `x` | 1 |\n")
    with pytest.raises(SystemExit, match="numpy"):
        tool.fill(md, {"pyyaml": "6.0.4"})


@needs_make
def test_make_installs_the_lock_and_reinstalls_when_it_changes():
    """`make install`, when the lock or pyproject.toml is newer than the last install, installs the lock with
    hashes and without resolving (--no-deps), by uv or else by pip, then robotsp itself editable."""
    for changed in ("requirements.lock", "pyproject.toml"):
        out = subprocess.run(
            ["make", "-n", "-W", changed, "install"],
            cwd=REPO_ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        uv = "uv pip install -q --python .venv/bin/python"
        assert f"{uv} --compile-bytecode --require-hashes --no-deps -r requirements.lock" in out
        assert f"{uv} --no-deps -e ." in out
        assert (
            "python -m pip install -q --require-hashes --no-deps -r requirements.lock" in out
        )  # the fallback
        assert "python -m pip install -q --no-deps -e ." in out


def _filter_command() -> str:
    """The clean filter `make install` configures, as git will run it."""
    m = re.search(
        r"git config filter\.nbstripout\.clean \\\n\s*'([^']+)'", (REPO_ROOT / "Makefile").read_text()
    )
    assert m, "the Makefile sets no nbstripout clean filter"
    return m.group(1).replace("$$", "$").replace("$(VENV)", ".venv")


@pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")
def test_git_filter_strips_notebook_outputs(tmp_path):
    """With .gitattributes and the filter make sets, a notebook staged with outputs is stored without them
    (tags
    and cell ids kept); without .venv/bin/nbstripout the filter passes the file through unchanged,
    silently."""
    nbstripout = shutil.which("nbstripout", path=str(REPO_ROOT / ".venv" / "bin")) or shutil.which(
        "nbstripout"
    )
    if nbstripout is None:
        pytest.skip("nbstripout is not installed (make install puts it into .venv)")
    assert "*.ipynb filter=nbstripout" in (REPO_ROOT / ".gitattributes").read_text()
    repo = tmp_path / "repo"
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@example.org"]
    subprocess.run(["git", "init", "-q", str(repo)], check=True)
    shutil.copy(REPO_ROOT / ".gitattributes", repo)
    subprocess.run([*git, "config", "filter.nbstripout.clean", _filter_command()], check=True)
    (repo / ".venv" / "bin").mkdir(parents=True)
    (repo / ".venv" / "bin" / "nbstripout").symlink_to(nbstripout)
    nb = json.loads((REPO_ROOT / "notebooks" / "01_tsp_solvers.ipynb").read_text())
    code = next(
        c
        for c in nb["cells"]
        if c["cell_type"] == "code" and "parameters" not in c["metadata"].get("tags", [])
    )
    code["execution_count"] = 7
    code["outputs"] = [{"output_type": "stream", "name": "stdout", "text": ["secret output\n"]}]
    (repo / "nb.ipynb").write_text(json.dumps(nb, indent=1))
    subprocess.run([*git, "add", "nb.ipynb"], check=True)
    staged = json.loads(
        subprocess.run([*git, "show", ":nb.ipynb"], check=True, capture_output=True, text=True).stdout
    )
    cells = [c for c in staged["cells"] if c["cell_type"] == "code"]
    assert all(c["outputs"] == [] and c["execution_count"] is None for c in cells)
    assert [c["id"] for c in staged["cells"]] == [c["id"] for c in nb["cells"]]
    assert any("parameters" in c["metadata"].get("tags", []) for c in cells)
    (repo / ".venv" / "bin" / "nbstripout").unlink()
    (repo / "other.ipynb").write_text(json.dumps(nb, indent=1))
    added = subprocess.run([*git, "add", "other.ipynb"], check=True, capture_output=True, text=True)
    assert added.stderr == ""  # no failing filter to report
    passed = subprocess.run([*git, "show", ":other.ipynb"], check=True, capture_output=True, text=True).stdout
    assert passed == (repo / "other.ipynb").read_text()


@needs_make
def test_git_filter_setup_is_idempotent_and_harmless_outside_git(tmp_path):
    """`make git-filters` does nothing outside a git checkout and sets the same configuration however often it
    runs inside one."""
    for f in ("Makefile", "notebooks/notebooks.mk"):
        (tmp_path / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO_ROOT / f, tmp_path / f)
    run = ["make", "--no-print-directory", "-s", "git-filters"]
    subprocess.run(run, cwd=tmp_path, check=True, capture_output=True)
    assert not (tmp_path / ".git").exists()
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    configs = []
    for _ in range(2):
        subprocess.run(run, cwd=tmp_path, check=True, capture_output=True)
        configs.append(
            subprocess.run(
                ["git", "-C", str(tmp_path), "config", "--get-all", "filter.nbstripout.clean"],
                check=True,
                capture_output=True,
                text=True,
            ).stdout
        )
    assert configs[0] == configs[1] and configs[0].count("\n") == 1 and "nbstripout" in configs[0]


@needs_make
def test_git_filter_setup_leaves_no_notebook_for_git_status_to_filter_again(tmp_path):
    """In a checkout whose index is as old as its notebooks (a fresh clone: every entry "racily clean"),
    `make git-filters` refreshes the index, so that git status afterwards runs the notebook filter on no
    notebook (each run costs seconds of nbstripout) and the tree reads clean."""
    import os

    for f in ("Makefile", "notebooks/notebooks.mk", ".gitattributes", "notebooks/00_demo.ipynb"):
        (tmp_path / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO_ROOT / f, tmp_path / f)
    git = ["git", "-C", str(tmp_path), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    subprocess.run([*git, "add", "-A"], check=True)
    subprocess.run([*git, "commit", "-qm", "x"], check=True)
    past = os.stat(tmp_path / ".git" / "index").st_mtime - 5
    for f in (".git/index", "notebooks/00_demo.ipynb"):
        os.utime(tmp_path / f, (past, past))
    subprocess.run(["make", "--no-print-directory", "-s", "git-filters"], cwd=tmp_path, check=True)
    log = tmp_path / "filtered.log"
    subprocess.run([*git, "config", "filter.nbstripout.clean", f"sh -c 'echo %f >> {log}; cat'"], check=True)
    status = subprocess.run([*git, "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                            text=True, check=True)  # fmt: skip
    assert status.stdout == "" and not log.exists(), log.read_text() if log.exists() else status.stdout


@needs_make
def test_make_lab_serves_the_notebooks_with_the_project_kernel():
    """`make lab` starts JupyterLab on notebooks/ whose python3 kernel is the repository's .venv Python; the
    server is stopped again (its whole process group). Outside the installed .venv only the command is
    checked."""
    dry = subprocess.run(
        ["make", "-n", "lab"], cwd=REPO_ROOT, capture_output=True, text=True, check=True
    ).stdout
    assert ".venv/bin/jupyter lab --ServerApp.root_dir=notebooks" in dry
    if sys.prefix != str(REPO_ROOT / ".venv"):
        pytest.skip(f"running in {sys.prefix}, not the repository's .venv: not starting a server")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    args = f"--no-browser --ip 127.0.0.1 --port {port} --IdentityProvider.token=robotsp-test"
    server = subprocess.Popen(
        ["make", "-s", "lab", f"LAB_ARGS={args}"],
        cwd=REPO_ROOT,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )

    def get(path):
        req = urllib.request.Request(
            f"http://127.0.0.1:{port}{path}", headers={"Authorization": "token robotsp-test"}
        )
        with urllib.request.urlopen(req, timeout=5) as r:
            return json.load(r)

    try:
        deadline = time.monotonic() + 90
        while True:
            try:
                get("/api/status")
                break
            except OSError:
                assert server.poll() is None, "make lab exited"
                assert time.monotonic() < deadline, "JupyterLab did not answer within 90 s"
                time.sleep(0.5)
        spec = get("/api/kernelspecs")["kernelspecs"]["python3"]["spec"]
        assert spec["argv"][0] == str(REPO_ROOT / ".venv" / "bin" / "python")
        names = {c["name"] for c in get("/api/contents/")["content"]}
        assert {p.name for p in (REPO_ROOT / "notebooks").glob("*.ipynb")} <= names
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=30)


def test_every_notebook_opens_with_its_run_times():
    """The first markdown cell of every notebook has, right under its title, one line with the run time at
    full
    size and with QUICK=1."""
    line = re.compile(
        r"\*Run time on 2 cores: about (\d+ min )?\d+ s at full size \(`make figures`\), "
        r"about (\d+ min )?\d+ s with `QUICK=1`\.\*"
    )
    books = sorted((REPO_ROOT / "notebooks").glob("*.ipynb"))
    assert books
    for path in books:
        first = json.loads(path.read_text())["cells"][0]
        lines = "".join(first["source"]).split("\n")
        assert first["cell_type"] == "markdown" and lines[0].startswith("# "), path.name
        assert line.fullmatch(lines[2]), (path.name, lines[2])


def test_the_stated_run_times_match_the_committed_full_run():
    """Each notebook's stated full-size run time is that of the committed full run: within half (plus 30 s of
    kernel start and plotting) of the longest wall time its result sidecars record (data/results/*.json, each
    from the notebook's start to that table's save); a stale line fails."""
    stated = {}
    for path in sorted((REPO_ROOT / "notebooks").glob("*.ipynb")):
        line = "".join(json.loads(path.read_text())["cells"][0]["source"]).split("\n")[2]
        m = re.search(r"about (?:(\d+) min )?(\d+) s at full size", line)
        stated[path.stem] = 60 * int(m.group(1) or 0) + int(m.group(2))
    measured: dict[str, float] = {}
    for path in (REPO_ROOT / "data" / "results").glob("*.json"):
        side = json.loads(path.read_text())
        measured[side["notebook"]] = max(measured.get(side["notebook"], 0.0), float(side["wall_time"]))
    assert set(measured) <= set(stated) and len(measured) >= 6
    for name, wall in measured.items():
        assert wall <= 1.5 * stated[name] + 30 and stated[name] <= 1.5 * wall + 30, (name, stated[name], wall)


def test_make_test_compiles_the_numba_kernels_for_the_tests():
    """`make test` compiles Step 1's numba kernels (python -m robotsp.kernels tsp) before pytest starts its
    workers, and starts RoboTSP+'s (gtsp) beside them, in the background (a worker needing them first waits
    on their lock); each family's cache files are then next to its sources (Step 1's tour search, RoboTSP+'s
    search); an unknown family is one line and exit 1."""
    makefile = (REPO_ROOT / "Makefile").read_text()
    recipe = makefile.split("\ntest: $(READY)\n", 1)[1].split("\n\n", 1)[0]
    assert "-m robotsp.kernels tsp && $(PY) -m pytest" in recipe
    gtsp = recipe.index("-m robotsp.kernels gtsp")
    assert gtsp < recipe.index("-m pytest") and recipe[gtsp:].split("\n", 1)[0].rstrip(" \\;").endswith(
        "g=$$!"
    )
    for family, folder in (("tsp", "robotsp/tsp"), ("gtsp", "robotsp/gtsp/search")):
        r = subprocess.run([sys.executable, "-m", "robotsp.kernels", family], capture_output=True, text=True,
                           cwd=REPO_ROOT)  # fmt: skip
        assert r.returncode == 0 and f"numba kernels ({family}) compiled and cached" in r.stdout, r.stderr
        assert list((REPO_ROOT / folder / "__pycache__").glob("*.nbi")), folder
    r = subprocess.run([sys.executable, "-m", "robotsp.kernels", "cuda"], capture_output=True, text=True)
    assert r.returncode == 1 and r.stderr.strip().splitlines() == [
        "robotsp.kernels: unknown kernel family 'cuda'; choose from tsp, gtsp"
    ]


def test_one_process_at_a_time_compiles_robotsp_plus_s_kernels(monkeypatch):
    """RoboTSP+'s warm-up (its kernels compiled or loaded from the cache) runs holding the family's lock
    file, which excludes another process: while this process holds it, a second process cannot take it, and
    can once it is released."""
    import robotsp.gtsp.search.driver as driver
    from robotsp import kernel_lock

    path = kernel_lock.lock_path("gtsp")
    probe = (
        "import fcntl, sys\n"
        f"f = open({str(path)!r}, 'a')\n"
        "wait = fcntl.LOCK_EX if sys.argv[1:] == ['wait'] else fcntl.LOCK_EX | fcntl.LOCK_NB\n"
        "try:\n    fcntl.flock(f, wait)\nexcept BlockingIOError:\n    sys.exit(3)\n"
    )
    held = []

    def warm():
        held.append(subprocess.run([sys.executable, "-c", probe]).returncode)
        return 0.0

    monkeypatch.setitem(driver._WARM, "done", False)
    monkeypatch.setattr(driver, "_warm_up", warm)
    assert driver.warm_up() == 0.0
    assert held == [3]
    # released: a waiting taker gets it (another test process may hold it a moment for its own warm-up)
    assert subprocess.run([sys.executable, "-c", probe, "wait"], timeout=600).returncode == 0
    assert kernel_lock.lock_path("gtsp") != kernel_lock.lock_path("tsp")
