#!/usr/bin/env bash
# Compare bolt with the reference tools (LTLf2DFA + MONA, flloat) on one formula family.
#
# usage: scripts/compare_peers.sh FAMILY "N1 N2 …" [FLLOAT_MAX] >> results.csv
#        scripts/compare_peers.sh --header            (prints the CSV header)
#        scripts/compare_peers.sh --plot CSV PNG FAMILY…   (bolt vs ltlf2dfa seconds against n)
#
# For each n: the member is emitted by `bolt scale --emit FAMILY --dialect ltlf2dfa` and given
# to the peers' wrappers in $PEERS (run_ltlf2dfa.sh; run_flloat.sh when n <= FLLOAT_MAX,
# default 0 = never), each with a PEER_TIMEOUT (default 60 s); a tool that times out or fails is
# not run on larger n. bolt itself runs `bolt scale FAMILY --n N1,N2,… --repeat $REPEAT`
# (one child process per member, killed at the same timeout) and its `total_s` is the
# in-process time of the translation to the minimal DFA (shared transition diagram); tool
# `bolt+mona` is the wall time of `bolt translate FORMULA --dialect ltlf2dfa --format mona -o
# FILE` (process start, parse, translation, the MONA file written: what LTLf2DFA's run gives).
# Output on stdout, one line per run: family,n,tool,states,seconds
# (states: the normalised minimal DFA, or timeout/error). A state count that differs from
# bolt's is reported on stderr as MISMATCH.
#
# Environment: BOLT (default target/release/bolt), PEERS (required: the wrappers' directory),
# PEER_TIMEOUT (seconds), PEERS_VENV (the wrappers' virtualenv, default ~/.peers-venv),
# REPEAT (default 1): runs per member of every tool, the median reported (bolt's own
# `--repeat`; a tool's member that fails once is reported failed).
# The tools are never part of bolt's build or tests.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BOLT="${BOLT:-$here/target/release/bolt}"
PEERS="${PEERS:-}"
export PEER_TIMEOUT="${PEER_TIMEOUT:-60}"
REPEAT="${REPEAT:-1}"
venv="${PEERS_VENV:-$HOME/.peers-venv}"

if [ -z "$PEERS" ] && [ "${1:-}" != "--header" ] && [ "${1:-}" != "--plot" ]; then
  echo "compare_peers.sh: set PEERS to the directory of run_ltlf2dfa.sh and run_flloat.sh" >&2
  exit 2
fi

if [ "${1:-}" = "--header" ]; then
  echo "family,n,tool,states,seconds"
  exit 0
fi

if [ "${1:-}" = "--plot" ]; then
  csv="$2"; png="$3"; shift 3
  exec "$venv/bin/python" - "$csv" "$png" "$@" <<'PY'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
path, png, families = sys.argv[1], sys.argv[2], sys.argv[3:]
rows = [r for r in csv.DictReader(open(path)) if r["states"].isdigit()]
fig, ax = plt.subplots(figsize=(8, 5))
colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
for i, fam in enumerate(families):
    for tool, style in (("bolt", "-o"), ("ltlf2dfa", "--s")):
        pts = sorted((int(r["n"]), float(r["seconds"])) for r in rows
                     if r["family"] == fam and r["tool"] == tool)
        if pts:
            ax.plot([p[0] for p in pts], [max(p[1], 1e-5) for p in pts], style,
                    color=colours[i % len(colours)], label=f"{fam} ({tool})", markersize=4)
ax.set_yscale("log")
ax.set_xlabel("n (family member)")
ax.set_ylabel("translation time, seconds (log scale)")
ax.set_title("bolt (solid) vs LTLf2DFA + MONA (dashed), one run each")
ax.grid(True, which="major", alpha=0.3)
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
fig.savefig(png, dpi=120)
PY
fi

fam="$1"
sizes="$2"
flloat_max="${3:-0}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# bolt: one study over all sizes to the minimal DFA, then each member written as a MONA file by
# `bolt translate` (its own timeout).
sizes_csv="$(echo "$sizes" | tr ' ' ',')"
"$BOLT" scale "$fam" --n "$sizes_csv" --repeat "$REPEAT" \
  --timeout "$PEER_TIMEOUT" --out "$tmp/bolt" > /dev/null
"$venv/bin/python" - "$tmp/bolt/scale.csv" "$fam" > "$tmp/bolt.csv" <<'PY'
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    if r["status"] != "ok":
        print(f'{sys.argv[2]},{r["n"]},bolt,{r["status"].split(":")[0]},NA')
    else:
        print(f'{sys.argv[2]},{r["n"]},bolt,{r["states"]},{r["total_s"]}')
PY
cat "$tmp/bolt.csv"
for n in $sizes; do
  formula="$("$BOLT" scale --emit "$fam" --n "$n" --dialect ltlf2dfa)"
  states="$(awk -F, -v n="$n" '$2 == n && $3 == "bolt" { print $4 }' "$tmp/bolt.csv")"
  start="$(date +%s.%N)"
  if timeout "$PEER_TIMEOUT" "$BOLT" translate "$formula" --dialect ltlf2dfa --format mona \
      -o "$tmp/member.dfa" > /dev/null 2>&1; then
    end="$(date +%s.%N)"
    echo "$fam,$n,bolt+mona,$states,$(echo "$end - $start" | bc -l)"
  else
    echo "$fam,$n,bolt+mona,timeout,NA"
  fi
  rm -f "$tmp/member.dfa"
done

field() { sed -n "s/.*\\b$1=\\([^ ]*\\).*/\\1/p"; }

stopped_ltlf2dfa=0
stopped_flloat=0
for n in $sizes; do
  formula="$("$BOLT" scale --emit "$fam" --n "$n" --dialect ltlf2dfa)"
  bolt_states="$(awk -F, -v n="$n" '$2 == n && $3 == "bolt" { print $4 }' "$tmp/bolt.csv")"
  for tool in ltlf2dfa flloat; do
    if [ "$tool" = ltlf2dfa ] && [ $stopped_ltlf2dfa = 1 ]; then continue; fi
    if [ "$tool" = flloat ] && { [ $stopped_flloat = 1 ] || [ "$n" -gt "$flloat_max" ]; }; then
      continue
    fi
    runs=""
    for _ in $(seq 1 "$REPEAT"); do
      line="$("$PEERS/run_$tool.sh" "$formula")"
      states="$(echo "$line" | field states)"
      seconds="$(echo "$line" | field seconds)"
      case "$states" in ''|*[!0-9]*) runs="$seconds"; break ;; esac
      runs="$runs $seconds"
    done
    # The median of the runs (the failed run's time when one failed).
    seconds="$(echo $runs | tr ' ' '\n' | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')"
    echo "$fam,$n,$tool,$states,$seconds"
    case "$states" in
      ''|*[!0-9]*)
        if [ "$tool" = ltlf2dfa ]; then stopped_ltlf2dfa=1; else stopped_flloat=1; fi ;;
      *)
        if [ -n "$bolt_states" ] && [ "$bolt_states" != "$states" ]; then
          echo "MISMATCH $fam n=$n: bolt $bolt_states, $tool $states" >&2
        fi ;;
    esac
  done
done
