"""A still (PNG) of a static page: Playwright for Python driving the system Chromium (``executable_path``),
with software WebGL (SwiftShader) and no network; the still is taken once every scene command is drawn,
with the animation paused at a chosen point, so it does not depend on how fast the machine renders.

The package never installs a browser; ``make chromium`` (or ``apt-get install chromium``) does."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from .errors import InputError, RobotspError

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

# Software WebGL (SwiftShader through ANGLE); network off: the page must be self-contained.
CHROMIUM_FLAGS = (
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--ignore-gpu-blocklist",
    "--hide-scrollbars",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--mute-audio",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--proxy-server=127.0.0.1:9",
)

_HIDE_CONTROLS = "<style>.dg { display: none !important; }</style>"  # meshcat's "Open Controls" bar
_VIEWER = 'var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));'
# counts the scene commands the viewer has handled, so the still waits for all of them
_COUNTER = (
    "window.__robotsp_handled = 0; const __robotsp_handle = viewer.handle_command_bytearray.bind(viewer);"
    " viewer.handle_command_bytearray = b => { __robotsp_handle(b); window.__robotsp_handled++; };"
)
_COMMAND = 'fetch("data:application/octet-binary;base64,'
#: Chromium's own allowance (ms) to load and draw the page: a safety net against a hung browser
LOAD_TIMEOUT_MS = 600_000


def find_chromium() -> str | None:
    """Path of a Chromium/Chrome binary on PATH, or None."""
    return next((p for p in map(shutil.which, CHROMIUM_NAMES) if p), None)


def screenshot(
    html_path,
    png_path,
    *,
    width: int = 1280,
    height: int = 800,
    at: float = 0.5,
    controls: bool = False,
    chromium: str | None = None,
) -> Path:
    """A still of a static meshcat page, ``width`` × ``height`` pixels, with its animation paused at fraction
    ``at`` of its length (0 = start, 1 = end); meshcat's control bar hidden unless ``controls``."""
    exe = chromium or find_chromium()
    if exe is None:
        raise RobotspError(
            f"no Chromium found (looked for {', '.join(CHROMIUM_NAMES)} on PATH): install it, "
            f"e.g. `make chromium` or `apt-get install chromium`"
        )
    if not (width > 0 and height > 0 and 0 <= at <= 1):
        raise InputError(
            f"screenshot: width, height must be positive and at in [0, 1], got {width}, {height}, {at}"
        )
    html_path, png_path = Path(html_path).resolve(), Path(png_path).resolve()
    if not html_path.is_file():
        raise InputError(f"html_path {str(html_path)!r} does not exist")
    html = html_path.read_text(encoding="utf-8")
    if _VIEWER not in html:
        raise InputError(f"html_path {str(html_path)!r} is not a static meshcat page")
    html = html.replace(_VIEWER, _VIEWER + _COUNTER, 1) + ("" if controls else _HIDE_CONTROLS)
    png_path.parent.mkdir(parents=True, exist_ok=True)
    png_path.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory(prefix="robotsp-chromium-") as tmp:
        page_file = Path(tmp) / html_path.name
        page_file.write_text(html, encoding="utf-8")
        _render(exe, page_file, png_path, width, height, html.count(_COMMAND), at)
    return png_path


def _render(exe: str, page_file: Path, png_path: Path, width, height, commands: int, at: float) -> None:
    """Open the page in headless Chromium, wait until it has handled ``commands`` scene commands, pause the
    animation at fraction ``at`` and write the still."""
    from playwright.sync_api import Error, sync_playwright

    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=exe, args=list(CHROMIUM_FLAGS))
            try:
                page = browser.new_page(viewport={"width": width, "height": height})
                page.goto(page_file.as_uri(), timeout=LOAD_TIMEOUT_MS)
                page.wait_for_function(f"window.__robotsp_handled >= {commands}", timeout=LOAD_TIMEOUT_MS)
                page.evaluate(
                    "(at) => { const a = viewer.animator; if (a.actions.length) { a.pause(); "
                    "a.seek(at * a.duration); } }",
                    at,
                )
                page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
                page.screenshot(path=str(png_path))
            finally:
                browser.close()
    except Error as e:
        first = next((ln for ln in str(e).splitlines() if ln.strip()), "no message")
        raise RobotspError(f"{exe} wrote no screenshot of {page_file.name}: {first.strip()}") from None
    if not png_path.is_file():
        raise RobotspError(f"{exe} wrote no screenshot of {page_file.name}")
