#!/usr/bin/env python3
"""Scaling of wetcloth's frame time: against resolution, triangle count and threads.

- resolution: the bench scene from 640x360 to 2560x1440;
- triangles: the built-in scene's cloth grid (`--grid N`, the same shape at any tessellation,
  so the coverage is equal) from 32 to 512 quads a side, at 1280x720;
- threads: the bench scene at 1280x720 with 1 and 2 threads (and more, oversubscribed), and
  the 2-thread speed-up beside `wetcloth bench-cores` (what the machine's two cores give two
  threads of a latency-, a throughput- and a memory-bound kernel), interleaved in one run.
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
    points = []
    for size in ["640x360", "960x540", "1280x720", "1920x1080", "2560x1440"]:
        r = bench(args.wetcloth, args, scene, "--size", size, "--threads", th)
        print("| %s | %s | %s | %s |" % (size, r["shaded_px"], r["median_ms"], r["ns_per_shaded_px"]))
        points.append((float(r["shaded_px"]), float(r["median_ms"])))
    # Least squares ms = fixed + per_px * shaded px: linear in shaded pixels when the residuals
    # are small; `fixed` is the frame's per-triangle and per-frame work.
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    per_px = sum((x - mx) * (y - my) for x, y in points) / sum((x - mx) ** 2 for x, _ in points)
    fixed = my - per_px * mx
    worst = max(abs(y - (fixed + per_px * x)) / y for x, y in points)
    ss_res = sum((y - (fixed + per_px * x)) ** 2 for x, y in points)
    ss_tot = sum((y - my) ** 2 for _, y in points)
    print("\nLinear fit: ms = %.3f + %.3f ns x shaded px (R^2 = %.4f, largest residual %.1f%% of a point)"
          % (fixed, per_px * 1e6, 1.0 - ss_res / ss_tot, 100.0 * worst))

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

    # The frame's 2-thread speed-up beside what the machine's cores give two threads at the same
    # moment (`wetcloth bench-cores`), interleaved rep by rep: on a shared host the ceiling moves.
    print("\n### Two threads against the machine's own ceiling (interleaved, medians of %d)\n" % args.reps)
    print("| frame 1 thread ms | frame 2 threads ms | frame speed-up | latency kernel | throughput kernel | memory kernel |")
    print("|---|---|---|---|---|---|")
    rows = []
    one_rep = argparse.Namespace(**{**vars(args), "reps": 1})
    for _ in range(args.reps):
        one = float(bench(args.wetcloth, one_rep, scene, "--threads", "1")["median_ms"])
        two = float(bench(args.wetcloth, one_rep, scene, "--threads", "2")["median_ms"])
        out = subprocess.run([args.wetcloth, "bench-cores", "--reps", "1"], capture_output=True, text=True,
                             check=True).stdout
        cores = {k: float(v) for k, v in re.findall(r"kernel=(\w+) .*scaling=([\d.]+)", out)}
        rows.append((one, two, one / two, cores["latency"], cores["throughput"], cores["memory"]))
    med = [sorted(col)[len(col) // 2] for col in zip(*rows)]
    print("| %.3f | %.3f | %.2fx | %.2fx | %.2fx | %.2fx |" % tuple(med))

if __name__ == "__main__":
    main()
