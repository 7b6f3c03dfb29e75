"""Recordings open on something worth seeing: ``spp-bench run --record-rerun`` writes an SPP
state run and a Sawyer-Peg rgb run, rerun's own web viewer (``rerun --serve-web`` from the
rerun-sdk wheel, the crate's version) shows each in Debian's headless Chromium without a click,
and the screenshots' pixels say that the 3-D view draws the scene and that at least one
time-series view draws a curve. The layout the recording declares is unit-tested in Rust
(``benchmark/src/record/rerun/layout.rs``); this checks what the viewer makes of it.

Needs Chromium, Node.js with playwright-core (``scripts/site-check``; installed here with
``npm ci`` when missing, as the site check does), the rerun-sdk wheel in this interpreter's
environment (scripts/python-venv installs it) and an ``spp-bench`` built with the ``rerun``
feature (scripts/test-all builds it); without one of them the test is skipped, saying which.
``SPP_RERUN_SHOTS=DIR`` keeps the screenshot that passed."""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
SITE_CHECK = REPO / "scripts" / "site-check"
PIL = pytest.importorskip("PIL.Image", reason="the pixel checks read PNGs with Pillow")

# Where the default layout puts its views, as fractions of the window (1600 x 1000, side
# panels collapsed): the scene is the first view of the episode row (the top 3/5, twice the
# width of every other view of the row), the four curve views share the bottom row.
SCENE_BOX = (0.01, 0.30, 0.08, 0.55)
CURVE_ROW = (0.64, 0.93)
CURVE_VIEWS = 4


def scene_structure(img: np.ndarray, box: tuple[float, float, float, float]) -> float:
    """Fraction of pixels in ``box`` (x0, x1, y0, y1 as fractions) whose brightness differs
    by more than 40 from the pixel 4 to its right: about 0 for an empty 3-D view (a smooth
    background and faint grid lines), a few percent once the edges of a scene are drawn."""
    grey = img.mean(axis=2)
    h, w = grey.shape
    x0, x1, y0, y1 = box
    r = grey[int(y0 * h) : int(y1 * h), int(x0 * w) : int(x1 * w)]
    return float(np.mean(np.abs(r[:, 4:] - r[:, :-4]) > 40))


def curve_coverage(img: np.ndarray, box: tuple[float, float, float, float]) -> float:
    """Fraction of the columns of ``box`` that hold a coloured pixel (channels apart by more
    than 40): a plotted curve crosses most columns of its view, an empty view (grey grid,
    text) none, its legend's dots a few."""
    h, w, _ = img.shape
    x0, x1, y0, y1 = box
    r = img[int(y0 * h) : int(y1 * h), int(x0 * w) : int(x1 * w)].astype(int)
    coloured = (r.max(axis=2) - r.min(axis=2)) > 40
    return float(np.mean(coloured.any(axis=0)))


def curve_boxes() -> list[tuple[float, float, float, float]]:
    """The inner part of each curve view of the bottom row (axis labels and legend left out)."""
    width = 1.0 / CURVE_VIEWS
    y0, y1 = CURVE_ROW
    return [(k * width + 0.03, (k + 1) * width - 0.01, y0, y1) for k in range(CURVE_VIEWS)]


def shows_scene_and_curves(img: np.ndarray) -> tuple[bool, str]:
    """Whether a screenshot shows a drawn scene and at least one drawn curve, and the numbers."""
    scene = scene_structure(img, SCENE_BOX)
    curves = [curve_coverage(img, b) for b in curve_boxes()]
    ok = scene > 0.01 and max(curves) > 0.5
    return ok, f"scene edges {scene:.3f}, curve coverage {', '.join(f'{c:.2f}' for c in curves)}"


def test_the_pixel_checks_tell_an_empty_view_from_a_drawn_one() -> None:
    rng = np.random.default_rng(0)
    # An empty viewer: a smooth background gradient, faint grid lines, grey text.
    empty = np.zeros((1000, 1600, 3), dtype=np.uint8)
    empty[...] = np.linspace(200, 230, 1600, dtype=np.uint8)[None, :, None]
    empty[::50, :, :] -= 15
    empty[:, ::80, :] -= 15
    assert not shows_scene_and_curves(empty)[0]
    drawn = empty.copy()
    # A scene: dark outlines of boxes in the scene view.
    for x in range(60, 400, 40):
        drawn[150:500, x : x + 3, :] = 40
    assert not shows_scene_and_curves(drawn)[0], "a scene without any curve is not enough"
    # A curve across the second curve view, with noise that must not matter.
    row = int(0.8 * 1000)
    drawn[row : row + 2, 420:790, :] = (60, 160, 90)
    drawn += rng.integers(0, 3, drawn.shape, dtype=np.uint8)
    ok, numbers = shows_scene_and_curves(drawn)
    assert ok, numbers


def _tool(path: Path | str | None, what: str) -> str:
    if path is None or not Path(path).exists():
        pytest.skip(f"no {what}")
    return str(path)


@pytest.fixture(scope="module")
def browser_tools() -> tuple[str, str]:
    """(node, the viewer check script), installing playwright-core when missing."""
    chromium = os.environ.get("CHROMIUM", "/usr/bin/chromium")
    _tool(chromium, f"Chromium at {chromium} (apt-get install chromium, or set CHROMIUM)")
    node = _tool(shutil.which("node"), "node (apt-get install nodejs npm)")
    if not (SITE_CHECK / "node_modules" / "playwright-core").is_dir():
        npm = _tool(shutil.which("npm"), "npm (apt-get install npm)")
        subprocess.run(
            [npm, "ci", "--prefix", str(SITE_CHECK), "--no-audit", "--no-fund"], check=True
        )
    return node, str(SITE_CHECK / "rerun-view.mjs")


@pytest.fixture(scope="module")
def rerun_cli() -> str:
    """The rerun CLI of the rerun-sdk wheel installed beside this interpreter."""
    return _tool(
        Path(sys.executable).parent / "rerun",
        "rerun CLI beside this Python (pip install rerun-sdk==0.36.3; scripts/python-venv does)",
    )


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _record(spp_bench_bin: Path, out: Path, args: list[str]) -> Path:
    rrd = out / "recording.rrd"
    done = subprocess.run(
        [str(spp_bench_bin), "run", *args, "--episodes", "2", "--envs", "4"]
        + ["--record-episodes", "1", "--record-rerun", str(rrd), "--quiet", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    if "built without the rerun SDK" in done.stderr:
        pytest.skip("this spp-bench was built without the `rerun` feature")
    assert done.returncode == 0, done.stderr
    return rrd


def _serve(rerun: str, rrd: Path, log: Path) -> tuple[subprocess.Popen[bytes], str]:
    web, grpc = _free_port(), _free_port()
    proc = subprocess.Popen(
        [rerun, "--serve-web", "--web-viewer-port", str(web), "--port", str(grpc), str(rrd)],
        stdout=log.open("wb"),
        stderr=subprocess.STDOUT,
        env={**os.environ, "RERUN_ANALYTICS": "0"},
        # The `rerun` script starts the viewer binary as its child: a session of their own,
        # so that both are stopped together.
        start_new_session=True,
    )
    deadline = time.monotonic() + 60
    while True:
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{web}/", timeout=2).close()
            break
        except OSError:
            if proc.poll() is not None or time.monotonic() > deadline:
                _stop(proc)
                pytest.fail(f"rerun --serve-web did not start: {log.read_text()}")
            time.sleep(0.5)
    return proc, f"http://127.0.0.1:{web}/?url=rerun%2Bhttp://127.0.0.1:{grpc}/proxy"


def _stop(proc: subprocess.Popen[bytes] | subprocess.Popen[str]) -> None:
    """Stops a process started in a session of its own, and every child it started."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()


def _screenshots(node: str, script: str, url: str, prefix: Path) -> Iterator[Path]:
    proc = subprocess.Popen(
        [node, script, url, str(prefix), "150"],
        stdout=subprocess.PIPE,
        text=True,
        start_new_session=True,  # node and the Chromium it starts are stopped together
    )
    assert proc.stdout is not None
    try:
        for line in proc.stdout:
            yield Path(line.strip())
    finally:
        _stop(proc)


def _check_view(
    spp_bench_bin: Path, tools: tuple[str, str], rerun: str, tmp: Path, args: list[str]
) -> None:
    rrd = _record(spp_bench_bin, tmp, args)
    server, url = _serve(rerun, rrd, tmp / "serve.log")
    seen = []
    try:
        for shot in _screenshots(*tools, url, tmp / "view"):
            ok, numbers = shows_scene_and_curves(np.asarray(PIL.open(shot).convert("RGB")))
            seen.append(f"{shot.name}: {numbers}")
            if ok:
                keep = os.environ.get("SPP_RERUN_SHOTS")
                if keep:
                    Path(keep).mkdir(parents=True, exist_ok=True)
                    shutil.copy(shot, Path(keep) / f"{args[1]}-{args[-1]}.png")
                return
    finally:
        _stop(server)
    pytest.fail("the viewer never showed a scene and a curve:\n" + "\n".join(seen))


RECORDINGS = {
    "spp-state": ["--task", "spp", "--split", "train", "--regime", "ours-std"]
    + ["--train-steps", "2000", "--eval-every", "1000", "--obs-mode", "state"],
    "sawyer-peg-rgb": ["--task", "sawyer-peg", "--split", "in-domain", "--regime", "ours-std"]
    + ["--train-steps", "1000", "--eval-every", "500", "--obs-mode", "rgb"],
}


@pytest.mark.xdist_group("rerun-view")
@pytest.mark.parametrize("name", sorted(RECORDINGS))
def test_a_recording_opens_on_its_scene_and_curves(
    name: str,
    spp_bench_bin: Path,
    browser_tools: tuple[str, str],
    rerun_cli: str,
    tmp_path: Path,
) -> None:
    _check_view(spp_bench_bin, browser_tools, rerun_cli, tmp_path, RECORDINGS[name])
