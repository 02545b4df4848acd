"""report.html in a real browser: headless Chromium (Debian's package, which
`make test` installs when it is missing) loads the page, decodes every image
and logs nothing to the console."""

import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from gollum.cli import main

CHROMIUM = shutil.which("chromium")
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-logging=stderr",
    "--v=1",
    "--virtual-time-budget=10000",
]
CHECK = """<script>
window.addEventListener("load", () => {
  const imgs = [...document.images];
  const decoded = imgs.filter(i => i.complete && i.naturalWidth > 0).length;
  document.title = "images " + imgs.length + " decoded " + decoded;
});
</script>"""


def chromium(*args: str) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run(
            [CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *args],
            capture_output=True,
            text=True,
            timeout=120,
        )


@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (make test installs it)")
def test_the_report_opens_in_chromium_with_every_image(tmp_path):
    run = tmp_path / "run"
    assert main(["learn", "--episodes", "3", "--out", str(run)]) == 0
    page = (run / "report.html").read_text()
    probe = tmp_path / "probe.html"
    probe.write_text(page.replace("</body>", CHECK + "</body>"))
    out = chromium("--dump-dom", probe.as_uri())
    images = page.count("<img ")
    assert f"<title>images {images} decoded {images}</title>" in out.stdout
    assert images == len(list((run / "figures").glob("*.png")))
    assert not re.findall(r":CONSOLE.*", out.stderr), "the page logged to the console"
    shot = tmp_path / "report.png"
    chromium(f"--screenshot={shot}", "--window-size=1000,1400", (run / "report.html").as_uri())
    assert shot.stat().st_size > 20_000


def test_the_committed_screenshot_exists():
    assert (Path(__file__).parents[2] / "docs" / "images" / "report.png").stat().st_size > 20_000
