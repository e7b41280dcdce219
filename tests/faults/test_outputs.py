#!/usr/bin/env python3
"""Outputs in a hostile environment: special files are written in place (never replaced),
symbolic links keep pointing at their file, names near NAME_MAX work, "-" is standard output,
signals remove the temporary files and leave no mixed --vtu directory, and the temporary files
of a killed run are removed by the next run that writes the same target.
usage: test_outputs.py MAGFOLD SOURCE_DIR WORKDIR"""
import os
import random
import re
import signal
import stat
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import clitest  # noqa: E402

T = clitest.Harness(sys.argv)
check, run, work = T.check, T.run, T.work
acc4 = os.path.join(T.src, "patterns", "accordion4.xml")
miura = os.path.join(T.src, "patterns", "miura-sheet.xml")
SIM = ["simulate", acc4, "--field", "0:20:10"]


def temps(d):
    return sorted(f for f in os.listdir(d) if ".tmp." in f)


# 1. a device: written to, not replaced (as root a rename would replace the system's /dev/null)
rc, so, se = run(*SIM, "-o", "/dev/null")
st = os.stat("/dev/null")
check(rc == 0 and stat.S_ISCHR(st.st_mode), f"-o /dev/null: exit 0 and /dev/null still a character device ({rc}: {se})")

# 2. a FIFO: the reader gets the CSV, the FIFO stays a FIFO
fifo = os.path.join(work, "pipe.csv")
if os.path.exists(fifo):
    os.unlink(fifo)
os.mkfifo(fifo)
got = {}


def reader():
    with open(fifo) as f:
        got["text"] = f.read()


th = threading.Thread(target=reader)
th.start()
rc, so, se = run(*SIM, "-o", fifo, timeout=60)
th.join(10)
check(rc == 0 and stat.S_ISFIFO(os.stat(fifo).st_mode), f"-o FIFO: exit 0 and still a FIFO ({rc}: {se})")
check(got.get("text", "").count("\n") == 5 and "B_mT" in got.get("text", ""), f"the FIFO's reader got the CSV ({got.get('text', '')[:80]!r})")

# 3. /dev/stdout with standard output redirected to a file: that file gets the data, same inode
dest = os.path.join(work, "redirected.txt")
with open(dest, "w") as f:
    ino = os.fstat(f.fileno()).st_ino
    p = subprocess.run([T.magfold, *SIM, "-o", "/dev/stdout"], stdout=f, stderr=subprocess.PIPE, text=True, cwd=work)
check(p.returncode == 0 and os.stat(dest).st_ino == ino, f"-o /dev/stdout: exit 0 and the redirected file kept ({p.stderr})")
with open(dest) as f:
    check("B_mT,fold1_deg" in f.read(), "the redirected file holds the CSV")

# 4. "-": the data alone on standard output, the messages on standard error
rc, so, se = run(*SIM, "-o", "-")
lines = so.splitlines()
check(rc == 0 and lines[0].startswith("# magfold simulate") and lines[1].startswith("B_mT,") and len(lines) == 5,
      f"-o -: standard output is exactly the CSV ({so[:120]!r})")
check("wrote -" in se and "B [mT]" in se, f"-o -: the table and 'wrote' on standard error ({se[:80]!r})")

# 5. a symbolic link to a regular file: the file is replaced, the link stays
real = os.path.join(work, "real.csv")
link = os.path.join(work, "link.csv")
for pth in (real, link):
    if os.path.lexists(pth):
        os.unlink(pth)
with open(real, "w") as f:
    f.write("old\n")
os.symlink("real.csv", link)
rc, so, se = run(*SIM, "-o", link)
check(rc == 0 and os.path.islink(link) and os.readlink(link) == "real.csv", f"-o LINK: the link stays a link ({rc}: {se})")
with open(real) as f:
    check(f.read().count("\n") == 5, "-o LINK: its file has the new CSV (a comment, the header, 3 rows)")
check(temps(work) == [], f"no temporary files ({temps(work)})")

# 6. names up to NAME_MAX (255 bytes): the temporary name must not exceed it
for n in (245, 250, 255):
    name = "x" * (n - 4) + ".csv"
    rc, so, se = run(*SIM, "-o", name)
    check(rc == 0 and os.path.getsize(os.path.join(work, name)) > 0, f"a {n}-byte file name is written ({rc}: {se.strip()})")
    if os.path.exists(os.path.join(work, name)):
        os.unlink(os.path.join(work, name))
check(temps(work) == [], f"no temporary files after long names ({temps(work)})")

# 7. stale temporary files of a killed run go; those of a running process stay
dead = subprocess.Popen(["true"])
dead.wait()
stale = os.path.join(work, f"out.csv.tmp.{dead.pid}.AbC123")
live = os.path.join(work, f"out.csv.tmp.{os.getpid()}.XyZ789")
stale_dir = os.path.join(work, f"vtu.tmp.{dead.pid}.QwE456")
for pth in (stale, live):
    with open(pth, "w") as f:
        f.write("partial")
os.makedirs(stale_dir, exist_ok=True)
with open(os.path.join(stale_dir, "step_0000.vtu"), "w") as f:
    f.write("partial")
rc, so, se = run(*SIM, "-o", "out.csv")
rc2, so, se2 = run("simulate", miura, "--field", "0:20:10", "--vtu", "vtu")
check(rc == 0 and not os.path.exists(stale), f"a dead run's temporary file is removed by the next write of its target ({rc}: {se})")
check(rc2 == 0 and not os.path.exists(stale_dir), f"a dead run's temporary directory is removed too ({rc2}: {se2})")
check(os.path.exists(live), "a running process's temporary file is left alone")
os.unlink(live)


# 8. --vtu as one set: a shorter run leaves no steps of a longer one
def vtu_state(d):
    if not os.path.isdir(d):
        return None
    with open(os.path.join(d, "steps.pvd")) as f:
        listed = re.findall(r'file="([^"]+)"', f.read())
    steps = sorted(f for f in os.listdir(d) if f.endswith(".vtu"))
    return listed, steps


rc, so, se = run("simulate", miura, "--field", "0:100:10", "--vtu", "vtu")
rc, so, se = run("simulate", miura, "--field", "0:100:50", "--vtu", "vtu")
listed, steps = vtu_state(os.path.join(work, "vtu"))
check(rc == 0 and sorted(listed) == steps and len(steps) == 3, f"a 3-step run replaces an 11-step set whole ({len(steps)} steps, {len(listed)} listed)")

# 9. signals at random moments: exit 130/143 with "interrupted", no temporary files, and the
# --vtu directory either the old set or the new one, whole
rng = random.Random(22)
counts = {"interrupted": 0, "finished": 0, "before main": 0}
t0 = time.monotonic()
run("simulate", miura, "--field", "0:100:5", "--vtu", "sig", "-o", "sig.csv", "--plot", "sig.png")
duration = time.monotonic() - t0
for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
    for k in range(20):
        rc, so, se = run("simulate", miura, "--field", "0:100:10", "--vtu", "sig", "-o", "sig.csv", "--plot", "sig.png")
        check(rc == 0, f"the full set before trial {k} ({se.strip()})")
        p = subprocess.Popen([T.magfold, "simulate", miura, "--field", "0:100:5", "--vtu", "sig", "-o", "sig.csv",
                              "--plot", "sig.png"], cwd=work, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        time.sleep(rng.uniform(0.0, duration))
        p.send_signal(sig)
        _, err = p.communicate(timeout=60)
        if p.returncode == 0:
            counts["finished"] += 1
        elif p.returncode == -sig:   # before main() installed its handler: loading, nothing written yet
            counts["before main"] += 1
        else:
            counts["interrupted"] += 1
            check(p.returncode == code and "interrupted" in err, f"{sig.name} trial {k}: exit {code} saying interrupted (got {p.returncode}: {err.strip()})")
        check(temps(work) == [], f"{sig.name} trial {k}: no temporary files ({temps(work)})")
        st = vtu_state(os.path.join(work, "sig"))
        check(st is not None and sorted(st[0]) == st[1] and len(st[1]) in (11, 21),
              f"{sig.name} trial {k}: the --vtu set is whole, old (11) or new (21) ({None if st is None else (len(st[0]), len(st[1]))})")
print(f"signal trials: {counts['interrupted']} interrupted, {counts['finished']} finished before the signal, "
      f"{counts['before main']} killed while loading (default action, nothing written)")
check(counts["interrupted"] >= 10, "most signal trials interrupted a running magfold")

sys.exit(T.done())
