#!/usr/bin/env python3
"""Opens a dropref page in headless Chromium and checks that it is whole:
every image and plot loaded, no script error, every flip image flips to its
other picture and back (the page's own script does the clicks with
"?selftest" and records what it saw in #dr-page-status,
src/validate/page_assets.html), then keeps a screenshot.

  check_page.py make-validate DROPREF SUITE.json DIR SCREENSHOT.png
      runs `dropref validate SUITE.json --html DIR` (exit 0 or 1: the suite
      may hold failing cases on purpose), then checks DIR/index.html
  check_page.py make-report REPORT_SCRIPT BUILD DIR SCREENSHOT.png [CHECK_PLOTS]
      runs `bench/report --tiny -o DIR --build BUILD`, then checks
      DIR/index.html and, with CHECK_PLOTS (tests/report/check_plots.py),
      every plot of DIR against its data
  check_page.py check PAGE.html SCREENSHOT.png MIN_IMAGES MIN_FLIPS

Exit 77 (a skip, with the reason) when Chromium is not installed, or, for
the report, when python3-numpy or python3-matplotlib is missing.
"""
import html.parser
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu",
                  "--disable-background-networking", "--no-first-run",
                  "--disable-component-update", "--disable-sync", "--hide-scrollbars"]


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def chromium(exe, args, timeout=180):
    """Runs Chromium with a fresh profile folder; returns its stdout."""
    profile = tempfile.mkdtemp(prefix="dropref-chromium-")
    try:
        r = subprocess.run([exe] + CHROMIUM_FLAGS + [f"--user-data-dir={profile}"] + args,
                           capture_output=True, text=True, timeout=timeout)
        return r.returncode, r.stdout, r.stderr
    finally:
        shutil.rmtree(profile, ignore_errors=True)


class _StatusParser(html.parser.HTMLParser):
    """The attributes and the text of the element with id dr-page-status."""

    def __init__(self):
        super().__init__()
        self.attrs, self.lines, self.depth = None, [], 0

    def handle_starttag(self, tag, attrs):
        if self.depth:
            self.depth += tag not in ("br", "img")
        elif dict(attrs).get("id") == "dr-page-status":
            self.attrs, self.depth = dict(attrs), 1

    def handle_endtag(self, tag):
        if self.depth:
            self.depth -= 1

    def handle_data(self, data):
        if self.depth and data.strip():
            self.lines.append(data.strip())


def status_of(dom):
    """The attributes of #dr-page-status (None without one) and its lines."""
    p = _StatusParser()
    p.feed(dom)
    return p.attrs, "\n".join(p.lines)


def check(page, screenshot, min_images, min_flips):
    exe = find_chromium()
    if not exe:
        print("SKIP: chromium is not installed (Debian: apt-get install chromium; "
              ".ci/install-deps installs it)")
        return SKIP
    url = "file://" + os.path.abspath(page)
    # virtual time lets the page's load and its self-test run to the end
    code, dom, err = chromium(exe, ["--virtual-time-budget=30000", "--dump-dom",
                                    url + "?selftest"])
    if code != 0 or not dom:
        print(f"FAIL: chromium --dump-dom exited {code}:\n{err[-2000:]}")
        return 1
    attrs, lines = status_of(dom)
    if attrs is None:
        print("FAIL: the page has no #dr-page-status (its script did not run or the page "
              "is cut short)")
        return 1
    images = int(attrs.get("data-images", "0"))
    loaded = int(attrs.get("data-loaded", "0"))
    failed = int(attrs.get("data-failed", "-1"))
    errors = int(attrs.get("data-errors", "-1"))
    flips = int(attrs.get("data-flips", "0"))
    flip_failures = int(attrs.get("data-flip-failures", "-1"))
    print(f"{page}: state {attrs.get('data-state')}, images {loaded} of {images} loaded "
          f"(at least {min_images} expected), {failed} failed, {errors} script errors, "
          f"{flips} flips (at least {min_flips} expected), {flip_failures} flip failures")
    ok = (attrs.get("data-state") == "done" and images >= min_images and loaded == images and
          failed == 0 and errors == 0 and flips >= min_flips and flip_failures == 0)
    if lines and lines != "page complete":
        print("the page recorded:\n" + lines)
    code, _, err = chromium(exe, ["--window-size=1200,2400", f"--screenshot={screenshot}",
                                  "--virtual-time-budget=10000", url])
    shot = os.path.exists(screenshot) and os.path.getsize(screenshot) > 0
    print(f"screenshot: {screenshot} ({'kept' if shot else 'missing'})")
    if not shot:
        print(f"FAIL: no screenshot (chromium exited {code}): {err[-1000:]}")
        ok = False
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


def negative_control(page_dir):
    """The same page with one image gone and a script error must fail the
    check: a checker that sees nothing would pass anything."""
    broken = page_dir + "-broken"
    shutil.rmtree(broken, ignore_errors=True)
    shutil.copytree(page_dir, broken)
    gone = sorted(f for f in os.listdir(broken) if f.endswith("-heatmap.png"))[0]
    os.remove(os.path.join(broken, gone))
    index = os.path.join(broken, "index.html")
    with open(index) as f:
        text = f.read()
    with open(index, "w") as f:
        f.write(text.replace("</body>", "<script>no_such_function();</script>\n</body>"))
    print(f"negative control: {gone} removed, a script error added")
    exe = find_chromium()
    _, dom, _ = chromium(exe, ["--virtual-time-budget=30000", "--dump-dom",
                               "file://" + os.path.abspath(index) + "?selftest"])
    attrs, lines = status_of(dom)
    failed = int(attrs.get("data-failed", "0")) if attrs else 0
    errors = int(attrs.get("data-errors", "0")) if attrs else 0
    print(f"negative control: {failed} failed images, {errors} script errors recorded "
          f"(1 and 1 expected)")
    shutil.rmtree(broken, ignore_errors=True)
    if failed >= 1 and errors >= 1 and gone in lines:
        print("PASS (the check sees a broken page)")
        return 0
    print("FAIL: the check does not see a missing image or a script error")
    return 1


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    mode = argv[1]
    if mode == "check" and len(argv) == 6:
        return check(argv[2], argv[3], int(argv[4]), int(argv[5]))
    if mode in ("make-validate", "make-report") and len(argv) in (6, 7):
        if not find_chromium():
            return check("", "", 0, 0)  # says why it skips
        out, screenshot = argv[4], argv[5]
        shutil.rmtree(out, ignore_errors=True)
        if mode == "make-validate":
            r = subprocess.run([argv[2], "validate", argv[3], "--html", out],
                               capture_output=True, text=True)
            print(r.stdout + r.stderr)
            if r.returncode not in (0, 1):
                print(f"FAIL: dropref validate exited {r.returncode}")
                return 1
            # the page test's suite: 3 cases, 2 of which run (6 images, 2 flips)
            code = check(os.path.join(out, "index.html"), screenshot, 6, 2)
            return code if code != 0 else negative_control(out)
        # the report runs with the interpreter its #! line names (Debian's)
        with open(argv[2]) as f:
            python = f.readline()[2:].strip().split()[0]
        for module in ("numpy", "matplotlib"):
            probe = subprocess.run([python, "-c", f"import {module}"], capture_output=True)
            if probe.returncode != 0:
                print(f"SKIP: {python} has no {module} (Debian: python3-{module}; "
                      f".ci/install-deps installs it)")
                return SKIP
        r = subprocess.run([argv[2], "--tiny", "-o", out, "--build", argv[3]],
                           capture_output=True, text=True)
        print(r.stdout + r.stderr[-4000:])
        if r.returncode != 0:
            print(f"FAIL: bench/report --tiny exited {r.returncode}")
            return 1
        # every section with a plot or a comparison: at least 20 images, 8 flips
        code = check(os.path.join(out, "index.html"), screenshot, 20, 8)
        if len(argv) == 7:
            # the 15 plots of a report whose GL sections ran
            r = subprocess.run([sys.executable, argv[6], "report", out, "15"],
                               capture_output=True, text=True)
            print(r.stdout + r.stderr[-2000:])
            if r.returncode != 0:
                print("FAIL: the report's plots do not keep to their data")
                code = code or 1
        return code
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
