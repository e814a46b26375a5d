#!/usr/bin/env python3
"""A left-hand wall follower mms mouse, written for the tests of
`mousetwin mms`. It keeps to the left wall until it stands in the maze's
centre, colouring the cells it passes, and exits (status 1 if it gives up
after 20 moves per cell)."""
import sys


def ask(cmd):
    print(cmd, flush=True)
    reply = sys.stdin.readline()
    if not reply:
        sys.exit(2)
    return reply.strip()


def main():
    w, h = int(ask("mazeWidth")), int(ask("mazeHeight"))
    x, y, d = 0, 0, 0  # d: 0 north, 1 east, 2 south, 3 west
    step = [(0, 1), (1, 0), (0, -1), (-1, 0)]

    def centre(cx, cy):
        return cx in ((w - 1) // 2, w // 2) and cy in ((h - 1) // 2, h // 2)

    for _ in range(20 * w * h):
        if centre(x, y):
            print("wall follower: in the centre", file=sys.stderr)
            return 0
        print(f"setColor {x} {y} c", flush=True)
        if ask("wallLeft") == "false":
            ask("turnLeft")
            d = (d + 3) % 4
        else:
            while ask("wallFront") == "true":
                ask("turnRight")
                d = (d + 1) % 4
        if ask("moveForward") != "ack":
            print("wall follower: crashed", file=sys.stderr)
            return 3
        x, y = x + step[d][0], y + step[d][1]
    print("wall follower: gave up", file=sys.stderr)
    return 1


sys.exit(main())
