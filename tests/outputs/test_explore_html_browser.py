"""Issue 29: the HTML explorer in a real browser (headless Debian Chromium, driven by Selenium).

The page is opened from disk (file://) with every host name unresolvable; the controls are
moved through the page's own Bokeh models, and the readout is compared with ``ct.sigma`` at
15 digits (the reference, recomputed here).  Skipped, with the reason, where Selenium or
/usr/bin/chromium and /usr/bin/chromedriver are absent (``apt-get install chromium
chromium-driver``).  ``CASCADE_THEORY_SCREENSHOT=1`` also writes docs/figures/explore-html.png.
"""

import json
import os
import re
import shutil
import time
from pathlib import Path

import pytest

import cascade_theory as ct

pytest.importorskip("bokeh")
webdriver = pytest.importorskip("selenium.webdriver")

CHROMIUM, CHROMEDRIVER = Path("/usr/bin/chromium"), Path("/usr/bin/chromedriver")
ROOT = Path(__file__).resolve().parents[2]
POINTS = [  # (d, lam, r): nodes of neither grid, an end of each slider, d = 1
    ("3", 1.0, 0.9), ("2", 0.0, 0.0), ("4", 0.37, 0.555), ("2", 0.73, 0.987),
    ("1", 0.5, 0.3), ("3", 0.5, 0.999), ("4", 0.11, 0.123),
]  # fmt: skip
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    if not (CHROMIUM.exists() and CHROMEDRIVER.exists()):
        pytest.skip("no /usr/bin/chromium and /usr/bin/chromedriver (apt-get install chromium "
                    "chromium-driver)")  # fmt: skip
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for arg in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--window-size=1100,760",
        "--host-resolver-rules=MAP * ~NOTFOUND",
        "--disable-background-networking",
    ):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"performance": "ALL"})
    page = ct.explore_html(tmp_path_factory.mktemp("b") / "explore.html", [1, 2, 3, 4], r="0.9")
    driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
    try:
        driver.get(page.as_uri())
        ready = "Bokeh.documents[0].get_model_by_name('state').data.sigma.length > 0"
        wait_for(driver, "return Bokeh.documents.length > 0 && " + ready)
        yield driver, page
    finally:
        driver.quit()


def wait_for(driver, script, timeout=20.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            if driver.execute_script(script):
                return
        except Exception:  # the page is still loading Bokeh
            pass
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for: {script}")


def move(driver, d, lam, r):
    """Set the three controls through the page's Bokeh models; wait for the readout."""
    driver.execute_script(
        "const doc = Bokeh.documents[0];"
        "doc.get_model_by_name('d_select').value = arguments[0];"
        "doc.get_model_by_name('lam_slider').value = arguments[1];"
        "doc.get_model_by_name('r_slider').value = arguments[2];",
        d, lam, r,
    )  # fmt: skip
    done = f"s.r[0] === {r!r} && s.lam[0] === {lam!r} && s.d[0] === {float(d)!r}"
    wait_for(
        driver, f"const s = Bokeh.documents[0].get_model_by_name('state').data; return {done};"
    )
    return driver.execute_script(
        "const doc = Bokeh.documents[0], s = doc.get_model_by_name('state').data,"
        " b = doc.get_model_by_name('band').data;"
        "return {state: Object.fromEntries(Object.entries(s).map(([k, v]) => [k, v[0]])),"
        " lower: Array.from(b.lower), upper: Array.from(b.upper),"
        " readout: doc.get_model_by_name('readout').text};"
    )


def page_data(page):
    text = page.read_text(encoding="utf-8")
    block = re.search(r'id="cascade-theory-explore-data">(.*?)</script>', text, re.S).group(1)
    return json.loads(block)


def stated_error(page):
    return page_data(page)["max_interpolation_error"]


def python_value(page, d, lam, r):
    """The module's Python evaluation of the page's interpolation (the page's JS must agree)."""
    import numpy as np

    from cascade_theory.outputs.explore_html import ExploreNodes, interpolate_sigma

    data = page_data(page)
    nodes = ExploreNodes(data["ds"], data["lams"], data["rs"], np.array(data["sigma"]),
                         np.array(data["m2"]), data["kappa"])  # fmt: skip
    return interpolate_sigma(nodes, data["d_labels"].index(d), lam, r)


def test_the_readout_matches_the_toolkit_and_the_bounds_are_sec_v(browser):
    driver, page = browser
    err = stated_error(page)
    for d, lam, r in POINTS:
        got = move(driver, d, lam, r)
        want = float(ct.sigma(d, repr(lam), repr(r), digits=15))
        assert abs(got["state"]["sigma"] - want) <= err, (d, lam, r)
        assert got["state"]["sigma"] == pytest.approx(python_value(page, d, lam, r), abs=1e-12)
        shown = float(re.search(r"\) = ([0-9.]+)</b>", got["readout"]).group(1))
        assert abs(shown - want) <= err + 0.5e-5  # shown to 5 decimals
        lo, hi = float(d) + 1 + lam, float(d) + 2 + lam
        assert got["lower"] == pytest.approx([lo, lo], abs=1e-12)
        assert got["upper"] == pytest.approx([hi, hi], abs=1e-12)
        assert lo <= got["state"]["sigma"] <= hi
        assert got["state"]["min_m1"] >= -1e-12 and got["state"]["max_m2"] <= 1e-12  # the signs


def test_no_request_leaves_the_page_and_a_screenshot(browser, tmp_path):
    driver, _ = browser
    move(driver, "3", 1.0, 0.9)
    time.sleep(0.3)
    urls = []
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message["method"] == "Network.requestWillBeSent":
            urls.append(message["params"]["request"]["url"])
    urls += driver.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name);"
    )
    assert urls and all(u.startswith(("file:", "data:", "blob:")) for u in urls), urls
    shot = tmp_path / "explore-html.png"
    assert driver.save_screenshot(str(shot)) and shot.stat().st_size > 20_000
    if os.environ.get("CASCADE_THEORY_SCREENSHOT") == "1":
        shutil.copyfile(shot, ROOT / "docs" / "figures" / "explore-html.png")
