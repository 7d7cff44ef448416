"""Fixtures of the browser tests: the release binary, the default design database built into a
temporary folder, `aerostat serve` on a free loopback port, and headless Chromium (Debian's
chromium and chromium-driver) driven by Selenium's WebDriver client.

Without Chromium or Selenium the tests skip, unless AEROSTAT_REQUIRE_BROWSER is set (`.ci/run`
sets it, so that CI fails instead). AEROSTAT_SCREENSHOTS=DIR writes the screenshots there
(`make screenshots` writes docs/); otherwise they go to a temporary folder."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = os.environ.get("AEROSTAT_CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("AEROSTAT_CHROMEDRIVER", "/usr/bin/chromedriver")


def _missing(what: str):
    if os.environ.get("AEROSTAT_REQUIRE_BROWSER"):
        pytest.fail(f"{what} is required (AEROSTAT_REQUIRE_BROWSER is set)")
    pytest.skip(f"{what} is not installed")


@pytest.fixture(scope="session")
def binary() -> Path:
    given = os.environ.get("AEROSTAT_BIN")
    if given:
        return Path(given)
    subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "aerostat"], cwd=ROOT, check=True)
    return ROOT / "target" / "release" / "aerostat"


@pytest.fixture(scope="session")
def cli(binary):
    """cli(args…) → the --json document of a command that answers (exit 0 or 1)."""

    def run(*args: str) -> object:
        p = subprocess.run([str(binary), *args, "--json"], capture_output=True, text=True)
        assert p.returncode in (0, 1), p.stderr
        return json.loads(p.stdout)

    return run


@pytest.fixture(scope="session")
def database(binary, tmp_path_factory) -> Path:
    """The default database (D 2.63–10 m × 101 lengths, Table 1), about a second to build."""
    path = tmp_path_factory.mktemp("db") / "design.parquet"
    subprocess.run([str(binary), "build", "--out", str(path)], check=True, capture_output=True)
    return path


@pytest.fixture(scope="session")
def server_log(database) -> Path:
    """The server's standard error: a line per request ("GET /api/… → 200 (… ms)")."""
    return database.parent / "serve.log"


@pytest.fixture(scope="session")
def server(binary, database, server_log):
    """`aerostat serve` on a free port: its base URL."""
    log = open(server_log, "w")
    p = subprocess.Popen(
        [str(binary), "serve", "--port", "0", "--db", str(database),
         "--seed-cache", str(database.parent / "seeds")],
        stdout=subprocess.PIPE,
        stderr=log,
        text=True,
        cwd=database.parent,
        env={**os.environ, "AEROSTAT_SERVE_LOG": "1"},
    )
    line = p.stdout.readline()  # "aerostat serve: http://127.0.0.1:PORT/ (…)"
    assert "http://127.0.0.1:" in line, line
    url = line.split("serve: ", 1)[1].split(" ", 1)[0]
    yield url
    p.terminate()
    p.wait(timeout=10)
    log.close()


@pytest.fixture(scope="session")
def downloads(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("downloads")


@pytest.fixture(scope="session")
def screenshots(tmp_path_factory) -> Path:
    given = os.environ.get("AEROSTAT_SCREENSHOTS")
    path = Path(given) if given else tmp_path_factory.mktemp("screenshots")
    path.mkdir(parents=True, exist_ok=True)
    return path


def chrome_options(webdriver):
    """Headless Chromium as root in a sandbox on a machine with no network: no sandbox, no GPU,
    no calls home (each refused connection would be retried), a 1280×800 window. Shared with
    benches/serve.py."""
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        "--window-size=1280,800",
    ):
        options.add_argument(flag)
    return options


@pytest.fixture(scope="session")
def browser(downloads):
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        _missing("selenium (pip install selenium)")
    if not (shutil.which(CHROMIUM) and shutil.which(CHROMEDRIVER)):
        _missing("Chromium and ChromeDriver (apt-get install chromium chromium-driver)")
    options = chrome_options(webdriver)
    options.add_experimental_option(
        "prefs",
        {"download.default_directory": str(downloads), "download.prompt_for_download": False},
    )
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_window_size(1280, 800)
    yield driver
    driver.quit()
