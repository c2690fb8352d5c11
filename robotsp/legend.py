"""The title and the legend of the static page: what each colour of the scene is, and what the animation
plays (the planned trajectories and their length, or a stand-in motion)."""

from __future__ import annotations

import html as _html

import matplotlib
import numpy as np

_TITLE = "<title>MeshCat</title>"
_STYLE = (
    "position:absolute;top:10px;left:10px;z-index:10;background:rgba(255,255,255,0.88);padding:8px 12px;"
    "font:13px/1.45 sans-serif;color:#222;border:1px solid #ccc;border-radius:4px;pointer-events:none"
)


def _swatch(color: str, line: bool = False) -> str:
    shape = "height:3px;margin-bottom:4px" if line else "height:11px"
    style = f"display:inline-block;width:18px;{shape};background:{color};margin-right:6px"
    return f'<span style="{style}"></span>'


def _css(c: int) -> str:
    return f"#{c:06x}"


def _gradient(cmap: str = "viridis") -> str:
    stops = ", ".join(matplotlib.colors.to_hex(matplotlib.colormaps[cmap](s)) for s in np.linspace(0, 1, 5))
    return f"linear-gradient(to right, {stops})"


def legend_html(title: str, colors: dict, *, duration: float, planned: bool) -> str:
    """The legend box: the title, then one row per colour (``colors``: robot, tool, tour, trace, panel,
    obstacle as 0xRRGGBB), then what the animation shows."""
    motion = (
        f"animation: the planned trajectories, {duration:.2f} s (the execution time), real time"
        if planned
        else f"animation: a stand-in motion ({duration:.1f} s), no trajectories planned"
    )
    rows = [
        (_swatch(_css(colors["robot"])), "robot"),
        (_swatch(_css(colors["tool"])), "tool"),
        (_swatch(_gradient()), "targets, by visit order: first → last (grey: not visited)"),
        (_swatch(_css(colors["tour"]), line=True), "task-space tour (Step 1)"),
        (_swatch(_css(colors["trace"]), line=True), "tool tip's path"),
        (_swatch(_css(colors["panel"])), "panel"),
        (_swatch(_css(colors["obstacle"])), "other obstacles"),
    ]
    body = "".join(f"<div>{sw}{_html.escape(text)}</div>" for sw, text in rows)
    return (
        f'<div id="robotsp-legend" style="{_STYLE}"><div style="font-weight:bold;margin-bottom:4px">'
        f'{_html.escape(title)}</div>{body}<div style="margin-top:4px;color:#555">{_html.escape(motion)}'
        "</div></div>"
    )


def decorate(page: str, title: str, colors: dict, *, duration: float, planned: bool) -> str:
    """Meshcat's static page with ``title`` as its title and the legend drawn over the scene."""
    page = page.replace(_TITLE, f"<title>{_html.escape(title)}</title>", 1)
    box = legend_html(title, colors, duration=duration, planned=planned)
    return page.replace('<div id="meshcat-pane">', box + '<div id="meshcat-pane">', 1)
