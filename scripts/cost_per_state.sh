#!/usr/bin/env bash
# The "Cost per state" table of docs/scaling.md: bolt scale at a small and a large member of
# every family (--jobs 1, medians of three runs), total_s divided by the minimal states, and the
# ratio of the large member's cost per state to the small one's, printed as a Markdown table.
#
# usage: scripts/cost_per_state.sh [OUT_DIR]        (default: a temporary directory)
#
# Uses the release binary (BOLT, default target/release/bolt; built if missing). Seconds depend
# on the machine and its load: the script prints the CPU, the core count and the load average
# under the table. Takes a few minutes on a 2-core machine. Not run by CI.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BOLT="${BOLT:-$here/target/release/bolt}"
[ -x "$BOLT" ] || (cd "$here" && cargo build --release --bin bolt)
out="${1:-$(mktemp -d)}"
mkdir -p "$out"

# family:small,large
rows="conj_f:8,16 g_conj_f:8,14 gf_resp:8,14 nth_last:10,18 nested_until:100,1000
release_chain:100,1000 sequence:100,1000 length_mod:100,1000 xn:100,1000 counter:10,16
sapientino:16,160 sapientino_k2:16,80 sapientino_k3:16,80 breakout_r2:16,128 breakout_r3:16,128
breakout_ev_r2:16,80"
echo "| family | n | states | seconds | µs per state | n | states | seconds | µs per state | ratio |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for row in $rows; do
  fam="${row%%:*}"; sizes="${row#*:}"
  "$BOLT" scale "$fam" --n "$sizes" --jobs 1 --repeat 3 --timeout 0 --no-guards --out "$out/$fam" > /dev/null
  awk -F, -v fam="$fam" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["status"] == "ok" { k++; n[k] = $c["n"]; s[k] = $c["states"]; t[k] = $c["total_s"] }
    END {
      if (k != 2) { printf "| %s | failed | | | | | | | | |\n", fam; exit }
      for (i = 1; i <= 2; i++) u[i] = t[i] * 1e6 / s[i]
      printf "| %s | %s | %s | %.4f | %.1f | %s | %s | %.4f | %.1f | %.1f |\n", fam, n[1], s[1],
        t[1], u[1], n[2], s[2], t[2], u[2], u[2] / u[1] }' "$out/$fam/scale.csv"
done
echo
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg)"
