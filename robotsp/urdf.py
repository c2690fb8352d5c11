"""URDF files loaded into Pinocchio with their ``package://`` URIs resolved, and the vendored files' record.

A URDF written for ROS names its meshes ``package://<package>/<path>``; a vendored copy keeps the file
unchanged and maps each package prefix to the folder that holds the files, rewriting the URIs in memory
at load time."""

from __future__ import annotations

import contextlib
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

from .errors import InputError, shown

#: the largest magnitude of a length (m), angle (rad) or limit a URDF may hold: larger ones are typing errors
MAX_MAGNITUDE = 1e6
_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
#: numeric attributes by element: how many numbers each holds
_NUMBERS = {
    "origin": {"xyz": 3, "rpy": 3}, "axis": {"xyz": 3}, "box": {"size": 3}, "sphere": {"radius": 1},
    "cylinder": {"radius": 1, "length": 1}, "mesh": {"scale": 3},
    "limit": {"lower": 1, "upper": 1, "effort": 1, "velocity": 1},
}  # fmt: skip


def resolve_packages(urdf, packages: dict, name: str) -> str:
    """The URDF's text with each mapped ``package://<prefix>/`` replaced by its folder."""
    path = Path(urdf)
    if not path.is_file():
        raise InputError(f"robot {name}: URDF file {path} does not exist")
    try:
        xml = path.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"robot {name}: cannot read URDF file {path}: {e}") from None
    for prefix, folder in packages.items():
        folder = Path(folder).resolve()
        if not folder.is_dir():
            raise InputError(f"robot {name}: folder {folder} for package://{prefix} does not exist")
        xml = xml.replace(f"package://{prefix.strip('/')}/", f"{folder}/")
    return xml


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
    ``package_dirs``; ``geometry=None`` skips the meshes."""
    path = Path(urdf)
    label = name or path.stem
    xml = resolve_packages(path, packages or {}, label)
    validate_urdf(xml, f"robot {label}: {path}")
    chatter: list[str] = []
    try:
        with captured_stderr() as chatter:
            model = pin.buildModelFromXML(xml)
            gmodel = (
                None
                if geometry is None
                else pin.buildGeomFromUrdfString(
                    model, xml, geometry, package_dirs=[str(d) for d in package_dirs]
                )
            )
    except (ValueError, RuntimeError) as e:
        raise InputError(f"robot {label}: cannot load {path}: {_reason(e, chatter)}") from None
    model.name = label
    return model, gmodel
