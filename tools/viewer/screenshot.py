"""Screenshots of a recording in the Rerun web viewer, checked for what a
person must see.

    python screenshot.py URL OUT.png          # wait for the view, check it
    python screenshot.py --check IMAGE.png     # check a saved screenshot
    python screenshot.py --self-test           # the check fails on a hairline

Headless Chromium (software WebGL: SwiftShader) opens URL and is driven
over its DevTools port; a screenshot is taken every few seconds until the
maze panel shows the run (the data takes up to a minute and a half to
stream in with software rendering) or two minutes pass.

The check looks at the maze panel (the left 70 % of the view area, as the
blueprint lays it out, side panels folded): the walls' grey and the
trajectory's colours (search blue, fast-run orange) must each cover a
minimum share of it, and the mouse's dark blue must be there. A blank
view, or a trajectory drawn as a hairline, fails.
"""

import base64
import json
import subprocess
import sys
import time
import urllib.request

from PIL import Image, ImageDraw

# Colours as the recording draws them (sim/src/log/rerun/), and the
# least share of the maze panel each must cover.
WALL = (190, 190, 190)
SEARCH = (20, 60, 200)
FAST = (230, 120, 0)
MOUSE = (10, 40, 140)
# The default run's view (docs/viewer.png) covers 3.9 % walls, 0.20 %
# search path, 0.29 % fast path (drawn over the search path) and 0.011 %
# mouse (its disc, about 70 pixels); the hairline view before session 5
# (hairline.png) has no search path, 0.006 % fast path and no mouse.
NEEDS = {"walls": 0.02, "search path": 0.0015, "fast path": 0.001, "mouse": 0.00007}


def near(p, c, tol=40):
    return all(abs(a - b) <= tol for a, b in zip(p[:3], c))


def shares(img):
    """The share of the maze panel each colour covers."""
    w, h = img.size
    # The maze panel: left 70 % of the width, below the tab bar and above
    # the time panel.
    box = (0, int(0.08 * h), int(0.70 * w), int(0.80 * h))
    panel = img.convert("RGB").crop(box)
    raw = panel.tobytes()
    pixels = [raw[i:i + 3] for i in range(0, len(raw), 3)]
    n = len(pixels)
    counts = dict.fromkeys(NEEDS, 0)
    for p in pixels:
        if near(p, WALL, 12):
            counts["walls"] += 1
        elif near(p, SEARCH):
            counts["search path"] += 1
        elif near(p, FAST):
            counts["fast path"] += 1
        elif near(p, MOUSE, 35):
            counts["mouse"] += 1
    return {k: v / n for k, v in counts.items()}


def check(img):
    """What the view lacks (empty when it shows what it must)."""
    s = shares(img)
    return [f"{k}: {s[k]:.4f} of the maze panel, need {NEEDS[k]}" for k in NEEDS if s[k] < NEEDS[k]]


def self_test():
    """A drawn maze panel with a wide path passes; the same with a
    hairline path, or blank, fails."""
    def panel(path_width):
        img = Image.new("RGB", (1600, 900), "white")
        d = ImageDraw.Draw(img)
        for i in range(0, 1100, 60):
            d.rectangle([i, 80, i + 6, 700], fill=WALL)
        d.line([(100, 300), (900, 300)], fill=SEARCH, width=path_width)
        d.line([(100, 500), (900, 500)], fill=FAST, width=path_width)
        d.ellipse([500, 390, 530, 420], fill=MOUSE)
        return img
    assert check(panel(6)) == [], check(panel(6))
    assert any("path" in m for m in check(panel(1))), "a hairline must fail"
    assert len(check(Image.new("RGB", (1600, 900), "white"))) == len(NEEDS)
    print("self-test: a wide path passes, a hairline and a blank view fail")


def screenshot(url, out, port=9222, timeout_s=120):
    import websocket

    chrome = subprocess.Popen(
        ["chromium", "--headless=new", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--no-sandbox", f"--remote-debugging-port={port}", "--window-size=1600,900", url],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        page = None
        for _ in range(150):
            try:
                pages = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json"))
                page = next(p for p in pages if p.get("type") == "page")
                break
            except Exception:
                time.sleep(0.2)
        if page is None:
            sys.exit("chromium: no DevTools page")
        ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=60)
        t0, asked, lacks = time.time(), 0, ["nothing yet"]
        while time.time() - t0 < timeout_s:
            time.sleep(5)
            asked += 1
            ws.send(json.dumps({"id": asked, "method": "Page.captureScreenshot",
                                "params": {"format": "png"}}))
            while True:
                m = json.loads(ws.recv())
                if m.get("id") == asked:
                    break
            open(out, "wb").write(base64.b64decode(m["result"]["data"]))
            lacks = check(Image.open(out))
            if not lacks:
                print(f"{out}: the view shows the run after {time.time() - t0:.0f} s")
                return
        sys.exit(f"{out}: after {timeout_s} s the view still lacks: " + "; ".join(lacks))
    finally:
        chrome.terminate()
        chrome.wait()


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        self_test()
    elif sys.argv[1] == "--check":
        lacks = check(Image.open(sys.argv[2]))
        sys.exit("; ".join(lacks) if lacks else 0)
    else:
        screenshot(sys.argv[1], sys.argv[2])
