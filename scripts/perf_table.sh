#!/usr/bin/env bash
# The README's performance table: bolt scale on one member per row, one member at a time
# (--jobs 1), medians of three runs, printed as a Markdown table.
#
# usage: scripts/perf_table.sh [OUT_DIR]        (default: a temporary directory)
#
# Uses the release binary (BOLT, default target/release/bolt; built if missing). States, edges
# and diagram nodes are exact; seconds and memory depend on the machine and its load, so the
# script prints the CPU, the core count and the load average under the table. Takes a few
# minutes on a 2-core machine (counting the edges of the largest members costs more than their
# translation). Not run by CI.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BOLT="${BOLT:-$here/target/release/bolt}"
[ -x "$BOLT" ] || (cd "$here" && cargo build --release --bin bolt)
out="${1:-$(mktemp -d)}"
mkdir -p "$out"

# family:members
rows="nested_until:24 xn:128 sapientino:128 breakout_r2:128 breakout_ev_r2:80 gf_resp:14,16 conj_f:16,18 nth_last:16,20"
for row in $rows; do
  fam="${row%%:*}"; sizes="${row#*:}"
  "$BOLT" scale "$fam" --n "$sizes" --jobs 1 --repeat 3 --timeout 0 --out "$out/$fam" > /dev/null
done

echo "| family | n | states | diagram nodes | edges | seconds (median of 3) | peak memory (MiB) |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for row in $rows; do
  fam="${row%%:*}"
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["status"] == "ok" {
      edges = $c["edges"] == "" ? "—" : $c["edges"]
      printf "| %s | %s | %s | %s | %s | %s | %.0f |\n", $c["subject"], $c["n"], $c["states"],
        $c["diagram_nodes"], edges, $c["total_s"], $c["peak_rss_kib"] / 1024 }
    $c["status"] != "ok" { printf "| %s | %s | %s | | | | |\n", $c["subject"], $c["n"], $c["status"] }' \
    "$out/$fam/scale.csv"
done
echo
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg)"
