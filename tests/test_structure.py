"""The package's seams: each pluggable kind is one Protocol plus one explicit list in its own module whose
members carry their display names, no module imports one that imports it back, importing robotsp has no
side effects and loads only what is used, the CLI forwards every method option, every registered robot
loads with an IK that its forward kinematics confirms, modules and functions stay short enough to read, and
CONTRIBUTING.md's module map names every module."""

import ast
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import robotsp
from robotsp.gtsp import GTSP_SOLVERS
from robotsp.methods import METHODS, option_names
from robotsp.metrics import METRICS
from robotsp.registry import Registry
from robotsp.robot_registry import ROBOTS
from robotsp.tsp import TSP_SOLVERS

PACKAGE = Path(robotsp.__file__).parent
ROOT = PACKAGE.parent
# registry -> (module that must define it from a list literal, the attribute, the contract's method)
REGISTRIES = {
    "TSP_SOLVERS": (TSP_SOLVERS, "tsp/__init__.py", "solve"),
    "GTSP_SOLVERS": (GTSP_SOLVERS, "gtsp/__init__.py", "solve"),
    "METHODS": (METHODS, "methods/__init__.py", "solve"),
    "METRICS": (METRICS, "metrics.py", "of_delta"),
    "ROBOTS": (ROBOTS, "robot_registry.py", None),
}


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def _imports(path: Path) -> set[str]:
    """Every robotsp module ``path`` imports, at any depth of the file (lazy imports included)."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("robotsp")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                mod = f"{base}.{node.module}" if node.module else base
            else:
                mod = node.module or ""
            if not mod.startswith("robotsp"):
                continue
            for a in node.names:  # `from . import viz` imports the module robotsp.viz
                sub = f"{mod}.{a.name}"
                out.add(sub if _is_module(sub) else mod)
    return out - {name}


def _is_module(name: str) -> bool:
    p = ROOT.joinpath(*name.split("."))
    return p.with_suffix(".py").is_file() or (p / "__init__.py").is_file()


def test_no_module_imports_one_that_imports_it_back():
    """The import graph of robotsp/**/*.py (every import statement, lazy ones included) has no cycle."""
    graph = {_module_name(p): _imports(p) for p in PACKAGE.rglob("*.py")}
    state: dict[str, int] = {}

    def visit(m, stack):
        state[m] = 1
        for n in sorted(graph.get(m, ())):
            if state.get(n) == 1:
                pytest.fail("import cycle: " + " -> ".join([*stack[stack.index(n) :], n]))
            if n not in state:
                visit(n, [*stack, n])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])


#: the longest a module of robotsp/ and a function outside a numba kernel may be, in lines
MAX_MODULE_LINES, MAX_FUNCTION_LINES = 600, 80


def _is_numba_kernel(node: ast.FunctionDef | ast.AsyncFunctionDef, names=("jit", "njit")) -> bool:
    """Decorated by numba's ``jit`` or ``njit`` (bare or called, by name or as ``numba.njit``, or the alias
    ``jit`` of robotsp/gtsp/search/tour.py): a kernel is one body for the compiler, left whole."""
    for d in node.decorator_list:
        f = d.func if isinstance(d, ast.Call) else d
        if (f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)) in names:
            return True
    return False


def _too_long(root: Path) -> list[str]:
    """Each module under ``root`` over MAX_MODULE_LINES lines and each function (methods and nested ones
    included, numba kernels aside) over MAX_FUNCTION_LINES, from its ``def`` line to its last line."""
    found = []
    for path in sorted(root.rglob("*.py")):
        text, name = path.read_text(), path.relative_to(root.parent)
        if (n := len(text.splitlines())) > MAX_MODULE_LINES:
            found.append(f"{name}: {n} lines")
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not _is_numba_kernel(node):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    found.append(f"{name}:{node.lineno} {node.name}: {n} lines")
    return found


def test_modules_and_functions_stay_short():
    """No module of robotsp/ is over 600 lines and no function outside a numba kernel over 80."""
    assert _too_long(PACKAGE) == []


def _literal_flags(path: Path, kernels: set[str]) -> list[str]:
    """Calls inside the numba kernels of ``path`` (calls from Python pass run-time values) to one of
    ``kernels`` with a constant True, False or integer argument."""
    found = []
    bodies = [n for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.FunctionDef)]
    calls = [c for f in bodies if _is_numba_kernel(f, ("jit", "njit", "inline")) for c in ast.walk(f)]
    for node in dict.fromkeys(calls):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) in kernels:
            for a in [*node.args, *(k.value for k in node.keywords)]:
                v = a.operand if isinstance(a, ast.UnaryOp) else a
                if isinstance(v, ast.Constant) and isinstance(v.value, (bool, int)):
                    found.append(f"{path.name}:{node.lineno} {node.func.id}({ast.unparse(a)})")
    return found


def test_kernels_call_kernels_with_no_literal_flag(tmp_path):
    """A numba kernel calling another (not inlined) with a constant (True, -1) makes numba compile the
    callee once per value (a literal type): the kernels pass np.bool_(True) instead. Every module of numba
    kernels is checked; planted calls are found."""
    import importlib

    import numba

    found, scanned = [], set()
    for path in sorted(PACKAGE.rglob("*.py")):
        if not re.search(r"^@(numba\.)?(n?jit|inline)\b", path.read_text(), re.M):  # no kernel here
            continue
        scanned.add(path.name)
        module = importlib.import_module(".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts))
        kernels = {  # an inlined kernel is compiled into its caller, literals and all
            k
            for k, v in vars(module).items()
            if isinstance(v, numba.core.registry.CPUDispatcher) and v.targetoptions.get("inline") != "always"
        }
        found += _literal_flags(path, kernels)
    assert found == [] and {"local_search.py", "moves.py", "tour.py", "neighbour_kernels.py"} <= scanned
    probe = tmp_path / "probe.py"
    probe.write_text(
        "@jit\ndef f(P):\n    g(P, 0.5, True)\n    g(P, x=-1)\n    g(P, np.bool_(True))\n\n"
        "def python(P):\n    g(P, True)\n"
    )
    assert _literal_flags(probe, {"g"}) == ["probe.py:3 g(True)", "probe.py:4 g(-1)"]


def _function(name: str, lines: int, indent: str = "") -> str:
    """Source of a function ``lines`` long, from its def line to its last."""
    return f"{indent}def {name}():\n" + "".join(f"{indent}    x{i} = {i}\n" for i in range(lines - 1))


def test_the_length_check_finds_what_is_too_long(tmp_path):
    """The check reports a module of 601 lines, a function and a method of 81, and passes over a function of
    80 and numba kernels of 81."""
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    over = MAX_FUNCTION_LINES + 1
    kernels = f"@numba.njit(cache=True)\n{_function('kernel', over)}\n@jit\n{_function('k', over)}"
    (pkg / "short.py").write_text(f"{kernels}\n{_function('fine', MAX_FUNCTION_LINES)}")
    (pkg / "long.py").write_text(f"{_function('f', over)}\nclass C:\n{_function('m', over, '    ')}")
    (pkg / "big.py").write_text("x = 1\n" * (MAX_MODULE_LINES + 1))
    assert _too_long(pkg) == [
        f"pkg/big.py: {MAX_MODULE_LINES + 1} lines",
        f"pkg/long.py:1 f: {over} lines",
        f"pkg/long.py:{over + 3} m: {over} lines",
    ]


@pytest.mark.parametrize("attr", list(REGISTRIES))
def test_registry_is_filled_by_its_modules_explicit_list(attr):
    """Each registry is built in its own module by ``Registry(kind, [ ... ])`` from a list literal whose
    entries are exactly the registry's members, in order; Registry has no way to add members later."""
    registry, module, _ = REGISTRIES[attr]
    tree = ast.parse((PACKAGE / module).read_text())
    (assign,) = [
        n
        for n in tree.body
        if isinstance(n, (ast.Assign, ast.AnnAssign))
        and attr in [t.id for t in (n.targets if isinstance(n, ast.Assign) else [n.target])]
    ]
    call = assign.value
    assert isinstance(call, ast.Call) and call.func.id == "Registry" and isinstance(call.args[1], ast.List)
    assert len(call.args[1].elts) == len(registry)
    assert not any(hasattr(Registry, m) for m in ("register", "add", "__setitem__"))


@pytest.mark.parametrize("attr", list(REGISTRIES))
def test_every_member_satisfies_its_contract(attr):
    """Every member carries the name it is registered under and the contract's method; every method
    option has a default (so a name alone runs it)."""
    registry, _, method = REGISTRIES[attr]
    for name in registry:
        member = registry.get(name)
        assert member.name == name
        if method:
            assert callable(getattr(member, method))
    for name in METHODS:
        import inspect

        sig = inspect.signature(METHODS.get(name).solve)
        assert all(
            sig.parameters[o].default is not inspect.Parameter.empty for o in option_names(METHODS.get(name))
        )


def test_import_has_no_side_effects():
    """``import robotsp`` loads no optional heavy library (viewer, planners, solvers load when used) and
    changes no other library's logging."""
    code = (
        "import logging, sys; before = {n: logging.getLogger(n).level for n in ('toppra',)}; import robotsp; "
        "heavy = [m for m in ('meshcat', 'ompl', 'pyvrp', 'pyscipopt', 'elkai', 'toppra', 'papermill') "
        "if m in sys.modules]; print(heavy, before == {n: logging.getLogger(n).level for n in before})"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.strip()
    assert out == "[] True"


def test_solve_refuses_an_option_the_method_does_not_take(panel):
    """An option a method does not take is refused by name instead of being ignored."""
    with pytest.raises(robotsp.InputError, match="gtsp_pyvrp does not take option.*tsp"):
        robotsp.solve(panel.first(3), method="gtsp_pyvrp", tsp="exact")


@pytest.mark.parametrize("attr", list(REGISTRIES))
def test_every_member_carries_its_display_name(attr):
    """Each registry member has a non-empty display name, and the plots show exactly that name."""
    from robotsp.plots import NAMES

    registry = REGISTRIES[attr][0]
    for m in registry.values():
        assert isinstance(m.display_name, str) and m.display_name
    if attr in ("METHODS", "METRICS"):
        assert all(NAMES[m.name] == m.display_name for m in registry.values())
    with pytest.raises(ValueError, match="display_name"):
        Registry("thing", [type("Bare", (), {"name": "bare"})()])


def test_cli_forwards_every_declared_method_option():
    """Every keyword-only option of every registered method has a solve flag, and a value given on the
    command line reaches the method unchanged; options the user did not give are not forwarded."""
    import inspect

    from robotsp.cli import _method_options, build_parser

    values = {bool: True, int: 7, float: 0.5, str: "low", type(None): "3"}
    for m in METHODS.values():
        for p in inspect.signature(m.solve).parameters.values():
            if p.kind is not inspect.Parameter.KEYWORD_ONLY:
                continue
            v = values[type(p.default)]
            flag = "--" + p.name.replace("_", "-")
            argv = ["solve", "--method", m.name] + ([flag] if v is True else [flag, str(v)])
            got = _method_options(build_parser().parse_args(argv), m)
            assert got[p.name] == (3 if isinstance(p.default, type(None)) else v), (m.name, p.name)
        plain = _method_options(build_parser().parse_args(["solve", "--method", m.name]), m)
        assert set(plain) <= {"seed"}
    exact = METHODS.get("exact")  # a flag the method does not take is handed on, for solve to refuse by name
    assert _method_options(
        build_parser().parse_args(["solve", "--method", "exact", "--rounds", "3"]), exact
    ) == {
        "seed": 0,
        "rounds": 3,
    }


def test_every_subcommand_takes_its_help_from_its_module_docstring():
    """``robotsp --help`` lists each module of SUBCOMMANDS by its name with its docstring's first line, and
    its own --help shows the rest as the description (the exit codes, for check)."""
    import argparse

    from robotsp.cli import SUBCOMMANDS, build_parser

    action = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    helps = {c.dest: c.help for c in action._choices_actions}
    assert list(helps) == ["solve", "tsp", "viz", "check", "pairs"]
    for module in SUBCOMMANDS:
        name = module.__name__.rpartition(".")[2]
        first, _, rest = module.__doc__.partition("\n\n")
        assert helps[name] == first and "\n" not in first and 20 < len(first) < 100, name
        assert action.choices[name].description == (rest.strip() or None), name
    assert "Exit 0 = pass, 1 = a violation, 2 = bad input." in action.choices["check"].format_help()


def _module_map(text: str) -> set[str]:
    """The paths of robotsp/ and tools/ named in the last column of CONTRIBUTING.md's "Where things live"."""
    section = text.split("## Where things live", 1)[1].split("\n## ", 1)[0]
    rows = [line.rsplit("|", 2)[-2] for line in section.splitlines() if line.startswith("| ")]
    return {m for row in rows for m in re.findall(r"`((?:robotsp|tools)/[^`]*)`", row)}


def test_the_module_map_names_every_module_and_only_modules_that_exist():
    """CONTRIBUTING.md's module map names every module and subpackage of robotsp/ (a subpackage as
    ``robotsp/name/``), and every path it names exists."""
    named = _module_map((ROOT / "CONTRIBUTING.md").read_text())
    modules = {f"robotsp/{p.name}" for p in PACKAGE.glob("*.py")}
    packages = {f"robotsp/{p.parent.name}/" for p in PACKAGE.glob("*/__init__.py")}
    assert sorted((modules | packages) - named) == []
    assert sorted(m for m in named if not (ROOT / m).exists()) == []


def test_import_loads_only_what_is_used():
    """``import robotsp`` imports none of its modules beyond the version; a public name imports its own
    module on first use, and every name in ``__all__`` resolves. The modules a notebook starts with load
    neither numba (RoboTSP+'s and Step 1's kernels load when they run) nor the paper's OpenRAVE files (the
    registry builds the Makita drill when an arm first needs it)."""
    code = (
        "import sys, robotsp; early = sorted(m for m in sys.modules if m.startswith('robotsp.')); "
        "robotsp.Tasks; print(early, 'robotsp.tasks' in sys.modules, 'numba' in sys.modules, "
        "all(getattr(robotsp, n) is not None for n in robotsp.__all__)); "
        "from robotsp import experiments, plots, provenance, results, methods, paper_cell; "
        "print('numba' in sys.modules, paper_cell.makita_drill.cache_info().currsize); "
        "from robotsp.robot_registry import ROBOTS; tool = ROBOTS.get('denso_vs060_openrave').default_tool; "
        "print(tool.name, len(tool.shapes) > 0, paper_cell.makita_drill.cache_info().currsize)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split("\n")[:3] == ["['robotsp._version'] True False True", "False 0", "makita_drill True 1"]


def _flange_in_base(robot, q):
    import pinocchio as pin

    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, np.asarray(q, float))
    base = data.oMf[robot.base_frame].homogeneous
    return np.linalg.inv(base) @ data.oMf[robot.model.getFrameId(robot.flange_name)].homogeneous


@pytest.mark.parametrize("name", ROBOTS.names())
def test_every_registered_robot_loads_and_its_ik_is_confirmed_by_fk(name):
    """Each ROBOTS entry loads; for random configurations within its limits (a 7-DoF arm's locked joint on
    its grid), the analytic IK of the flange pose finds solutions, and each solution's forward kinematics
    (Pinocchio) reproduces that pose to 1e-6."""
    from robotsp.robot import load_robot

    robot = load_robot(name)
    ik = robot.ik(np.pi / 4)
    rng = np.random.default_rng(0)
    Q = rng.uniform(robot.lower, robot.upper, (20, robot.dof))
    k = robot.description.locked_joint
    if k is not None:
        Q[:, k] = rng.choice(np.asarray(ik.locked_values), len(Q))
    for q in Q:
        T = _flange_in_base(robot, q)
        sols = ik.solve(T)[0]
        sols = sols[np.isfinite(sols).all(axis=1)]
        assert len(sols) >= 1
        for s in sols:
            assert np.abs(_flange_in_base(robot, s) - T).max() < 1e-6
