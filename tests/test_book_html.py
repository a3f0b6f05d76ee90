"""The built book (``build/html``, from ``make book``) as a reader gets it.

No absolute path of the build machine anywhere in it, and every page looked at in headless
Chromium: no console error, every image loaded, nothing wider than the content column outside a
box that scrolls. The first screen of each page goes to ``build/screenshots/<page>.png``, and
what was looked at per page (images, console messages, the column's width) to
``build/screenshots/report.json``.
The browser runs offline: resources of other hosts (MathJax, the widget manager, from their
CDNs) fail to load alike on every machine and are not counted. Skipped when there is no build
(run ``make book`` first) and, for the browser test, without Debian's ``chromium`` and
``chromium-driver`` or the ``selenium`` package.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import sys
from pathlib import Path

import pytest
from conftest import ROOT
from test_book import CHAPTERS

HTML = ROOT / "build" / "html"
SCREENSHOTS = ROOT / "build" / "screenshots"
PAGES = ["index", *CHAPTERS]
WINDOW = (1280, 1000)  # a laptop's screen: the book theme shows both sidebars and the column


def _machine_paths() -> re.Pattern[bytes]:
    """Absolute paths of this machine that a page must not show: the repository, the home
    directory, the interpreter's prefix, the cache, any /tmp/, /work/, /root/, /home/ path
    (not inside a URL) and any site-packages path."""
    exact = {str(ROOT), str(Path.home()), sys.prefix, os.environ.get("LADAR_CACHE_DIR", "")}
    exact = {p.rstrip("/") for p in exact if p.startswith("/") and len(p.rstrip("/")) > 4}
    alternatives = [re.escape(p) + r"(?![\w.-])" for p in sorted(exact, key=len, reverse=True)]
    # A machine path starts a token: not after a letter, a dot or a slash (as in a URL).
    alternatives.append(r"(?<![\w./:-])/(?:tmp|work|root|home)/")
    alternatives.append(r"site-packages")
    return re.compile("|".join(alternatives).encode())


def _require_build() -> None:
    if not (HTML / "index.html").is_file():
        pytest.skip(f"no book in {HTML.relative_to(ROOT)}: run make book first")


def test_no_machine_paths_in_the_book():
    _require_build()
    pattern = _machine_paths()
    found = []
    for path in sorted(p for p in HTML.rglob("*") if p.is_file()):
        data = path.read_bytes()
        for match in pattern.finditer(data):
            start, end = max(match.start() - 60, 0), min(match.end() + 60, len(data))
            snippet = data[start:end].decode("utf-8", "replace").replace("\n", "⏎")
            found.append(f"{path.relative_to(HTML)}: …{snippet}…")
    shown = "\n".join(found[:40]) + (f"\n… and {len(found) - 40} more" if len(found) > 40 else "")
    if found:
        pytest.fail(f"{len(found)} absolute paths of the build machine in the book:\n{shown}")


# For every element of the page's article that reaches past the column's right edge: accepted
# when an ancestor below the column scrolls horizontally and itself ends within the column.
# Only the outermost offenders are listed (not each of their children).
OVERFLOW_JS = r"""
const column = document.querySelector('article.bd-article') || document.querySelector('main');
if (!column) { return {column: null, offenders: []}; }
const right = column.getBoundingClientRect().right + 1;
const scrolls = (el) => ['auto', 'scroll'].includes(getComputedStyle(el).overflowX);
const offenders = [];
for (const el of column.querySelectorAll('*')) {
  const box = el.getBoundingClientRect();
  if (box.width === 0 || box.height === 0 || box.right <= right) { continue; }
  let ok = false;
  for (let up = el.parentElement; up && up !== column; up = up.parentElement) {
    if (scrolls(up) && up.getBoundingClientRect().right <= right) { ok = true; break; }
  }
  if (ok || offenders.some((o) => o.el.contains(el))) { continue; }
  offenders.push({el: el, box: box});
}
const describe = (o) => {
  const el = o.el;
  const names = typeof el.className === 'string' ? el.className.trim().split(/\s+/) : [];
  const cls = names.filter(Boolean).map((name) => '.' + name).join('');
  const cell = el.closest('.cell');
  const cells = Array.from(column.querySelectorAll('.cell'));
  const text = (el.innerText || el.getAttribute('alt') || '').trim().replace(/\s+/g, ' ');
  return {
    element: el.tagName.toLowerCase() + (el.id ? '#' + el.id : '') + cls,
    where: cell ? 'code cell ' + cells.indexOf(cell) : 'the prose',
    past: Math.round(o.box.right - right + 1),
    text: text.slice(0, 70),
  };
};
return {column: Math.round(right - 1), offenders: offenders.map(describe)};
"""

# A resource of another host that could not be fetched (the browser runs offline, see below).
OFFLINE = re.compile(r"https?://\S+ - Failed to load resource: net::ERR_NAME_NOT_RESOLVED")

IMAGES_JS = r"""
return Array.from(document.images)
  .filter((img) => !(img.complete && img.naturalWidth > 0))
  .map((img) => img.getAttribute('src'));
"""


@pytest.fixture(scope="module")
def browser():
    _require_build()
    webdriver = pytest.importorskip(
        "selenium.webdriver", reason="selenium not installed (pip install selenium)"
    )
    binary, driver_path = shutil.which("chromium"), shutil.which("chromedriver")
    if not (binary and driver_path):
        pytest.skip(
            "chromium or chromedriver not on PATH (apt-get install chromium chromium-driver)"
        )
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = binary
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"):
        options.add_argument(argument)
    # Offline, whatever the machine: what the page fetches from other hosts (MathJax, the widget
    # manager from their CDNs) fails alike everywhere, and those failures are not the book's.
    options.add_argument("--host-resolver-rules=MAP * ~NOTFOUND")
    options.add_argument(f"--window-size={WINDOW[0]},{WINDOW[1]}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(driver_path), options=options)
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()


def _look_at(driver, page: str) -> tuple[list[str], dict]:
    """Open one page; what is wrong with it (one line per finding) and what was looked at."""
    path = HTML / f"{page}.html"
    if not path.is_file():
        return [f"{path.relative_to(ROOT)} missing"], {}
    driver.get_log("browser")  # drop the page before's messages
    driver.get(path.as_uri())
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    driver.save_screenshot(str(SCREENSHOTS / f"{page}.png"))
    problems = []
    log = driver.get_log("browser")
    for entry in log:
        if entry["level"] == "SEVERE" and not OFFLINE.match(entry["message"]):
            problems.append(f"console error: {entry['message'][:300]}")
    for src in driver.execute_script(IMAGES_JS):
        problems.append(f"image not loaded: {src}")
    layout = driver.execute_script(OVERFLOW_JS)
    if layout["column"] is None:
        problems.append("no content column (article.bd-article) on the page")
    for o in layout["offenders"]:
        problems.append(
            f"wider than the column ({layout['column']} px) by {o['past']} px, not in a "
            f"scrolling box: <{o['element']}> in {o['where']}: {o['text']!r}"
        )
    looked = {
        "images": driver.execute_script("return document.images.length"),
        "console_messages": len(log),
        "offline_fetches_ignored": sum(bool(OFFLINE.match(e["message"])) for e in log),
        "column_px": layout["column"],
        "problems": len(problems),
    }
    return problems, looked


def test_every_page_in_a_browser(browser):
    looks = {page: _look_at(browser, page) for page in PAGES}
    report = {page: problems for page, (problems, _) in looks.items()}
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    (SCREENSHOTS / "report.json").write_text(
        json.dumps({page: looked for page, (_, looked) in looks.items()}, indent=1) + "\n"
    )
    bad = {page: problems for page, problems in report.items() if problems}
    lines = [
        f"{page}: {len(problems)} problems\n  " + "\n  ".join(problems)
        for page, problems in bad.items()
    ]
    if bad:
        pytest.fail(f"{len(bad)} of {len(PAGES)} pages have problems:\n" + "\n".join(lines))
