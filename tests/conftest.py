import os
import shutil
import subprocess

import pytest
from hypothesis import settings

import railwatt

# Property tests draw the same examples on every run, CI included, so that a run's outcome depends
# on the code only; RAILWATT_RANDOM_TESTS=1 draws new ones.
settings.register_profile("railwatt", derandomize=not os.environ.get("RAILWATT_RANDOM_TESTS"), database=None)
settings.load_profile("railwatt")


@pytest.fixture(scope="session")
def default_result():
    return railwatt.simulate()


def assert_balanced(summary):
    assert summary["energy_balance_residual"] <= 1e-9, summary["energy_balance_residual"]
    assert summary["vehicle_balance_residual"] <= 1e-9, summary["vehicle_balance_residual"]


def edited_track(folder, column, value, name="regional_140"):
    """A copy of a library track in ``folder`` with ``column`` (added if missing) set in every row
    to ``value(row)``, the row a dict of its cells; its path."""
    import csv
    from pathlib import Path

    source = Path(railwatt.__file__).parent / "library" / "tracks" / f"{name}.csv"
    rows = list(csv.DictReader(source.open()))
    path = Path(folder) / f"{name}_{column}.csv"
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, list(dict.fromkeys([*rows[0].keys(), column])))
        w.writeheader()
        w.writerows({**r, column: value(r)} for r in rows)
    return path


#: headless, no network; WebGL (plotly's large scatter plots) on the software renderer, said explicitly
CHROMIUM_FLAGS = (
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--hide-scrollbars",
    "--host-resolver-rules=MAP * ~NOTFOUND",
)


def chromium():
    """Debian's Chromium; skips where it is missing, except in CI."""
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed (dev.sh test installs it as root)")
        pytest.skip("chromium is not installed")
    return browser


def render_in_chromium(page, shot):
    """Opens an HTML page in headless Chromium with no network and takes a screenshot; asserts that
    the page logged nothing to the console (a script error, or something it tried to fetch) and
    that the screenshot was drawn. Skips where Chromium is missing, except in CI."""
    import re

    browser = chromium()
    html = page.read_text()
    # self-contained: no script, style sheet or image loaded from elsewhere
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=[\"']?(https?:)?//", html)
    r = subprocess.run(
        [
            browser,
            *CHROMIUM_FLAGS,
            "--enable-logging=stderr",
            "--log-level=0",
            "--virtual-time-budget=8000",
            "--window-size=1400,2400",
            f"--screenshot={shot}",
            page.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    # the software renderer's own performance notes ("GL Driver Message") are not the page's
    console = [ln for ln in r.stderr.splitlines() if ":CONSOLE" in ln and "GL Driver Message" not in ln]
    assert not console, console
    assert shot.exists() and shot.stat().st_size > 20_000


_LAYOUT_SCRIPT = """<script>
window.addEventListener('load', () => setTimeout(() => {
  const W = document.documentElement.clientWidth;
  const wide = [...document.querySelectorAll('body *')]
    .filter(e => e.getBoundingClientRect().right > W + 1)
    .map(e => e.tagName + (e.id ? '#' + e.id : '') + '.' + (e.getAttribute('class') || '')).slice(0, 20);
  const text = e => [...e.childNodes].filter(n => !(n.nodeType === 1 && n.classList.contains('u')))
    .map(n => n.textContent).join('').trim();
  const heads = [...document.querySelectorAll('th, .card .l')].map(text);
  const pre = document.createElement('pre');
  pre.id = 'railwatt-layout';
  pre.textContent = JSON.stringify({width: W, wide: wide, heads: heads});
  document.body.appendChild(pre);
}, 1500));
</script>"""


def layout_in_chromium(page, tmp_path, width=1400):
    """A page's layout as headless Chromium lays it out at ``width`` px: ``wide``, the elements
    that reach past the page's width, and ``heads``, the text of every table header and card label
    (without its unit). Skips where Chromium is missing, except in CI."""
    import json
    import re

    browser = chromium()
    probe = tmp_path / f"layout-{page.name}"
    probe.write_text(page.read_text().replace("</body>", _LAYOUT_SCRIPT + "</body>"))
    r = subprocess.run(
        [
            browser,
            *CHROMIUM_FLAGS,
            "--virtual-time-budget=10000",
            f"--window-size={width},2000",
            "--dump-dom",
            probe.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=180,
    )
    m = re.search(r'<pre id="railwatt-layout">(.*?)</pre>', r.stdout, re.S)
    assert m, f"the page did not report its layout: {r.stderr[-2000:]}"
    import html

    return json.loads(html.unescape(m.group(1)))
