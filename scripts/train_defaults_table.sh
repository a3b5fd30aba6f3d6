#!/usr/bin/env bash
# The table "What `bolt train ENV` does by default" of docs/environments.md: every environment
# trained with its defaults on seeds 0-9, one seed at a time, each printing its summary (goal
# reached, env steps and seconds to the goal per seed, medians and ranges).
#
# usage: scripts/train_defaults_table.sh [OUT_DIR]     (default: a temporary directory)
#
# Uses the release binary (BOLT, default target/release/bolt; built if missing). Env steps are
# exact for a seed; seconds depend on the machine and its load. A few minutes on one core
# (Minecraft and Breakout take most of it). Not run by CI.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BOLT="${BOLT:-$here/target/release/bolt}"
[ -x "$BOLT" ] || (cd "$here" && cargo build --release --bin bolt)
out="${1:-$(mktemp -d)}"
for env in gridworld sapientino cocktail minecraft breakout; do
  echo "== $env"
  "$BOLT" train "$env" --seeds 10 --jobs 1 --out "$out/$env"
done
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg)"
