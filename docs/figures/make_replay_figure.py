"""docs/figures/replay.png: a screenshot of the replay page of a recorded POUR_DRINK run, by headless Chromium.

    skilldsl run tasks/pour_drink.task --record /tmp/pour_drink_run
    python docs/figures/make_replay_figure.py /tmp/pour_drink_run [--at 24] [-o docs/figures/replay.png]
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

from skilldsl.replay import write_page


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("recording", help="a folder written by skilldsl run --record")
    parser.add_argument("--at", type=float, default=24.0, help="robot time of the screenshot [s]")
    parser.add_argument("-o", "--output", default=str(Path(__file__).with_name("replay.png")))
    args = parser.parse_args()
    options = webdriver.ChromeOptions()
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--window-size=1400,960"):
        options.add_argument(flag)
    options.binary_location = shutil.which("chromium")
    driver = webdriver.Chrome(options=options, service=Service(shutil.which("chromedriver")))
    try:
        with tempfile.TemporaryDirectory() as folder:
            page = write_page(args.recording, Path(folder) / "replay.html")
            driver.get(page.resolve().as_uri())
            driver.execute_script("const s = document.getElementById('slider'); s.value = arguments[0];"
                                  "s.dispatchEvent(new Event('input'));", args.at)
            time.sleep(2.0)  # let the video seek to the frame
            driver.save_screenshot(args.output)
    finally:
        driver.quit()
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
