#!/usr/bin/env python3
"""A scripted mms mouse for the protocol tests of `mousetwin mms`.

    scripted.py REPLIES_FILE [BEHAVIOUR] < commands on argv...

Sends each line of the environment variable MOUSE_SCRIPT (one command per
line); after a command that has a reply it reads one line. It writes the
replies, one per line, to REPLIES_FILE, then behaves as BEHAVIOUR says:
  exit        exit with status 0 (the default)
  silent      read nothing and say nothing, forever
  flood       write annotation lines forever
  long-line   write one line of a megabyte, no newline
  close-out   close its standard output and go on living
  close-in    close its standard input, then ask for the width
  segfault    die of SIGSEGV
With MOUSE_HANG_IF_WIDTH set, a mouse whose script begins with `mazeWidth`,
answered with that number, stays silent instead.
A line that begins with "~" is sent without it and no reply is waited for
(a line mms drops)."""
import os
import signal
import sys
import time

NO_REPLY = ("setWall", "clearWall", "setColor", "clearColor", "clearAllColor",
            "setText", "clearText", "clearAllText")


def main():
    out, behaviour = sys.argv[1], (sys.argv[2] if len(sys.argv) > 2 else "exit")
    replies = []
    for line in os.environ.get("MOUSE_SCRIPT", "").split("\n"):
        if line.startswith("~"):
            print(line[1:], flush=True)
            continue
        print(line, flush=True)
        if not line.startswith(NO_REPLY):
            replies.append(sys.stdin.readline().rstrip("\n"))
    with open(out, "w") as f:
        f.write("\n".join(replies) + "\n")
    script = os.environ.get("MOUSE_SCRIPT", "").split("\n")
    hang = os.environ.get("MOUSE_HANG_IF_WIDTH")
    if hang and script[0] == "mazeWidth" and replies and replies[0] == hang:
        behaviour = "silent"
    if behaviour == "silent":
        while True:
            time.sleep(1)
    elif behaviour == "flood":
        while True:
            print("setColor 0 0 r", flush=True)
    elif behaviour == "long-line":
        sys.stdout.write("x" * (1 << 20))
        sys.stdout.flush()
        time.sleep(30)
    elif behaviour == "close-out":
        os.close(1)
        time.sleep(30)
    elif behaviour == "close-in":
        os.close(0)
        time.sleep(0.2)
        print("mazeWidth", flush=True)
        time.sleep(30)
    elif behaviour == "segfault":
        os.kill(os.getpid(), signal.SIGSEGV)
    return 0


sys.exit(main())
