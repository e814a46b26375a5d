#!/usr/bin/env bash
# Regenerates the figures the README reports: every algorithm over the
# shared classic mazes (thesis tables 3.5–3.7 and more) and the brain's
# host time per full search. Usage: tools/report.sh [MAZE_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-../shared/mazes/classic}
cargo build --release -p mousetwin
bin=target/release/mousetwin
echo "## compare ($dir)"
"$bin" compare "$dir" | sed -n '/^summary/,$p'
echo
echo "## bench"
"$bin" bench search "$dir"
