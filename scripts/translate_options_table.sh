#!/usr/bin/env bash
# The tables of docs/translation.md: the two strategies, and the three minimization algorithms,
# on members of the built-in families. Each cell is the median of three runs of
# `bolt translate FORMULA --format stats` (its `seconds`: translation and minimization, in
# process; start-up not counted), the formula being `bolt scale --emit FAMILY --n N`.
#
# usage: scripts/translate_options_table.sh
#
# Uses the release binary (BOLT, default target/release/bolt; built if missing). State counts are
# exact; seconds depend on the machine and its load (printed under the tables). Not run by CI.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BOLT="${BOLT:-$here/target/release/bolt}"
[ -x "$BOLT" ] || (cd "$here" && cargo build --release --bin bolt)

members="conj_f:13 g_conj_f:13 gf_resp:9 breakout_ev_r2:48 breakout_r2:96 nested_until:48 nth_last:13 sapientino:128 sapientino_k3:16 xn:128"

# median of three `seconds`, and the state count, of one translation with the given flags
measure() {
  local formula="$1"; shift
  local states="" times=""
  for _ in 1 2 3; do
    line="$("$BOLT" translate "$formula" --format stats "$@")"
    states="$(echo "$line" | sed -n 's/.*"states":\([0-9]*\).*/\1/p')"
    times="$times $(echo "$line" | sed -n 's/.*"seconds":\([0-9.e-]*\).*/\1/p')"
  done
  echo "$states $(echo $times | tr ' ' '\n' | sort -g | sed -n 2p)"
}

echo "| family | n | states | direct s | compositional s | direct / compositional |"
echo "|---|---:|---:|---:|---:|---:|"
for m in $members; do
  fam="${m%%:*}"; n="${m#*:}"
  f="$("$BOLT" scale --emit "$fam" --n "$n")"
  read -r s d < <(measure "$f" --strategy direct)
  read -r _ c < <(measure "$f" --strategy compositional)
  printf "| %s | %s | %s | %.2g | %.2g | %.1f |\n" "$fam" "$n" "$s" "$d" "$c" "$(echo "$d / $c" | bc -l)"
done
echo
echo "| family | n | states | auto s | moore s | hopcroft s |"
echo "|---|---:|---:|---:|---:|---:|"
for m in $members nth_last:16; do
  fam="${m%%:*}"; n="${m#*:}"
  f="$("$BOLT" scale --emit "$fam" --n "$n")"
  read -r s a < <(measure "$f" --minimize auto)
  read -r _ mo < <(measure "$f" --minimize moore)
  read -r _ h < <(measure "$f" --minimize hopcroft)
  printf "| %s | %s | %s | %.2g | %.2g | %.2g |\n" "$fam" "$n" "$s" "$a" "$mo" "$h"
done
echo
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg)"
