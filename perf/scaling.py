#!/usr/bin/env python3
"""Scaling of wetcloth's frame time: against resolution, triangle count and threads.

- resolution: the bench scene from 640x360 to 2560x1440;
- triangles: the built-in scene's cloth grid (`--grid N`, the same shape at any tessellation,
  so the coverage is equal) from 32 to 512 quads a side, at 1280x720;
- threads: the bench scene at 1280x720 with 1 and 2 threads (and more, oversubscribed).
Each point is the median of --reps runs of `wetcloth bench` (each a median over --frames).
Prints markdown tables (perf/README.md keeps the latest).
"""
import argparse, os, re, subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("WETCLOTH_SHARED_DIR", os.path.join(ROOT, "..", "shared"))


def bench(wetcloth, args, *extra):
    runs = []
    for _ in range(args.reps):
        out = subprocess.run([wetcloth, "bench", "--frames", str(args.frames), "--warmup", "2", *extra],
                             capture_output=True, text=True, check=True).stdout
        runs.append(dict(re.findall(r"(\w+)=([\w.]+)", out)))
    runs.sort(key=lambda r: float(r["median_ms"]))
    return runs[len(runs) // 2]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--frames", type=int, default=10)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--wetcloth", default=os.path.join(ROOT, "build", "release", "apps", "wetcloth"))
    args = ap.parse_args()
    scene = os.path.join(SHARED, "bench", "drape.gltf")
    th = str(args.threads)

    print("### Resolution (bench scene, %s threads)\n" % th)
    print("| size | shaded px | median ms | ns / shaded px |\n|---|---|---|---|")
    for size in ["640x360", "960x540", "1280x720", "1920x1080", "2560x1440"]:
        r = bench(args.wetcloth, args, scene, "--size", size, "--threads", th)
        print("| %s | %s | %s | %s |" % (size, r["shaded_px"], r["median_ms"], r["ns_per_shaded_px"]))

    print("\n### Triangle count (built-in scene, 1280x720, %s threads)\n" % th)
    print("| cloth grid | triangles | median ms | ns / shaded px |\n|---|---|---|---|")
    for grid in [32, 64, 128, 256, 512]:
        r = bench(args.wetcloth, args, "--grid", str(grid), "--threads", th)
        print("| %d | %s | %s | %s |" % (grid, r["triangles"], r["median_ms"], r["ns_per_shaded_px"]))

    print("\n### Threads (bench scene, 1280x720)\n")
    print("| threads | median ms | speed-up over 1 |\n|---|---|---|")
    base = None
    for t in [1, 2, 4]:
        r = bench(args.wetcloth, args, scene, "--threads", str(t))
        ms = float(r["median_ms"])
        base = base or ms
        print("| %d | %.3f | %.2fx |" % (t, ms, base / ms))


if __name__ == "__main__":
    main()
