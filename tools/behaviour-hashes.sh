#!/usr/bin/env bash
# The fingerprints of the twin's behaviour: SHA-256 of the default and the
# faulty-board scenes' MCAP logs, of the physics batch's JSON lines over a
# fixed 40-maze sample of ../shared/mazes/classic (every 10th file of the
# sorted list from the 5th; lines sorted, as threads finish in any order),
# and of `mousetwin compare ../shared/mazes/classic --format json`.
# A change that should not alter behaviour (a redesign) leaves all four
# unchanged. Usage: tools/behaviour-hashes.sh [MOUSETWIN] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/release/mousetwin}
out=${2:-target/behaviour}
classic=../shared/mazes/classic
mkdir -p "$out/sample"
rm -f "$out"/sample/*
ls "$classic" | sort | awk 'NR % 10 == 5' | head -40 | while read -r f; do
  ln -s "$(realpath "$classic/$f")" "$out/sample/$f"
done
"$bin" run scenes/default.ron --mcap "$out/default.mcap" > /dev/null || true
"$bin" run scenes/faulty-board.ron --mcap "$out/faulty.mcap" > /dev/null || true
"$bin" batch "$out/sample" --jobs 2 --output "$out/batch.raw" 2> /dev/null || true
sort "$out/batch.raw" > "$out/batch.jsonl"
"$bin" compare "$classic" --format json > "$out/compare.json" 2> /dev/null || true
cd "$out"
sha256sum default.mcap faulty.mcap batch.jsonl compare.json
