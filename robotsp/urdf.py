"""URDF files loaded into Pinocchio as they are published: ``package://`` URIs resolved, mesh paths relative
to the URDF's folder, ``.xacro`` files expanded.

A URDF written for ROS names its meshes ``package://<package>/<path>``; a vendored copy keeps the file
unchanged and maps each package prefix to the folder that holds the files, rewriting the URIs in memory
at load time. A package that is not mapped is looked for above the URDF: a folder named like the package,
or one whose ``package.xml`` names it (as a ROS workspace lays them out). A ``.xacro`` file is expanded
with the ``xacro`` package (its ``$(find pkg)`` by the same search) into a cached URDF whose mesh paths are
absolute, so every reader of the file sees the same robot."""

from __future__ import annotations

import contextlib
import hashlib
import math
import os
import re
import tempfile
import xml.etree.ElementTree as ET
from contextlib import contextmanager
from functools import cache
from pathlib import Path

import numpy as np
import pinocchio as pin

from .errors import InputError, shown
from .paths import cache_root, write_atomically

#: the largest magnitude of a length (m), angle (rad) or limit a URDF may hold: larger ones are typing errors
MAX_MAGNITUDE = 1e6
_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
#: numeric attributes by element: how many numbers each holds
_NUMBERS = {
    "origin": {"xyz": 3, "rpy": 3}, "axis": {"xyz": 3}, "box": {"size": 3}, "sphere": {"radius": 1},
    "cylinder": {"radius": 1, "length": 1}, "mesh": {"scale": 3},
    "limit": {"lower": 1, "upper": 1, "effort": 1, "velocity": 1},
}  # fmt: skip

_PACKAGE = re.compile(r"package://([^/\"'\s]+)/")
#: folders above the URDF searched for a package it names (a ROS workspace nests a few deep)
SEARCH_LEVELS = 6


def is_xacro(path) -> bool:
    return Path(path).name.endswith(".xacro")


def _package_name(folder: Path) -> str | None:
    """The name a ``package.xml`` in ``folder`` gives its package, if there is one."""
    manifest = folder / "package.xml"
    if not manifest.is_file():
        return None
    try:
        node = ET.parse(manifest).getroot().find("name")
    except (ET.ParseError, OSError):
        return None
    return None if node is None or not node.text else node.text.strip()


def find_package(package: str, start) -> Path | None:
    """The folder of ``package`` at or above ``start`` (up to SEARCH_LEVELS folders up): a folder named
    like it, or whose ``package.xml`` names it, there or one level down (a sibling package)."""
    here = Path(start).resolve()
    for folder in [here, *here.parents][: SEARCH_LEVELS + 1]:
        if folder.name == package or _package_name(folder) == package:
            return folder
        if (folder / package).is_dir():
            return folder / package
        try:
            children = sorted(p for p in folder.iterdir() if p.is_dir())
        except OSError:
            continue
        for child in children:
            if _package_name(child) == package:
                return child
    return None


def found_packages(xml: str, urdf, known=(), package_dirs=()) -> dict[str, Path]:
    """``package://`` names in ``xml`` that neither ``known`` prefixes nor ``package_dirs`` resolve, mapped
    to their folders above the URDF; InputError naming the first that is nowhere."""
    urdf = Path(urdf)
    known = {k.strip("/").split("/")[0] for k in known}
    found = {}
    for package in sorted(set(_PACKAGE.findall(xml)) - known):
        if any((Path(d) / package).is_dir() for d in package_dirs):
            continue
        folder = find_package(package, urdf.parent)
        if folder is None:
            raise InputError(
                f"URDF {urdf}: package://{package} is neither under a --package-dir nor a folder above the "
                f"URDF (named {package}, or with a package.xml naming it)"
            )
        found[package] = folder
    return found


def _read(path: Path, name: str) -> str:
    if not path.is_file():
        raise InputError(f"robot {name}: URDF file {path} does not exist")
    try:
        return path.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"robot {name}: cannot read URDF file {path}: {e}") from None


def _relative_meshes(xml: str, folder: Path) -> str:
    """``xml`` with each mesh filename that is a relative path made absolute against ``folder``."""

    def absolute(m: re.Match) -> str:
        uri = m.group(2)
        if "://" in uri or Path(uri).is_absolute():
            return m.group(0)
        return f"{m.group(1)}{(folder / uri).resolve()}{m.group(3)}"

    return re.sub(r"(<mesh\b[^>]*?\bfilename\s*=\s*[\"'])([^\"']+)([\"'])", absolute, xml)


def resolve_packages(urdf, packages: dict, name: str, package_dirs=()) -> str:
    """The URDF's text with each mapped ``package://<prefix>/`` replaced by its folder, the packages found
    above the URDF likewise, and relative mesh paths made absolute."""
    path = Path(urdf)
    xml = _read(path, name)
    found = found_packages(xml, path, packages, package_dirs)
    for prefix, folder in {**packages, **found}.items():
        folder = Path(folder).resolve()
        if not folder.is_dir():
            raise InputError(f"robot {name}: folder {folder} for package://{prefix} does not exist")
        xml = xml.replace(f"package://{prefix.strip('/')}/", f"{folder}/")
    return _relative_meshes(xml, path.parent.resolve())


def cache_dir() -> Path:
    """Where expanded ``.xacro`` files are kept: ``urdf/`` in robotsp's cache folder."""
    return cache_root() / "urdf"


@contextmanager
def _find_by_search(start: Path):
    """xacro's ``$(find pkg)`` answered by ``find_package`` above ``start`` (no ROS install needed)."""
    from xacro import substitution_args as sa

    def find(pkg):
        folder = find_package(pkg, start)
        if folder is None:
            raise InputError(f"xacro {start}: $(find {pkg}): no folder of that package above it")
        return str(folder)

    saved = sa._eval_find, sa._eval_dict["find"]
    sa._eval_find, sa._eval_dict["find"] = find, find
    try:
        yield
    finally:
        sa._eval_find, sa._eval_dict["find"] = saved


def expand_xacro(path, args: dict | None = None, package_dirs=()) -> Path:
    """The URDF a ``.xacro`` file expands to with ``args`` (name → value), written once into
    ``cache_dir()`` with its package URIs and relative mesh paths made absolute."""
    import xacro

    path = Path(path).resolve()
    args = {str(k): str(v) for k, v in (args or {}).items()}
    text = _read(path, path.stem)
    key = hashlib.sha256(repr((str(path), text, sorted(args.items()), list(package_dirs))).encode())
    out = cache_dir() / f"{path.name.split('.')[0]}-{key.hexdigest()[:16]}.urdf"
    if out.is_file():
        return out
    try:
        with _find_by_search(path.parent):
            doc = xacro.process_file(str(path), mappings=args)
    except InputError:
        raise
    except Exception as e:  # xacro raises its own errors, XML errors and NameErrors of its expressions
        first = str(e).splitlines()[0] if str(e) else ""
        raise InputError(f"xacro {path}: {type(e).__name__}: {first}") from None
    xml = doc.toprettyxml(indent="  ")
    found = found_packages(xml, path, (), package_dirs)
    for package, folder in found.items():
        xml = xml.replace(f"package://{package}/", f"{folder}/")
    xml = _relative_meshes(xml, path.parent)
    return write_atomically(out, xml.encode())


def _cached(path: Path, xml: str, tag: str) -> Path:
    """``xml`` written once into ``cache_dir()`` under a name keyed by its content."""
    out = (
        cache_dir() / f"{path.name.split('.')[0]}-{tag}-{hashlib.sha256(xml.encode()).hexdigest()[:16]}.urdf"
    )
    return out if out.is_file() else write_atomically(out, xml.encode())


def revolute_copy(path, package_dirs=()) -> Path:
    """``path`` itself, or, when it has continuous joints (two coordinates each in Pinocchio, which analytic
    IK cannot take), a cached copy where they are revolute within ±2π, meshes resolved to absolute paths."""
    path = Path(path)
    xml = _read(path, path.stem)
    if not re.search(r"type\s*=\s*[\"']continuous[\"']", xml):
        return path
    root = ET.fromstring(resolve_packages(path, {}, path.stem, package_dirs))
    for joint in root.findall("joint"):
        if joint.get("type") == "continuous":
            joint.set("type", "revolute")
            limit = joint.find("limit")
            limit = ET.SubElement(joint, "limit", effort="0", velocity="0") if limit is None else limit
            limit.set("lower", f"{-2 * math.pi:.9f}")
            limit.set("upper", f"{2 * math.pi:.9f}")
    return _cached(path, ET.tostring(root, encoding="unicode"), "revolute")


def _numbers_fault(root) -> str | None:
    """The first numeric attribute that is not the right count of finite numbers below MAX_MAGNITUDE."""
    for elem in root.iter():
        for attr, n in _NUMBERS.get(elem.tag, {}).items():
            text = elem.get(attr)
            if text is None:
                continue
            try:
                v = np.array(text.split(), dtype=float)
            except ValueError:
                v = np.zeros(0)
            if len(v) != n or not (np.abs(v) < MAX_MAGNITUDE).all():
                need = f"{n} finite number(s) below {MAX_MAGNITUDE:g}"
                return f"<{elem.tag} {attr}> must be {need}, got {shown(text)}"
    return None


def _tree_fault(root) -> str | None:
    """Why the links and joints do not form one kinematic tree, or None."""
    links = [link.get("name") for link in root.findall("link")]
    if not links or None in links or len(set(links)) != len(links):
        return "every <link> needs a name of its own"
    parent: dict = {}
    for j in root.findall("joint"):
        name, kind = shown(j.get("name")), j.get("type")
        if kind not in _JOINT_TYPES:
            return f"joint {name} has type {shown(kind)}; one of {', '.join(_JOINT_TYPES)}"
        p, c = j.find("parent"), j.find("child")
        p, c = (None if e is None else e.get("link") for e in (p, c))
        if p not in links or c not in links:
            return f"joint {name} joins {shown(p)} to {shown(c)}, not two links of the URDF"
        if kind in ("revolute", "prismatic") and j.find("limit") is None:
            return f"joint {name} is {kind} but gives no <limit>"
        if c in parent:
            return f"link {shown(c)} is the child of two joints: a kinematic loop"
        parent[c] = p
    roots = set(links) - set(parent)
    if len(roots) != 1:
        return (
            "every link has a parent: a kinematic loop" if not roots else f"{len(roots)} root links, not one"
        )
    for link in links:
        seen = set()
        while link in parent:
            if link in seen:
                return f"link {shown(link)} is its own ancestor: a kinematic loop"
            seen.add(link)
            link = parent[link]
    return None


def urdf_fault(xml: str) -> str | None:
    """Why a URDF's text is no model to load (not XML, not a <robot>, not one kinematic tree, a joint
    without limits, numbers that are not finite or absurdly large), or None: checked before Pinocchio
    parses it, which may crash on a loop."""
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as e:
        return f"not XML ({shown(str(e))})"
    if root.tag != "robot":
        return f"the root element is <{shown(root.tag)}>, not <robot>"
    return _numbers_fault(root) or _tree_fault(root)


def validate_urdf(xml: str, where: str) -> None:
    """InputError naming ``where`` and why, when ``urdf_fault`` finds the URDF's text invalid."""
    fault = urdf_fault(xml)
    if fault:
        raise InputError(f"{where} is not a valid URDF: {fault}")


@contextlib.contextmanager
def captured_stderr():
    """Run a C++ parser with its stderr (file descriptor 2) sent to a buffer: yields a list that holds
    the captured text afterwards, so that robotsp's own line comes alone and can say why."""
    out: list[str] = []
    with tempfile.TemporaryFile() as buf:
        saved = os.dup(2)
        os.dup2(buf.fileno(), 2)
        try:
            yield out
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            buf.seek(0)
            out.append(buf.read().decode("utf-8", "replace"))


def _reason(error: Exception, chatter: list[str]) -> str:
    """The parser's first own line of explanation, else its exception's first line."""
    lines = [ln.strip() for ln in "".join(chatter).splitlines() if ln.strip()]
    said = [ln.removeprefix("Error:").strip() for ln in lines if not ln.startswith("at line")]
    return shown(said[0] if said else (str(error).splitlines() or [type(error).__name__])[0])[1:-1]


@cache
def mesh_loader():
    """coal's mesh loader that keeps what it read (per file and scale) for the process: a robot loaded again
    (each cell, test, sweep case) does not parse its collision or visual meshes again (COLLADA is slow)."""
    import coal

    return coal.CachedMeshLoader()


def load_urdf(
    urdf,
    *,
    packages: dict | None = None,
    package_dirs=(),
    geometry: pin.GeometryType | None = pin.GeometryType.COLLISION,
    name: str | None = None,
):
    """Pinocchio (model, geometry model or None) of a URDF file. ``packages`` maps a ``package://`` prefix
    (a package name, optionally with a sub-folder) to a folder; other URIs resolve through
    ``package_dirs`` or the package folders above the URDF; ``geometry=None`` skips the meshes."""
    path = Path(urdf)
    label = name or path.stem
    xml = resolve_packages(path, packages or {}, label, package_dirs)
    validate_urdf(xml, f"robot {label}: {path}")
    chatter: list[str] = []
    try:
        with captured_stderr() as chatter:
            model = pin.buildModelFromXML(xml)
            gmodel = (
                None
                if geometry is None
                else pin.buildGeomFromUrdfString(
                    model,
                    xml,
                    geometry,
                    package_dirs=[str(d) for d in package_dirs],
                    mesh_loader=mesh_loader(),
                )
            )
    except (ValueError, RuntimeError) as e:
        raise InputError(f"robot {label}: cannot load {path}: {_reason(e, chatter)}") from None
    model.name = label
    return model, gmodel
