#!/usr/bin/env python3
"""Interleaved A/B of wetcloth builds: each round runs `BIN bench ARGS` once per binary, in turn,
so the host's drift falls on every binary alike; prints each binary's median of the per-run
medians, the minimum frame, and the median of each `--stages` thread time.

Usage: perf/ab.py [--rounds 5] [--args "BENCH ARGS"] BIN [BIN ...]
  default ARGS: the bench scene (../shared/bench/drape.gltf, or $WETCLOTH_SHARED_DIR/bench),
  --threads 1 --frames 20 --stages. Compare against a saved copy of the binary before a change:
  cp build/release/apps/wetcloth /tmp/before; (change, build); perf/ab.py /tmp/before build/release/apps/wetcloth
Same-bytes checks go with it: perf/image_matrix.sh.
"""
import argparse, os, re, statistics, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("WETCLOTH_SHARED_DIR", os.path.join(ROOT, "..", "shared"))
KEYS = ["median_ms", "min_ms", "vertex", "setup_bin", "merge", "raster", "gather", "shade", "write"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--args", default=None, help="bench arguments (one string)")
    ap.add_argument("bins", nargs="+")
    a = ap.parse_args()
    args = a.args.split() if a.args else [os.path.join(SHARED, "bench", "drape.gltf"), "--threads", "1",
                                          "--frames", "20", "--stages"]
    runs = {b: [] for b in a.bins}
    for _ in range(a.rounds):
        for b in a.bins:
            r = subprocess.run([b, "bench"] + args, capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"{b} bench failed: {r.stderr.strip()}")
            got = {}
            for k in KEYS:
                m = re.search(r"\b" + k + r"=([0-9.]+)", r.stdout)
                if m:
                    got[k] = float(m.group(1))
            runs[b].append(got)
    for b in a.bins:
        rows = runs[b]
        parts = [f"median {statistics.median(r['median_ms'] for r in rows):.3f} ms",
                 f"min {min(r['min_ms'] for r in rows):.3f}"]
        parts += [f"{k} {statistics.median(r[k] for r in rows):.3f}" for k in KEYS[2:] if all(k in r for r in rows)]
        print(f"{b}: " + " | ".join(parts))


if __name__ == "__main__":
    main()
