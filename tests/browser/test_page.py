"""The page of `aerostat serve` in headless Chromium: what it shows is what the CLI computes.

Each test drives the page as a user would (typing, clicking, uploading, the keyboard) and reads
the answer from the page; the numbers are compared with the CLI's --json for the same inputs."""

from __future__ import annotations

import csv
import json
import subprocess
import time
from pathlib import Path

import pytest
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import WebDriverWait

WAIT_S = 30


def wait(browser, condition, what: str):
    try:
        return WebDriverWait(browser, WAIT_S, poll_frequency=0.05).until(lambda d: condition(d))
    except Exception as e:  # a timeout: say what was awaited and what the page said
        status = browser.find_element(By.ID, "status").text
        raise AssertionError(f"waited {WAIT_S} s for {what}; the page says: {status!r}") from e


def value(browser, id_: str) -> float | None:
    """The full-precision number behind a summary figure (its data-value), read in one script
    (the page replaces its elements as it redraws)."""
    v = browser.execute_script(
        "const e = document.getElementById(arguments[0]); return e ? e.dataset.value ?? null : null;", id_
    )
    return float(v) if v is not None else None


def text(browser, id_: str) -> str:
    return browser.execute_script("const e = document.getElementById(arguments[0]); return e ? e.innerText : '';", id_)


def set_field(browser, id_: str, text: str):
    box = browser.find_element(By.ID, id_)
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(Keys.BACKSPACE)
    box.send_keys(text)


def errors_in_console(browser) -> list[str]:
    return [e["message"] for e in browser.get_log("browser") if e["level"] == "SEVERE"]


@pytest.fixture
def page(browser, server):
    """The page, freshly loaded, with its first ascent drawn."""
    browser.set_window_size(1280, 800)
    browser.get(server)
    wait(browser, lambda d: value(d, "h-max") is not None, "the first ascent")
    wait(browser, lambda d: d.find_elements(By.ID, "answer-d"), "the first inverse design")
    return browser


def test_the_page_shows_the_cli_ascent_of_table_1(page, cli):
    doc = cli("ascent")
    assert value(page, "h-max") == doc["summary"]["max_altitude_m"]
    assert value(page, "l-max") == doc["summary"]["max_length_m"]
    # every chart drawn, every field labelled with its unit and default
    for fig in ("fig-ascent-hx", "fig-ascent-tension", "fig-ascent-stress", "fig-ascent-plan", "fig-tether-shape", "fig-tether-plan", "fig-map"):
        assert page.find_elements(By.CSS_SELECTOR, f"#{fig} svg path"), fig
    diameter = page.find_element(By.ID, "p-diameter_m")
    assert diameter.get_attribute("value") == "5"
    label = page.find_element(By.CSS_SELECTOR, "label[for=p-diameter_m]").text
    assert label == "Balloon diameter D [m]"
    assert "Table 1: 5" in page.find_element(By.ID, "p-diameter_m-hint").text
    assert errors_in_console(page) == []


def test_changing_the_diameter_redraws_the_ascent(page, cli):
    before = value(page, "h-max")
    set_field(page, "p-diameter_m", "7")
    wait(page, lambda d: value(d, "h-max") != before, "a new H_max")
    assert value(page, "h-max") == cli("ascent", "--diameter-m", "7")["summary"]["max_altitude_m"]
    timing = page.find_element(By.ID, "ascent-timing")
    assert float(timing.get_attribute("data-ms")) > 0
    # the tether section follows: its altitude is the CLI's profile at its length
    wait(
        page,
        lambda d: value(d, "tether-h") == cli("profile", "--length-m", "1000", "--diameter-m", "7")["summary"]["altitude_m"],
        "the tether at L = 1000 m redrawn",
    )


def test_a_wind_direction_turns_the_tether_on_the_page(page, cli):
    # the design panel's wind direction goes to the profile; its place is the CLI's
    set_field(page, "p-wind_direction_deg", "200")
    doc = cli("profile", "--length-m", "1000", "--wind-direction-deg", "200")["summary"]
    wait(page, lambda d: value(d, "tether-east") == doc["east_m"], "the tether placed in the new wind")
    assert value(page, "tether-north") == doc["north_m"]
    assert value(page, "tether-bearing") == doc["bearing_deg"]
    assert doc["north_m"] > 0 and doc["east_m"] > 0  # from 200°: towards 20°, north-north-east
    assert page.find_elements(By.CSS_SELECTOR, "#fig-tether-plan svg path")
    assert errors_in_console(page) == []


def test_fields_are_validated_as_you_type(page, binary):
    set_field(page, "p-diameter_m", "abc")
    wait(page, lambda d: "not a number" in text(d, "p-diameter_m-err"), "the not-a-number message")
    assert page.find_element(By.ID, "p-diameter_m").get_attribute("aria-invalid") == "true"
    set_field(page, "p-diameter_m", "-1")
    cli = subprocess.run([str(binary), "ascent", "--diameter-m", "-1"], capture_output=True, text=True)
    message = cli.stderr.strip().removeprefix("error: ")
    assert cli.returncode == 2 and message.startswith("balloon.diameter_m = -1 is invalid"), message
    wait(page, lambda d: text(d, "p-diameter_m-err") == message, "the CLI's message on the diameter field")
    set_field(page, "p-diameter_m", "5")
    wait(page, lambda d: text(d, "p-diameter_m-err") == "", "the message cleared")


def test_typed_targets_give_the_inverse_design(page, cli, screenshots):
    set_field(page, "target-x", "4000")
    set_field(page, "target-h", "4000")
    page.find_element(By.ID, "find").click()
    wait(page, lambda d: value(d, "answer-d") is not None, "the answer")
    d = value(page, "answer-d")
    want = cli("query", "--x-m", "4000", "--h-m", "4000", "--db", str(page_db(page)))["solutions"][0]
    assert d == want["diameter_m"]
    assert value(page, "answer-l") == want["tether_length_m"]
    # an exact design: the model at the page's (D, L) meets both targets
    forward = cli("profile", "--diameter-m", repr(d), "--length-m", repr(value(page, "answer-l")))["summary"]
    assert abs(forward["drift_m"] - 4000) < 1e-3 and abs(forward["altitude_m"] - 4000) < 1e-3, forward
    assert "Exact design" in text(page, "answer")
    # the answer is marked on the map, with the two target isolines
    assert page.find_elements(By.CSS_SELECTOR, "#fig-map circle")
    page.set_window_size(1280, 1500)  # the whole section in the viewport
    page.execute_script("document.getElementById('map').scrollIntoView(); window.scrollBy(0, -90)")
    time.sleep(0.3)
    page.find_element(By.ID, "map").screenshot(str(screenshots / "serve-map.png"))
    page.set_window_size(1280, 800)


def page_db(browser) -> str:
    return browser.execute_script("return page.map.database")


def test_a_click_on_the_map_picks_the_targets_of_that_design(page):
    x_before = page.find_element(By.ID, "target-x").get_attribute("value")
    svg = page.find_element(By.CSS_SELECTOR, "#fig-map svg")
    page.execute_script("arguments[0].scrollIntoView()", svg)
    w, h = svg.size["width"], svg.size["height"]
    # right of centre, low: a large balloon on a short tether, below L_max
    ActionChains(page).move_to_element_with_offset(svg, int(0.3 * w), int(0.35 * h)).click().perform()
    wait(page, lambda d: d.find_element(By.ID, "target-x").get_attribute("value") != x_before, "new targets")
    x = float(page.find_element(By.ID, "target-x").get_attribute("value"))
    h_t = float(page.find_element(By.ID, "target-h").get_attribute("value"))
    wait(
        page,
        lambda d: d.execute_script("return page.answer && page.answer.target.drift_m") == x,
        "the answer to the new targets",
    )
    assert "Exact design" in text(page, "answer")
    solutions = page.execute_script("return page.answer.solutions")
    assert any(abs(s["drift_m"] - x) < 1e-6 and abs(s["altitude_m"] - h_t) < 1e-6 for s in solutions), solutions


def test_a_batch_uploads_and_its_results_download(page, cli, downloads, tmp_path):
    targets = tmp_path / "two.csv"
    targets.write_text("id,drift_m,altitude_m\npaper-a,4000,4000\npaper-b,2000,1500\n")
    page.find_element(By.ID, "batch-file").send_keys(str(targets))
    page.find_element(By.ID, "batch-run").click()
    wait(page, lambda d: d.find_elements(By.ID, "batch-count"), "the batch results")
    assert page.find_element(By.ID, "batch-count").get_attribute("data-rows") == "2"
    for old in downloads.glob("two-results*.csv"):
        old.unlink()
    page.find_element(By.ID, "download-batch-csv").click()
    wait(page, lambda d: list(downloads.glob("two-results.csv")), "the downloaded CSV")
    rows = list(csv.DictReader((downloads / "two-results.csv").open()))
    want = cli("batch", str(targets), "--db", page_db(page))
    assert [r["id"] for r in rows] == ["paper-a", "paper-b"]
    assert [r["status"] for r in rows] == [w["status"] for w in want] == ["exact", "nearest"]
    for r, w in zip(rows, want):
        for key in ("diameter_m", "tether_length_m", "drift_m", "altitude_m", "distance_m"):
            assert float(r[key]) == w[key], key


def test_figures_download_as_svg_and_png(page, downloads):
    for kind, magic in (("svg", b"<svg"), ("png", b"\x89PNG")):
        name = f"ascent-hx.{kind}"
        (downloads / name).unlink(missing_ok=True)
        page.find_element(By.CSS_SELECTOR, f"button[aria-label='Download the figure ascent-hx as {kind.upper()}']").click()
        wait(page, lambda d: (downloads / name).exists() and (downloads / name).stat().st_size > 0, name)
        time.sleep(0.2)
        assert (downloads / name).read_bytes()[:4] == magic, name


def test_the_wind_envelope_and_a_robust_design(page, cli, tmp_path):
    # the envelope of Table 1's balloon on the tether section's 1000 m
    wait(page, lambda d: value(d, "env-min-h") is not None, "the envelope")
    env = cli("envelope", "--d-m", "5", "--l-m", "1000", "--wind-m-per-s", "1:8", "--samples", "21")
    assert value(page, "env-min-h") == env["worst"]["min_altitude_m"]["value"]
    # the robust-design form with its defaults: 2–4 m/s, H ≥ 3000 m, X ≤ 4500 m, σ ≤ 90 MPa
    page.find_element(By.ID, "robust-run").click()
    wait(page, lambda d: value(d, "robust-d") is not None, "the robust design")
    doc = cli(
        "design", "--wind-m-per-s", "2:4", "--min-altitude-m", "3000", "--max-drift-m", "4500",
        "--max-stress-pa", "90e6", "--db", robust_db(page),
    )
    assert value(page, "robust-d") == doc["design"]["diameter_m"]
    assert value(page, "robust-l") == doc["design"]["tether_length_m"]
    assert doc["binding"][0]["requirement"] in text(page, "robust-answer")


def robust_db(browser) -> str:
    # the server answers `design` from the wind database it built once in its --seed-cache
    # (seeds/ beside the database: conftest.py)
    folder = Path(browser.execute_script("return page.map.database")).parent
    return str(folder / "seeds" / "design-wind-2-4.parquet")


def test_copy_as_cli_repeats_what_is_on_screen(page, binary):
    set_field(page, "p-diameter_m", "6.5")
    set_field(page, "p-wind_speed_m_per_s", "4")
    wait(page, lambda d: "--diameter-m 6.5" in text(d, "cli-commands"), "the commands")
    wait(page, lambda d: d.find_element(By.ID, "ascent-timing").get_attribute("data-ms"), "the ascent")
    wait(
        page,
        lambda d: value(d, "h-max") == run_ascent_line(d, binary),
        "the page's H_max equal to the copied command's",
    )


def run_ascent_line(browser, binary) -> float:
    line = text(browser, "cli-commands").splitlines()[0]
    words = line.split()
    assert words[:2] == ["aerostat", "ascent"], line
    args = words[2:]
    out = args.index("--out")
    del args[out : out + 2]
    p = subprocess.run([str(binary), "ascent", *args, "--json"], capture_output=True, text=True, check=True)
    return json.loads(p.stdout)["summary"]["max_altitude_m"]


def test_a_measured_wind_profile_upload(page, cli, tmp_path):
    profile = tmp_path / "site.csv"
    profile.write_text("height_m,speed_m_per_s\n0,1.5\n500,4\n2000,6.5\n")
    before = value(page, "h-max")
    page.find_element(By.CSS_SELECTOR, "input[name=wind-kind][value=profile]").click()
    page.find_element(By.ID, "wind-file").send_keys(str(profile))
    wait(page, lambda d: value(d, "h-max") != before, "the ascent in the measured wind")
    assert value(page, "h-max") == cli("ascent", "--wind-profile", str(profile))["summary"]["max_altitude_m"]
    assert "--wind-profile site.csv" in text(page, "cli-commands")


def test_a_body_table_upload(page, cli):
    table = Path(__file__).resolve().parents[2] / "queries/bodies/kite-balloon-illustrative.csv"
    before = value(page, "h-max")
    page.find_element(By.ID, "body-file").send_keys(str(table))
    wait(page, lambda d: value(d, "h-max") != before, "the ascent of the kite-balloon")
    assert value(page, "h-max") == cli("ascent", "--body", str(table))["summary"]["max_altitude_m"]
    assert "--body kite-balloon-illustrative.csv" in text(page, "cli-commands")
    assert "aerostat plot trim" in text(page, "cli-commands")


def test_it_works_from_the_keyboard(page):
    # Tab from the top reaches the diameter field; typing there redraws
    seen = []
    for _ in range(12):
        ActionChains(page).send_keys(Keys.TAB).perform()
        seen.append(page.execute_script("const e = document.activeElement; return e.id || e.textContent.trim();"))
        if seen[-1] == "p-diameter_m":
            break
    assert seen[-1] == "p-diameter_m", seen
    assert seen[0] == "Skip to the results", seen
    before = value(page, "h-max")
    ActionChains(page).key_down(Keys.CONTROL).send_keys("a").key_up(Keys.CONTROL).send_keys(Keys.BACKSPACE, "6").perform()
    wait(page, lambda d: value(d, "h-max") != before, "a redraw typed from the keyboard")
    # Enter on the focused map picks targets as a click does
    svg = page.find_element(By.CSS_SELECTOR, "#fig-map svg")
    assert svg.get_attribute("tabindex") == "0"
    page.execute_script("arguments[0].focus()", svg)
    ActionChains(page).send_keys(Keys.ENTER).perform()
    # the focused design (the answer) gives its own drift and altitude as the targets
    wait(page, lambda d: d.find_element(By.ID, "target-x").get_attribute("value") == "4000.0", "targets from Enter")
    # every control has an accessible name
    unnamed = page.execute_script(
        """return [...document.querySelectorAll('input, select, button, textarea')]
             .filter(e => e.type !== 'hidden' && !(e.labels && e.labels.length)
                          && !e.getAttribute('aria-label') && !(e.textContent || '').trim())
             .map(e => e.id || e.outerHTML.slice(0, 60));"""
    )
    assert unnamed == []


def test_readable_at_1280_by_800_and_on_a_narrow_window(page, screenshots):
    page.save_screenshot(str(screenshots / "serve-1280x800.png"))
    assert page.execute_script("return document.documentElement.scrollWidth") <= 1280
    page.set_window_size(420, 900)
    page.execute_script("document.getElementById('ascent').scrollIntoView()")
    time.sleep(0.3)
    width = page.execute_script("return window.innerWidth")
    assert page.execute_script("return document.documentElement.scrollWidth") <= width
    page.save_screenshot(str(screenshots / "serve-narrow.png"))


def test_another_site_cannot_make_the_browser_drive_the_server(browser, server, server_log, tmp_path):
    """A page on another origin (here localhost on another port, as any site the user visits)
    sends what a browser lets any page send — a no-cors fetch GET and text/plain POST, an image,
    a form post — and the server refuses each with 403 from the headers Chromium adds; the
    server's own page is served (its calls are 200)."""
    import http.server
    import threading

    port = server.rstrip("/").rsplit(":", 1)[1]
    target = f"http://127.0.0.1:{port}"
    evil = f"""<!doctype html><html><body>
<img src="{target}/api/ascent?diameter_m=5.0001">
<form id="f" method="post" action="{target}/api/batch?max_stress_pa=90000002" enctype="text/plain">
<input name="id,drift_m,altitude_m&#10;a,1000,900&#10;x" value="1"></form>
<script>
fetch("{target}/api/profile?length_m=1000.0001", {{mode: "no-cors"}});
fetch("{target}/api/batch?max_stress_pa=90000001", {{method: "POST", mode: "no-cors", body: "id,drift_m,altitude_m\\na,1000,900\\n"}});
setTimeout(() => document.getElementById("f").submit(), 300);
</script></body></html>"""
    (tmp_path / "index.html").write_text(evil)

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *a, **k):
            super().__init__(*a, directory=str(tmp_path), **k)

        def log_message(self, *a):
            pass

    site = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Quiet)
    threading.Thread(target=site.serve_forever, daemon=True).start()
    try:
        before = server_log.read_text()
        browser.get(f"http://localhost:{site.server_address[1]}/")
        # each request its own parameters (valid ones: only the origin check can refuse them)
        marks = ("diameter_m=5.0001", "max_stress_pa=90000002", "length_m=1000.0001", "max_stress_pa=90000001")
        deadline = time.time() + WAIT_S
        while time.time() < deadline:
            new = server_log.read_text()[len(before):]
            if all(m in new for m in marks):
                break
            time.sleep(0.1)
        lines = [l for l in new.splitlines() if any(m in l for m in marks)]
        for m in marks:
            seen = [l for l in lines if m in l]
            assert seen, f"{m} never reached the server: {lines}"
            assert all("→ 403" in l for l in seen), seen
    finally:
        site.shutdown()
    # and the server's own page still drives it
    browser.get(server)
    wait(browser, lambda d: value(d, "h-max") is not None, "the first ascent")
    own = server_log.read_text()
    assert "GET /api/flags → 200" in own and "GET /api/ascent" in own


def test_a_site_s_profiles_give_the_availability_and_the_smallest_design(page, cli):
    igra = Path(__file__).resolve().parents[1] / "fixtures" / "climate" / "igra2-station.txt"
    errors_in_console(page)  # (the log so far: other tests' refused fields)
    page.find_element(By.ID, "cl-file").send_keys(str(igra))
    set_field(page, "length", "1500")
    set_field(page, "p-diameter_m", "6")
    page.find_element(By.ID, "climate-run").click()
    wait(page, lambda d: value(d, "climate-availability") is not None, "the climate")
    doc = cli("climate", "--profiles", str(igra), "--d-m", "6", "--l-m", "1500", "--min-altitude-m", "1000")
    assert value(page, "climate-availability") == pytest.approx(100 * doc["summary"]["availability"], rel=1e-12)
    wait(page, lambda d: d.find_elements(By.CSS_SELECTOR, "#fig-climate img"), "the climate figure")
    assert "aerostat climate --profiles igra2-station.txt" in text(page, "cli-commands")
    # the smallest design for 95 %, shown and put into the parameters
    page.find_element(By.ID, "climate-design").click()
    wait(page, lambda d: value(d, "climate-d") not in (None, 6.0), "the availability design")
    best = cli("design", "--profiles", str(igra), "--availability", "0.95", "--min-altitude-m", "1000")
    assert value(page, "climate-d") == best["design"]["diameter_m"]
    assert value(page, "climate-l") == best["design"]["tether_length_m"]
    assert value(page, "climate-availability") >= 95.0
    assert not errors_in_console(page)


def test_a_station_list_beside_the_profiles_gives_the_ground_of_every_sounding(page, cli):
    here = Path(__file__).resolve().parents[1] / "fixtures" / "igra2"
    data, stations = here / "ZZM00099998-data.txt", here / "igra2-station-list.txt"
    errors_in_console(page)
    page.find_element(By.ID, "cl-file").send_keys(str(data))
    page.find_element(By.ID, "cl-stations").send_keys(str(stations))
    set_field(page, "length", "1000")
    set_field(page, "p-diameter_m", "5")
    set_field(page, "cl-min-alt", "900")
    page.find_element(By.ID, "climate-run").click()
    wait(page, lambda d: value(d, "climate-availability") is not None, "the climate")
    doc = cli("climate", "--profiles", str(data), "--stations", str(stations), "--d-m", "5", "--l-m", "1000", "--min-altitude-m", "900")
    assert value(page, "climate-availability") == pytest.approx(100 * doc["summary"]["availability"], rel=1e-12)
    assert doc["summary"]["skipped"] == 0
    assert "--stations igra2-station-list.txt" in text(page, "cli-commands")
    assert not errors_in_console(page)
