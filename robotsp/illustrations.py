"""The paper's illustrations from real data: the task-space tour (Fig. 2), the layered configuration graph
with Step 2's path (Fig. 7), and a still of a cell (robot, tool, obstacles) drawn from its collision
geometry."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .errors import InputError
from .plots import _need


# ----------------------------------------------------------------------------------- Fig. 2 and Fig. 7
def tour_table(problem, solution) -> pd.DataFrame:
    """The task-space tour of a solution as a table: visit 0 and n+1 are home's tool position (target −1),
    visits 1..n the targets' tool positions in visiting order."""
    pos = {int(t): p for t, p in zip(problem.tasks.indices, problem.tasks.tool_positions)}
    home = problem.home_tool_position
    pts = [home] + [pos[int(t)] for t in solution.order] + [home]
    targets = [-1] + [int(t) for t in solution.order] + [-1]
    P = np.asarray(pts)
    return pd.DataFrame(
        {"visit": np.arange(len(P)), "target": targets, "x": P[:, 0], "y": P[:, 1], "z": P[:, 2]}
    )


def task_space_tour(tour: pd.DataFrame, holes: np.ndarray | None = None, *, cmap: str = "viridis") -> Figure:
    """Fig. 2: the panel's holes in the y–z plane and the task-space tour from and back to home's tool
    position, each leg coloured by visit order. ``holes`` (m×3) also draws holes not in the tour."""
    _need(tour, ("visit", "target", "y", "z"), "task_space_tour")
    t = tour.sort_values("visit")
    yz = t[["y", "z"]].to_numpy(float)
    if len(yz) < 2:
        raise InputError("task_space_tour: the tour needs at least two points")
    fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
    if holes is not None:
        H = np.asarray(holes, float)
        ax.scatter(H[:, 1], H[:, 2], s=14, facecolors="none", edgecolors="0.6", lw=0.7, label="holes")
    segs = np.stack([yz[:-1], yz[1:]], axis=1)
    lc = LineCollection(segs, cmap=cmap, lw=1.6, label="tour")
    lc.set_array(np.arange(len(segs), dtype=float))
    ax.add_collection(lc)
    is_target = t["target"].to_numpy() >= 0
    ax.scatter(
        yz[is_target, 0],
        yz[is_target, 1],
        c=np.flatnonzero(is_target),
        cmap=cmap,
        s=14,
        zorder=3,
        vmin=0,
        vmax=len(segs),
    )
    home = yz[~is_target]
    if len(home):
        ax.scatter(
            home[:1, 0],
            home[:1, 1],
            marker="*",
            s=180,
            c="tab:red",
            edgecolors="k",
            zorder=4,
            label="home (tool position)",
        )
    cb = fig.colorbar(lc, ax=ax, pad=0.01)
    cb.set_label("visit order")
    colours = plt.get_cmap(cmap)  # the tour's legend entry shows its colour scale: first, middle, last leg
    ax.add_artist(ax.legend(handles=[Line2D([], [], color=colours(f), lw=2) for f in (0.0, 0.5, 1.0)],
                            labels=["tour: first legs", "… (colour = visit order)", "last legs"],
                            fontsize=7, loc="lower left"))  # fmt: skip
    ax.set_xlabel("y [m]")
    ax.set_ylabel("z [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"RoboTSP task-space tour ({int(is_target.sum())} holes)")
    ax.grid(True, alpha=0.3)
    marks = [a for a in ax.collections if a.get_label() in ("holes", "home (tool position)")]
    ax.legend(handles=marks, fontsize=8, loc="best")  # the tour's colours are in the legend above
    return fig


def graph_table(problem, solution, rows: Sequence[int] | None = None) -> pd.DataFrame:
    """The layered configuration graph of the solution's targets in visiting order: one row per node
    (layer, target, node, free-DoF angle, IK branch, joint values q1..), ``chosen`` marks Step 2's pick."""
    L = problem.layers
    pos = {int(t): r for r, t in enumerate(L.targets)}
    order = [pos[int(t)] for t in solution.order] if rows is None else list(rows)
    frames = []
    for k, r in enumerate(order):
        lo, hi = L.offsets[r], L.offsets[r + 1]
        Q = L.configs[lo:hi]
        chosen = np.all(np.isclose(Q, solution.configurations[k]), axis=1)
        d = {
            "layer": k,
            "target": int(L.targets[r]),
            "node": np.arange(hi - lo),
            "angle": L.angle[lo:hi],
            "branch": L.branch[lo:hi],
            "chosen": chosen,
        }
        d.update({f"q{j + 1}": Q[:, j] for j in range(Q.shape[1])})
        frames.append(pd.DataFrame(d))
    return pd.concat(frames, ignore_index=True)


def configuration_graph(graph: pd.DataFrame) -> Figure:
    """Fig. 7: the layered configuration graph home → layer of each target → home, every edge between
    consecutive layers drawn faint and the Step 2 shortest path highlighted."""
    _need(graph, ("layer", "node", "chosen"), "configuration_graph")
    layers = sorted(graph["layer"].unique())
    if not layers:
        raise InputError("configuration_graph: the graph has no layer")
    cols = [np.array([[0.0]])]  # home
    chosen = [0]
    for k in layers:
        g = graph[graph["layer"] == k].sort_values("node")
        m = len(g)
        cols.append(np.arange(m, dtype=float)[:, None] - (m - 1) / 2)
        c = np.flatnonzero(g["chosen"].to_numpy(bool))
        if len(c) != 1:
            raise InputError(
                f"configuration_graph: layer {k} must have exactly one chosen node, has {len(c)}"
            )
        chosen.append(int(c[0]))
    cols.append(np.array([[0.0]]))
    chosen.append(0)
    fig, ax = plt.subplots(figsize=(1.6 * len(cols) + 1.5, 4.6), layout="constrained")
    faint = []
    for i in range(len(cols) - 1):
        ya, yb = cols[i][:, 0], cols[i + 1][:, 0]
        A = np.column_stack([np.full(len(ya), i), ya])
        B = np.column_stack([np.full(len(yb), i + 1), yb])
        faint.append(np.stack(np.broadcast_arrays(A[:, None], B[None, :]), axis=2).reshape(-1, 2, 2))
    ax.add_collection(LineCollection(np.concatenate(faint), colors="0.55", lw=0.4, alpha=0.35, label="edges"))
    path = np.array([[i, cols[i][chosen[i], 0]] for i in range(len(cols))])
    ax.plot(path[:, 0], path[:, 1], "-", color="tab:red", lw=2.4, zorder=3, label="Step 2 shortest path")
    for i, col in enumerate(cols):
        ax.scatter(np.full(len(col), i), col[:, 0], s=22, c="0.25", zorder=4)
    ax.scatter(path[:, 0], path[:, 1], s=60, c="tab:red", edgecolors="k", zorder=5)
    targets = [graph.loc[graph["layer"] == k, "target"].iloc[0] if "target" in graph else k for k in layers]
    ticks = (
        ["home"] + [f"hole {int(t)}\n({len(cols[j + 1])} conf.)" for j, t in enumerate(targets)] + ["home"]
    )
    ax.set_xticks(range(len(cols)), ticks)
    ax.set_xlim(-0.5, len(cols) - 0.5)
    ax.set_yticks([])
    ax.set_ylabel("configurations (free-DoF angle × IK branch)")
    ax.set_title("layered configuration graph and the Step 2 path")
    for s in ("top", "right", "left"):
        ax.spines[s].set_visible(False)
    handles = [  # drawn as the artists above are, so the legend matches their colours
        Line2D([], [], color="0.55", lw=1.0, alpha=0.6, label="edges (every pair of consecutive layers)"),
        Line2D([], [], ls="", marker="o", ms=5, color="0.25", label="configuration"),
        Line2D([], [], color="tab:red", lw=2.4, marker="o", ms=7, mec="k", label="Step 2 shortest path"),
    ]
    ax.legend(handles=handles, fontsize=8, loc="upper right")
    return fig


def cell_still(cell, q=None, *, elev: float = 20.0, azim: float = -135.0) -> Figure:
    """A still of a cell at configuration ``q`` (default: home) from its collision geometry: the robot's
    links, the tool and every obstacle, as Pinocchio and coal place them (meshes as their triangles,
    boxes and cylinders as theirs), drawn with matplotlib so it needs no browser."""
    import pinocchio as pin
    import trimesh
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    robot = cell.robot
    q = robot.home if q is None else np.asarray(q, float)
    model, cm = robot.model, robot.collision_model
    data, gdata = model.createData(), cm.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, cm, gdata)
    fig = plt.figure(figsize=(7.0, 6.0), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    groups = {"robot": ("0.55", []), "tool": ("tab:orange", []), "obstacle": ("tab:blue", [])}
    for k, g in enumerate(cm.geometryObjects):
        kind = (
            "tool"
            if g.name.startswith("tool:")
            else "obstacle"
            if g.name.startswith("obstacle:")
            else "robot"
        )
        mesh = _triangles(g.geometry, trimesh)
        if mesh is None:
            continue
        mesh.apply_transform(gdata.oMg[k].homogeneous)
        groups[kind][1].append(mesh.vertices[mesh.faces])
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for _kind, (colour, tris) in groups.items():
        if not tris:
            continue
        T = np.concatenate(tris)
        ax.add_collection3d(Poly3DCollection(T, facecolor=colour, edgecolor="none", alpha=0.55))
        P = T.reshape(-1, 3)
        if _kind == "obstacle":  # obstacles count within 1 m of the robot's base (a floor would not)
            P = P[np.linalg.norm(P - robot.base[:3, 3], axis=1) < 1.0]
        if len(P):
            lo, hi = np.minimum(lo, P.min(0)), np.maximum(hi, P.max(0))
    centre, half = (lo + hi) / 2, max((hi - lo).max() / 2, 0.3) * 1.05
    for a, c in zip(("x", "y", "z"), centre, strict=True):
        getattr(ax, f"set_{a}lim")(c - half, c + half)
        getattr(ax, f"set_{a}label")(f"{a} [m]")
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=elev, azim=azim)
    marks = [Line2D([], [], ls="", marker="s", ms=9, color=c, label=k) for k, (c, t) in groups.items() if t]
    ax.legend(handles=marks, fontsize=8, loc="upper left")
    ax.set_title(f"cell {cell.name}: robot at home, its tool and obstacles", fontsize=10)
    return fig


def _triangles(geometry, trimesh):
    """A trimesh of a coal collision geometry (box, cylinder, sphere, convex hull or triangle mesh)."""
    import coal

    if isinstance(geometry, coal.Box):
        return trimesh.creation.box(extents=2 * np.asarray(geometry.halfSide))
    if isinstance(geometry, coal.Cylinder):
        return trimesh.creation.cylinder(radius=geometry.radius, height=2 * geometry.halfLength, sections=24)
    if isinstance(geometry, coal.Sphere):
        return trimesh.creation.icosphere(radius=geometry.radius, subdivisions=2)
    if hasattr(geometry, "points") and hasattr(geometry, "num_points"):  # a convex hull
        P = np.array([geometry.points(i) for i in range(geometry.num_points)])
        return trimesh.convex.convex_hull(P) if len(P) >= 4 else None
    if hasattr(geometry, "vertices") and hasattr(geometry, "tri_indices"):  # a BVH triangle mesh
        V = np.array([geometry.vertices(i) for i in range(geometry.num_vertices)])
        F = np.array(
            [[t[0], t[1], t[2]] for t in (geometry.tri_indices(i) for i in range(geometry.num_tris))]
        )
        return trimesh.Trimesh(V, F, process=False)
    return None
