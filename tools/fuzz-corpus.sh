#!/usr/bin/env bash
# Seeds the fuzz corpora (tests/fuzz/corpus/<target>/, git-ignored) from the
# shared competition mazes in ../shared (never copied into the repository)
# and from the project's own scenes, robots and mazes.
set -euo pipefail
cd "$(dirname "$0")/.."
shared=../shared/mazes
corpus=tests/fuzz/corpus
mkdir -p "$corpus"/{maze_text,maze_kerikun,maze_map,maze_num,scene,robot}
cp scenes/mazes/*.txt "$corpus/maze_text/"
cp scenes/*.ron "$corpus/scene/"
cp scenes/robots/*.ron "$corpus/robot/"
if [ -d "$shared" ]; then
  for set in classic halfsize training; do
    for f in "$shared/$set"/*.txt; do cp "$f" "$corpus/maze_text/$set-$(basename "$f")"; done
  done
  cp "$shared"/kerikun/*.maze "$corpus/maze_kerikun/"
else
  echo "notice: $shared is absent; the maze corpora hold only the project's own mazes" >&2
fi
# The mms formats have no shared files: a 2 × 2 maze in each.
printf '+---+---+\n|       |\n+   +---+\n|       |\n+---+---+\n' > "$corpus/maze_map/two.map"
printf '0 0 0 0 1 1\n0 1 1 0 0 1\n1 0 1 1 1 0\n1 1 1 1 1 0\n' > "$corpus/maze_num/two.num"
for t in "$corpus"/*; do echo "$(basename "$t"): $(ls "$t" | wc -l) seeds"; done
