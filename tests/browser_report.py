#!/usr/bin/python3
"""Loads DIR/report.html in headless Chromium from disk, the network cut off,
and checks what a reader would see: every plot drew marks (SVG mark groups
with shapes in each figure's div of the dumped DOM), no script error was
recorded (the page's data-errors), every vegaEmbed promise resolved
(data-rendered = the number of figures) and a screenshot that is not one
colour. Exit 0 if so, 1 with the problems on stderr, 77 if there is no
chromium. `--time` prints the seconds Chromium took."""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import matplotlib.image


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


def check(browser, directory, show_time):
    page = os.path.abspath(os.path.join(directory, "report.html"))
    problems = []
    with tempfile.TemporaryDirectory() as tmp:
        shot = os.path.join(tmp, "shot.png")
        cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
               "--disable-extensions", "--disable-background-networking", "--disable-sync",
               "--disable-component-update", "--disable-default-apps", "--mute-audio",
               # No network: every name resolves to nothing, and any request goes
               # to a proxy that is not there.
               "--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=127.0.0.1:9",
               "--user-data-dir=" + os.path.join(tmp, "profile"), "--window-size=1280,2400",
               "--virtual-time-budget=2000", "--screenshot=" + shot, "--dump-dom",
               "file://" + page]
        start = time.monotonic()
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        seconds = time.monotonic() - start
        dom = run.stdout
        if show_time:
            print(f"{page}: chromium {seconds:.2f} s")
        if run.returncode != 0 or not dom:
            return [f"chromium exited {run.returncode}: {run.stderr[-2000:]}"]
        html = re.search(r"<html[^>]*>", dom).group(0)
        attr = lambda name: (re.search(name + r'="([^"]*)"', html) or [None, None])[1]  # noqa: E731
        data = open(page, encoding="utf-8").read()
        figures = json.loads(re.search(r'<script type="application/json" id="limbmatch-data">(.*?)</script>',
                                       data, re.S).group(1))["figures"]
        if attr("data-errors") != "0":
            problems.append(f"script errors: {attr('data-error-text')}")
        if attr("data-rendered") != str(len(figures)):
            problems.append(f"data-rendered={attr('data-rendered')}, {len(figures)} figures")
        # Each figure's div, up to the next figure's.
        for f in figures:
            at = dom.find(f'id="fig-{f["name"]}"')
            if at < 0:
                problems.append(f"figure {f['name']}: no div in the DOM")
                continue
            end = dom.find('class="figure"', at)
            part = dom[at:end if end > 0 else len(dom)]
            marks = len(re.findall(r'class="mark-(?:line|symbol|rule|rect|area|text)', part))
            shapes = len(re.findall(r"<path", part))
            if "<svg" not in part or marks == 0 or shapes == 0:
                problems.append(f"figure {f['name']}: {marks} mark groups, {shapes} paths")
        if not os.path.exists(shot):
            problems.append("no screenshot")
        else:
            img = matplotlib.image.imread(shot)
            colours = {tuple(p) for p in img[::7, ::7].reshape(-1, img.shape[-1])[:, :3].tolist()}
            if len(colours) < 16:
                problems.append(f"screenshot has {len(colours)} colours")
    return problems


def main(args):
    show_time = "--time" in args
    dirs = [a for a in args if a != "--time"]
    browser = chromium()
    if browser is None:
        print("no chromium", file=sys.stderr)
        return 77
    failed = False
    for d in dirs:
        for p in check(browser, d, show_time):
            print(f"{d}/report.html: {p}", file=sys.stderr)
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
