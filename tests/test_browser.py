"""flight.html in a real browser: Debian's chromium, headless, driven by playwright.

The page is opened from disk. The tests check that it fetches nothing but itself, that
the canvas is drawn, and that moving the real slider (typing a time into it, clicking it,
pressing arrow keys) shows the result.csv row at the displayed time.

Needs /usr/bin/chromium (``make browser`` installs Debian's package; playwright's own
browser download is not used) and playwright for Python (the test extra). Without
them these tests FAIL, on purpose: CI must run them.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np
import pytest

from rotorlab.output.animate import write_flight_html
from rotorlab.output.io import read_result_csv, write_result_csv, write_vehicle_json
from rotorlab.output.result import Result
from rotorlab.vehicle.build import load_vehicle

CHROMIUM = "/usr/bin/chromium"
ARGS = [
    "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
    "--no-first-run", "--disable-sync",
]  # fmt: skip
POSITION_DECIMALS = 3  # as the page shows x, y, z


def _result(n: int, dt: float, phase: float) -> Result:
    t = np.arange(n) * dt
    s = np.zeros((n, 12))
    s[:, 0] = 3.0 * np.cos(0.6 * t + phase) - 3.0
    s[:, 1] = 2.0 * np.sin(0.6 * t + phase)
    s[:, 2] = 0.4 * t + phase
    s[:, 3] = 0.2 * np.sin(1.3 * t)
    s[:, 4] = -0.15 * np.sin(0.9 * t)
    s[:, 5] = 0.3 * t
    w = 400.0 + 20.0 * np.sin(np.outer(t, [1.0, 1.3, 1.7, 2.1]) + phase)
    z4 = np.zeros((n, 4))
    return Result(
        scenario=None, t=t, state=s, rotor_speed=w, rotor_cmd=w, throttle=None, request=z4,
        inner_ref=np.full((n, 4), np.nan), wrench=z4, saturated=z4.astype(bool), commands={},
    )  # fmt: skip


@pytest.fixture(scope="module")
def pages(tmp_path_factory) -> dict[str, Path]:
    """A single run of 10 s at 1 kHz (so the page keeps every 5th row) and a
    compare-models style directory of two flights."""
    base = tmp_path_factory.mktemp("browser")
    single = base / "single"
    single.mkdir()
    write_result_csv(_result(10001, 1e-3, 0.0), single / "result.csv")
    write_vehicle_json(load_vehicle("quadsim-plus"), single / "vehicle.json")
    cmp = base / "cmp"
    cmp.mkdir()
    write_result_csv(_result(10001, 1e-3, 0.0), cmp / "result_body.csv")
    write_result_csv(_result(10001, 1e-3, 0.5), cmp / "result_simplified.csv")
    write_vehicle_json(load_vehicle("quadsim-x"), cmp / "vehicle.json")
    return {"single": write_flight_html(single), "cmp": write_flight_html(cmp)}


@pytest.fixture(scope="module")
def browser():
    if not os.access(CHROMIUM, os.X_OK):
        pytest.fail(
            f"{CHROMIUM} not found: the browser test needs Debian's chromium; run 'make browser' "
            "(apt-get install chromium) and try again",
            pytrace=False,
        )
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.fail(
            "playwright for Python is not installed: pip install -e '.[test]' (or 'make test')",
            pytrace=False,
        )
    with tempfile.TemporaryDirectory(prefix="rotorlab-chromium-") as profile, sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            profile, executable_path=CHROMIUM, headless=True, args=ARGS,
            viewport={"width": 1280, "height": 800}, service_workers="block",
        )  # fmt: skip
        yield ctx
        ctx.close()


class Opened:
    """A page opened from disk, with every request and error it made."""

    def __init__(self, ctx, html: Path):
        self.url = html.resolve().as_uri()
        self.requests: list[str] = []
        self.errors: list[str] = []
        self.page = ctx.new_page()
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        # anything that is not the file itself is refused (and still recorded above)
        self.page.route(
            "**/*", lambda route: route.continue_() if route.request.url == self.url else route.abort()
        )
        self.page.goto(self.url)
        self.page.wait_for_selector("body[data-ready='1']", timeout=10_000)

    def readout(self, name: str) -> tuple[float, str]:
        el = self.page.locator(f"#readout-{name}")
        return float(el.get_attribute("data-value")), el.inner_text()

    def close(self) -> None:
        self.page.close()


@pytest.fixture(scope="module")
def single(browser, pages):
    o = Opened(browser, pages["single"])
    yield o
    o.close()


def _row_at(cols: dict[str, np.ndarray], t: float) -> int:
    i = int(np.argmin(np.abs(cols["t"] - t)))
    assert abs(cols["t"][i] - t) < 1e-9, f"no result.csv row at t = {t}"
    return i


def _check_readouts(o: Opened, csv: Path) -> float:
    """The displayed position (text and exact value) is the result.csv row at the
    displayed time; returns that time."""
    cols = read_result_csv(csv)
    t, t_text = o.readout("t")
    assert float(t_text) == pytest.approx(t, abs=0.0005 + 1e-12)
    i = _row_at(cols, t)
    assert int(o.page.locator("#readout-row").get_attribute("data-value")) == i
    for name in ("x", "y", "z"):
        value, shown = o.readout(name)
        assert value == cols[name][i], (name, value, cols[name][i])
        assert abs(float(shown) - cols[name][i]) <= 0.5 * 10**-POSITION_DECIMALS + 1e-12, (name, shown)
    for name in ("phi", "theta", "psi"):
        _, shown = o.readout(name)
        assert float(shown) == pytest.approx(np.degrees(cols[name][i]), abs=0.005 + 1e-9), name
    for j in range(1, 5):
        value, _ = o.readout(f"rpm{j}")
        assert value == cols[f"rpm{j}"][i]
    return t


def test_fetches_nothing_but_itself(single) -> None:
    assert single.requests, "no request seen at all"
    bad = [u for u in single.requests if not (u == single.url or u.startswith("data:"))]
    assert not bad, f"the page fetched {bad}"
    assert all(u.split(":", 1)[0] in ("file", "data") for u in single.requests)
    assert not single.errors, single.errors


def test_canvas_is_drawn(single) -> None:
    from io import BytesIO

    from PIL import Image

    png = single.page.locator("#view").screenshot()
    rgb = np.asarray(Image.open(BytesIO(png)).convert("RGB"), dtype=np.int32)
    assert rgb.shape[0] > 200 and rgb.shape[1] > 300, rgb.shape
    assert rgb.std() > 8, "the canvas looks blank"
    colours = np.unique((rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2])
    assert len(colours) > 200, f"only {len(colours)} colours on the canvas"
    # the rotor colours (spin direction) and the thrust colour are on it
    for hex_ in ("#12a4a0", "#f28e2b", "#b5179e"):
        c = np.array([int(hex_[k : k + 2], 16) for k in (1, 3, 5)])
        assert np.any(np.all(np.abs(rgb - c) <= 40, axis=-1)), f"no {hex_} on the canvas"
    # the canvas's own pixels agree
    url = single.page.evaluate("document.getElementById('view').toDataURL('image/png')")
    assert url.startswith("data:image/png;base64,") and len(url) > 20_000


def test_slider_fill_shows_result_row(single, pages) -> None:
    csv = pages["single"].parent / "result.csv"
    slider = single.page.locator("#time-slider")
    for target in ("4.2", "0", "7.635", "10"):
        slider.fill(target)
        t = _check_readouts(single, csv)
        assert t == pytest.approx(float(target), abs=1e-9)
        assert float(slider.input_value()) == pytest.approx(float(target), abs=1e-9)


def test_slider_click_and_keys_show_result_rows(single, pages) -> None:
    csv = pages["single"].parent / "result.csv"
    slider = single.page.locator("#time-slider")
    box = slider.bounding_box()
    single.page.mouse.click(box["x"] + 0.3 * box["width"], box["y"] + box["height"] / 2)
    t_click = _check_readouts(single, csv)
    assert 1.0 < t_click < 5.0, t_click  # about 30 % along a 10 s flight
    slider.focus()
    single.page.keyboard.press("ArrowRight")
    t_next = _check_readouts(single, csv)
    assert t_next == pytest.approx(t_click + 0.005, abs=1e-9)  # one stored frame: every 5th row


def test_controls(single, pages) -> None:
    pg = single.page
    csv = pages["single"].parent / "result.csv"
    pg.fill("#goto-time", "2.5")
    pg.click("#goto")
    assert _check_readouts(single, csv) == pytest.approx(2.5)
    pg.fill("#frame-skip", "10")
    pg.locator("#frame-skip").dispatch_event("change")
    pg.click("#step-fwd")
    assert _check_readouts(single, csv) == pytest.approx(2.55)
    for view in ("top", "front", "side", "iso"):
        pg.click(f"#view-{view}")
        assert "active" in (pg.locator(f"#view-{view}").get_attribute("class") or "")
    pg.select_option("#speed", "8")
    pg.click("#play")
    pg.wait_for_function("window.rotorlab.time() > 3.0", timeout=5000)
    pg.click("#play")  # pause
    t = _check_readouts(single, csv)
    assert t > 2.55
    row = pg.evaluate("window.rotorlab.seek(1.234)")
    assert row["t"] == pytest.approx(1.235) or row["t"] == pytest.approx(1.23)
    assert not single.errors, single.errors


def test_overlay_legend_and_flight_switch(browser, pages) -> None:
    o = Opened(browser, pages["cmp"])
    try:
        legend = o.page.locator("#legend li")
        assert legend.count() == 2
        assert "body" in legend.nth(0).inner_text() and "simplified" in legend.nth(1).inner_text()
        o.page.locator("#time-slider").fill("6")
        _check_readouts(o, pages["cmp"].parent / "result_body.csv")
        o.page.select_option("#flight-select", "1")
        _check_readouts(o, pages["cmp"].parent / "result_simplified.csv")
        data = json.loads(o.page.locator("#flight-data").text_content())
        assert [f["label"] for f in data["flights"]] == ["body", "simplified"]
        assert not o.errors, o.errors
        assert all(u == o.url or u.startswith("data:") for u in o.requests), o.requests
    finally:
        o.close()
