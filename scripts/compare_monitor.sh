#!/usr/bin/env bash
# Reproduce docs/monitor.md: library timing, `bolt check` end to end on 10^7-step JSONL and CSV
# files (8 formulas G(p_i -> F q_i) over 16 fluents), a reader-bound baseline (one formula that
# settles after one step), peak memory at 10^6 and 10^7 steps, and the flloat/pythomata
# comparison. Needs python3 and ~/.peers-venv with flloat and pythomata; writes to /tmp.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin bolt
MONITOR_TIMING=1 cargo bench --bench monitor
python3 - 16 10000000 /tmp/mon16 <<'PY'
import random, sys
n, steps, base = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rng = random.Random(7)
names = [f"{c}{i}" for i in range(n // 2) for c in "pq"]
with open(base + ".bolt", "w") as f:
    f.write("fluent " + ", ".join(names) + ";\n")
    for i in range(n // 2):
        f.write(f"formula resp{i} reward 1: G (p{i} -> F q{i});\n")
with open(base + ".jsonl", "w") as j, open(base + ".csv", "w") as c:
    c.write(",".join(names) + "\n")
    for _ in range(steps):
        bits = rng.getrandbits(n)
        vals = [(bits >> k) & 1 for k in range(n)]
        j.write("[" + ",".join('"%s"' % nm for nm, v in zip(names, vals) if v) + "]\n")
        c.write(",".join(map(str, vals)) + "\n")
PY
head -1 /tmp/mon16.bolt > /tmp/trivial16.bolt
echo 'formula trivial reward 1: G (p0 | !p0);' >> /tmp/trivial16.bolt
head -n 1000000 /tmp/mon16.jsonl > /tmp/mon16_1e6.jsonl
for trace in /tmp/mon16.jsonl /tmp/mon16.csv /tmp/mon16_1e6.jsonl; do
  for spec in /tmp/mon16.bolt /tmp/trivial16.bolt; do
    /usr/bin/time -f "$spec $trace: %e s, peak %M KB" target/release/bolt check "$spec" "$trace" \
      --format json > /dev/null || true
  done
done
~/.peers-venv/bin/python scripts/monitor_peers.py --steps 20000 --bolt-steps 1000000
