/* A flood-fill mms mouse, written for the tests of `mousetwin mms`.
 *
 * Trip 1: from the start to the centre, one cell per move, flooding the
 * walls it has seen (unknown sides open). Trip 2: back to the start.
 * Trip 3: to the centre again, straights as `moveForward N`. It keeps its
 * own tally of mms's statistics (the rules of mms's source: distance in
 * half-steps, effective distance 2N/2 + 1 past 2 half-steps, a run from
 * the start cell to the centre) and, before it exits, writes its tally
 * and the host's `getStat` answers to its log (stderr), one line each:
 *   tally NAME VALUE
 *   stat NAME VALUE
 * It checks `wasReset` before each move and starts over after a reset.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX 32
static int W, H;
/* walls[x][y] bit d (0 n, 1 e, 2 s, 3 w): a wall; known[x][y] bit d: seen */
static int walls[MAX][MAX], known[MAX][MAX], dist[MAX][MAX];
static int x, y, dir; /* dir 0 n, 1 e, 2 s, 3 w */
static const int DX[4] = {0, 1, 0, -1}, DY[4] = {1, 0, -1, 0};

/* the tally of mms's statistics */
static double total_dist, total_eff, total_turns;
static double cur_dist, cur_eff, cur_turns;
static double best_dist = -1, best_eff = -1, best_turns = -1;
static int started, solved;
static double penalty;

static char reply[256];

static const char *ask(const char *cmd) {
    printf("%s\n", cmd);
    fflush(stdout);
    if (!fgets(reply, sizeof reply, stdin)) {
        fprintf(stderr, "no reply to %s\n", cmd);
        exit(2);
    }
    reply[strcspn(reply, "\r\n")] = 0;
    return reply;
}

static void say(const char *cmd) {
    printf("%s\n", cmd);
    fflush(stdout);
}

static int centre(int cx, int cy) {
    return (cx == (W - 1) / 2 || cx == W / 2) && (cy == (H - 1) / 2 || cy == H / 2);
}

static void set_wall(int cx, int cy, int d, int wall) {
    int nx = cx + DX[d], ny = cy + DY[d], o = (d + 2) % 4;
    known[cx][cy] |= 1 << d;
    if (wall) walls[cx][cy] |= 1 << d;
    if (nx >= 0 && ny >= 0 && nx < W && ny < H) {
        known[nx][ny] |= 1 << o;
        if (wall) walls[nx][ny] |= 1 << o;
    }
    if (wall) {
        char buf[64];
        snprintf(buf, sizeof buf, "setWall %d %d %c", cx, cy, "nesw"[d]);
        say(buf);
    }
}

/* Breadth-first distances to the goal (the centre, or the start). */
static void flood(int to_start) {
    static int qx[MAX * MAX], qy[MAX * MAX];
    int head = 0, tail = 0;
    for (int i = 0; i < W; i++)
        for (int j = 0; j < H; j++) {
            dist[i][j] = -1;
            if (to_start ? (i == 0 && j == 0) : centre(i, j)) {
                dist[i][j] = 0;
                qx[tail] = i;
                qy[tail++] = j;
            }
        }
    while (head < tail) {
        int cx = qx[head], cy = qy[head++];
        for (int d = 0; d < 4; d++) {
            int nx = cx + DX[d], ny = cy + DY[d];
            if (walls[cx][cy] & (1 << d)) continue;
            if (nx < 0 || ny < 0 || nx >= W || ny >= H || dist[nx][ny] >= 0) continue;
            dist[nx][ny] = dist[cx][cy] + 1;
            qx[tail] = nx;
            qy[tail++] = ny;
        }
    }
}

static void turn_to(int d) {
    int r = (d - dir + 4) % 4;
    const char *t[4] = {0, "turnRight", "turnRight", "turnLeft"};
    for (int k = 0; k < (r == 2 ? 2 : (r ? 1 : 0)); k++) {
        if (strcmp(ask(t[r]), "ack")) exit(3);
        total_turns++;
        if (started) cur_turns++;
    }
    dir = d;
}

static double effective(int half_steps) {
    return half_steps > 2 ? half_steps / 2.0 + 1 : half_steps;
}

/* moveForward n; returns 1 on ack */
static int forward(int n) {
    char buf[32];
    if (x == 0 && y == 0) {
        started = 1;
        cur_dist = cur_turns = 0;
        cur_eff = penalty;
        total_eff += penalty;
        penalty = 0;
    }
    snprintf(buf, sizeof buf, "moveForward %d", n);
    int ok = strcmp(ask(buf), "ack") == 0;
    total_dist += 2 * n;
    total_eff += effective(2 * n);
    if (started) {
        cur_dist += 2 * n;
        cur_eff += effective(2 * n);
    }
    if (!ok) return 0;
    x += DX[dir] * n;
    y += DY[dir] * n;
    if (centre(x, y)) {
        if (started) {
            double c = cur_turns + cur_eff;
            if (best_turns < 0 || c < best_turns + best_eff) {
                best_turns = cur_turns;
                best_dist = cur_dist;
                best_eff = cur_eff;
            }
        }
        started = 0;
        solved = 1;
    } else if (x == 0 && y == 0) {
        started = 0;
    }
    return 1;
}

static void sense(void) {
    static const char *q[3] = {"wallLeft", "wallFront", "wallRight"};
    static const int rel[3] = {3, 0, 1};
    for (int k = 0; k < 3; k++) {
        int d = (dir + rel[k]) % 4;
        set_wall(x, y, d, strcmp(ask(q[k]), "true") == 0);
    }
}

/* One trip; returns 0 after a reset. `straights`: drive known straights whole. */
static int trip(int to_start, int straights, int limit) {
    for (int moves = 0; moves < limit; moves++) {
        if (strcmp(ask("wasReset"), "true") == 0) {
            fprintf(stderr, "reset acknowledged at (%d, %d)\n", x, y);
            ask("ackReset");
            x = y = dir = 0;
            started = 0;
            penalty = 15;
            return 0;
        }
        if (to_start ? (x == 0 && y == 0) : centre(x, y)) return 1;
        sense();
        flood(to_start);
        if (dist[x][y] < 0) {
            fprintf(stderr, "no path\n");
            exit(4);
        }
        int best = -1;
        const int order[4] = {0, 1, 3, 2};
        for (int k = 0; k < 4; k++) {
            int d = (dir + order[k]) % 4, nx = x + DX[d], ny = y + DY[d];
            if (walls[x][y] & (1 << d)) continue;
            if (dist[nx][ny] == dist[x][y] - 1) {
                best = d;
                break;
            }
        }
        turn_to(best);
        int n = 1;
        /* ahead through sides known open, each cell a step nearer */
        while (straights) {
            int cx = x + DX[dir] * (n - 1), cy = y + DY[dir] * (n - 1);
            int nx = cx + DX[dir], ny = cy + DY[dir];
            int mx = nx + DX[dir], my = ny + DY[dir];
            if (!(known[nx][ny] & (1 << dir)) || (walls[nx][ny] & (1 << dir))) break;
            if (mx < 0 || my < 0 || mx >= W || my >= H) break;
            if (dist[mx][my] != dist[nx][ny] - 1) break;
            n++;
        }
        if (!forward(n)) {
            fprintf(stderr, "crash at (%d, %d)\n", x, y);
            return 1;
        }
    }
    fprintf(stderr, "gave up\n");
    exit(5);
}

int main(void) {
    W = atoi(ask("mazeWidth"));
    H = atoi(ask("mazeHeight"));
    if (W < 1 || H < 1 || W > MAX || H > MAX) return 1;
    int limit = 20 * W * H;
    int trips = 0;
    while (trips < 3) {
        int done = trip(trips == 1, trips == 2, limit);
        trips = done ? trips + 1 : 0;
    }
    const char *names[10] = {"total-distance", "total-effective-distance", "total-turns",
        "current-run-distance", "current-run-effective-distance", "current-run-turns",
        "best-run-distance", "best-run-effective-distance", "best-run-turns", "score"};
    double score = solved ? best_turns + best_eff + 0.1 * (total_eff + total_turns) : 2000;
    double tally[10] = {total_dist, total_eff, total_turns, cur_dist, cur_eff, cur_turns,
        best_dist, best_eff, best_turns, score};
    for (int k = 0; k < 10; k++) {
        char buf[64];
        snprintf(buf, sizeof buf, "getStat %s", names[k]);
        fprintf(stderr, "tally %s %g\n", names[k], tally[k]);
        fprintf(stderr, "stat %s %s\n", names[k], ask(buf));
    }
    return 0;
}
