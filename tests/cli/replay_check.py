#!/usr/bin/env python3
"""replay_check.py COSIM REPLAY SOURCE_DIR WORK: the replay page in real headless Chromium (Debian's), no network.

A short dmc-cosim run writes replay.html; Chromium opens it with #selftest (the page renders, reads its own
pixels and writes what it saw into <pre id="status">, which --dump-dom prints) and the checks are made here:
  * the page loads with no JavaScript error (its status, and Chromium's console on stderr);
  * the canvas is not blank: pixels that the robot changes against the same scene without it;
  * moving the slider (frame 0 -> the last) changes the rendered image;
  * the pose: the pixel centroid of a marker the page draws at the root body, as the page posed it, lies
    within PIXEL_TOL of the logged root position (log.csv) projected with the camera the page reports --
    and a deliberately wrong pose (#selftest&pose_error=0.05: 5 cm added to the root) fails that check;
  * bad input: a folder without log.csv, a log of another robot, a truncated log: dmc-replay exits 1 naming
    the file and writes no page;
  * a snapshot strip renders to a PNG that is not blank.
Prints "replay OK" when all hold.
"""
import csv
import html
import json
import os
import re
import shutil
import subprocess
import sys
import time

PIXEL_TOL = 2.0  # px; measured: 0.1 px, and a 5 cm pose error is 6 px
CHROMIUM = os.environ.get("DMC_CHROMIUM", "chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--use-gl=angle", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--enable-logging=stderr", "--v=0", "--window-size=1000,760",
         # no network: every request but file:// fails, so a page needing a CDN would show it
         "--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=127.0.0.1:9", "--virtual-time-budget=20000"]


def page_status(page, fragment):
    """Chromium's --dump-dom of page#fragment: the page's status JSON and the console lines."""
    p = subprocess.run([CHROMIUM] + FLAGS + ["--dump-dom", "file://%s#%s" % (os.path.abspath(page), fragment)],
                       capture_output=True, text=True, timeout=120)
    m = re.search(r'<pre id="status">(.*?)</pre>', p.stdout, re.S)
    if not m:
        sys.exit("replay_check: no status element in the page's DOM (chromium exit %d): %s" % (p.returncode, p.stderr[-2000:]))
    console = [l for l in p.stderr.splitlines() if ":CONSOLE" in l]
    return json.loads(html.unescape(m.group(1))), console


def logged_root(log, t):
    with open(log, newline="") as f:
        r = csv.DictReader(f)
        row = min(r, key=lambda row: abs(float(row["t_s"]) - t))
    return [float(row["root_%s_m" % a]) for a in "xyz"]


def project(s, p):
    """Pixel (from the top left) of world point p with the page's camera (three.js: column-major)."""
    V, P = s["view"], s["projection"]
    mul = lambda M, v: [sum(M[c * 4 + r] * v[c] for c in range(4)) for r in range(4)]
    clip = mul(P, mul(V, [p[0] + s["offset"][0], p[1] + s["offset"][1], p[2] + s["offset"][2], 1.0]))
    w, h = s["canvas"]
    return [(clip[0] / clip[3] + 1) / 2 * w, (1 - clip[1] / clip[3]) / 2 * h]


def pose_error_px(s, log):
    if not s.get("marker", {}).get("n"):
        return float("inf")
    want = project(s, logged_root(log, s["t"]))
    return ((s["marker"]["x"] - want[0]) ** 2 + (s["marker"]["y"] - want[1]) ** 2) ** 0.5


def check_page(run):
    s, console = page_status(os.path.join(run, "replay.html"), "selftest")
    errors = [l for l in console if "Uncaught" in l or "dmc-replay error" in l]
    assert s["ok"] and not s["errors"] and not errors, ("JavaScript errors", s["errors"], errors)
    assert s["robot_pixels"] > 3000, ("blank canvas: the robot changes %d pixels" % s["robot_pixels"])
    assert s["hash_first"] != s["hash_last"] and s["slider_changed_pixels"] > 50, \
        ("the slider does not change the image", s["slider_changed_pixels"])
    err = pose_error_px(s, os.path.join(run, "log.csv"))
    assert err <= PIXEL_TOL, ("rendered root %.1f px from the logged one" % err, s["marker"])
    print("page: %d frames, %d visuals, robot %d px, slider changes %d px, root marker %.2f px from the log" %
          (s["frames"], s["visuals"], s["robot_pixels"], s["slider_changed_pixels"], err))
    # The pose check must be able to fail: 5 cm off along x.
    bad, _ = page_status(os.path.join(run, "replay.html"), "selftest&pose_error=0.05")
    bad_err = pose_error_px(bad, os.path.join(run, "log.csv"))
    assert bad_err > PIXEL_TOL, ("a 5 cm pose error passes the pose check", bad_err)
    print("negative control: a 5 cm root error is %.1f px off: rejected" % bad_err)


def expect_rejected(replay, run, what, needle):
    out = os.path.join(run, "replay.html")
    if os.path.exists(out):
        os.remove(out)
    p = subprocess.run([replay, run], capture_output=True, text=True)
    assert p.returncode == 1 and needle in p.stderr, (what, p.returncode, p.stderr)
    assert not os.path.exists(out), (what, "a page was written")
    print("%s: rejected: %s" % (what, p.stderr.strip()))


def check_bad_input(replay, run, work):
    empty = os.path.join(work, "no_log")
    os.makedirs(empty, exist_ok=True)
    shutil.copy(os.path.join(run, "scenario.yaml"), empty)
    expect_rejected(replay, empty, "no log.csv", os.path.join(empty, "log.csv"))
    other = os.path.join(work, "other_robot")
    shutil.copytree(run, other, dirs_exist_ok=True)
    with open(os.path.join(run, "log.csv")) as f:
        header, rest = f.readline(), f.read()
    # Another robot's joints: the first joint renamed as another robot would name it.
    joint = re.search(r"([A-Za-z0-9_]+)_q_true_rad", header).group(1)
    with open(os.path.join(other, "log.csv"), "w") as f:
        f.write(header.replace(joint + "_", "OTHER_ROBOT_JOINT_") + rest)
    expect_rejected(replay, other, "log of another robot", os.path.join(other, "log.csv") + ": not a log of robot")
    cut = os.path.join(work, "truncated")
    shutil.copytree(run, cut, dirs_exist_ok=True)
    with open(os.path.join(run, "log.csv")) as f:
        text = f.read()
    with open(os.path.join(cut, "log.csv"), "w") as f:
        f.write(text[:-25])  # the last line cut mid-row
    expect_rejected(replay, cut, "truncated log", os.path.join(cut, "log.csv") + ": line")
    check_bad_values(replay, run, work)


def edited_log(run, work, name, edit):
    """A copy of the run whose log.csv rows (a list of lists of fields, header first) went through edit."""
    d = os.path.join(work, name)
    shutil.copytree(run, d, dirs_exist_ok=True)
    with open(os.path.join(run, "log.csv")) as f:
        rows = [line.rstrip("\n").split(",") for line in f]
    edit(rows)
    with open(os.path.join(d, "log.csv"), "w") as f:
        f.write("".join(",".join(r) + "\n" for r in rows))
    return d


def check_bad_values(replay, run, work):
    """A time going back on a later line, a field that is not a number, a NaN pose (in a row the page keeps):
    errors naming the line and column. A second time a hair above the first (the frame stride was once cast from 1/(1e-30 fps)
    to size_t, an endless loop) loads within the timeout."""
    def back(rows):
        rows[6][0] = rows[2][0]
    expect_rejected(replay, edited_log(run, work, "time_back", back), "time going back", "line 7: the time column does not increase")

    def column(rows, name, value, line):
        rows[line - 1][rows[0].index(name)] = value
    # The first and the last row are always among the frames the page keeps.
    d = edited_log(run, work, "garbage", lambda rows: column(rows, "root_z_m", "garbage", 2))
    expect_rejected(replay, d, "a field that is not a number", "line 2, column 'root_z_m': not a number")
    with open(os.path.join(run, "log.csv")) as f:
        lines = sum(1 for _ in f)
    d = edited_log(run, work, "nan_pose", lambda rows: column(rows, "root_qw", "nan", lines))
    expect_rejected(replay, d, "a NaN pose", "line %d, column 'root_qw': not finite" % lines)
    d = edited_log(run, work, "tiny_step", lambda rows: column(rows, "t_s", "1e-30", 3))
    p = subprocess.run([replay, d], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, ("a tiny first step", p.returncode, p.stderr)
    print("a first step of 1e-30 s: the page is written")


def check_snapshots(replay, run, work):
    import matplotlib.image
    png = os.path.join(work, "strip.png")
    subprocess.run([replay, run, "--snapshots", "0.1:first,0.4:second", "--tile", "300x400", "--out", png], check=True)
    img = matplotlib.image.imread(png)
    assert img.shape[1] == 600 and img.shape[0] == 464, img.shape
    ink = (img[:, :, :3].sum(axis=2) < 2.4).sum()  # anything clearly darker than the near-white background
    assert ink > 5000, ("a blank snapshot strip", ink)
    print("snapshots: %s %dx%d, %d non-background px" % (png, img.shape[1], img.shape[0], ink))


def main(argv):
    cosim, replay, src, work = argv
    start = time.time()
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run = os.path.join(work, "run")
    # The push scenario from 2.45 s would take too long; the default scenario's first 0.6 s moves enough
    # (the robot settles onto the table) for the slider check, and every page element is drawn.
    subprocess.run([cosim, os.path.join(src, "scenarios", "sitting_push.yaml"), "--duration", "0.6", "--out", run],
                   check=True, stdout=subprocess.DEVNULL)
    assert os.path.getsize(os.path.join(run, "replay.html")) > 500000, "dmc-cosim wrote no replay page"
    check_page(run)
    check_bad_input(replay, run, work)
    check_snapshots(replay, run, work)
    print("replay OK (%.1f s)" % (time.time() - start))


if __name__ == "__main__":
    main(sys.argv[1:])
