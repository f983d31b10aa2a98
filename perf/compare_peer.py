#!/usr/bin/env python3
"""wetcloth against the llvmpipe peer on the bench scene, in one run.

Builds the peer out of tree (perf/build_peer.sh) and uses the release build of wetcloth
(./run render or ./run test builds it). For each thread count, both renderers run the same
scene at the same size, interleaved, --reps times; each run reports its median frame time over
--frames frames after --warmup. The table gives the median of the per-run medians, their
ratio, the median of each rep's own ratio (its two runs are adjacent in time, so the host's
drift mostly cancels), the ratio of the two fastest runs, and ns per shaded pixel (wetcloth's
frame time / its shaded pixels). Before each run the
script waits for the machine to be idle and records the load other processes put on it.

Usage: perf/compare_peer.py [--threads 1,2] [--reps 5] [--frames 30] [--warmup 3]
                            [--size 1280x720] [--time 0.3] [--modes analytic] [--json out.json]
"""
import argparse, json, os, re, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("WETCLOTH_SHARED_DIR", os.path.join(ROOT, "..", "shared"))
TICK = os.sysconf("SC_CLK_TCK")


def machine_busy_seconds():
    with open("/proc/stat") as fh:
        f = [int(x) for x in fh.readline().split()[1:8]]
    return (f[0] + f[1] + f[2] + f[5] + f[6]) / TICK


def wait_idle(limit_s=120):
    end = time.monotonic() + limit_s
    while time.monotonic() < end:
        b0, t0 = machine_busy_seconds(), time.monotonic()
        time.sleep(0.5)
        if (machine_busy_seconds() - b0) / (time.monotonic() - t0) < 0.1:
            return
    print("warning: machine not idle; timings include others' load", file=sys.stderr)


def run_peer(glpeer, args, threads, mode):
    env = dict(os.environ, LP_NUM_THREADS=str(threads))
    out = subprocess.run([glpeer, "--scene", os.path.join(SHARED, "bench", "drape.gltf"), "--mode", mode,
                          "--frames", str(args.frames), "--warmup", str(args.warmup), "--size", args.size,
                          "--time", str(args.time)], env=env, capture_output=True, text=True, check=True).stdout
    res = json.loads(next(l for l in out.splitlines() if l.startswith("RESULT "))[7:])
    return res["median_ms"]


def run_ours(wetcloth, args, threads, mode):
    out = subprocess.run([wetcloth, "bench", os.path.join(SHARED, "bench", "drape.gltf"), "--mode", mode,
                          "--frames", str(args.frames), "--warmup", str(args.warmup), "--size", args.size,
                          "--time", str(args.time), "--threads", str(threads)],
                         capture_output=True, text=True, check=True).stdout
    fields = dict(re.findall(r"(\w+)=([\w.]+)", out))
    return float(fields["median_ms"]), int(fields["shaded_px"])


def median(xs):
    s = sorted(xs)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--warmup", type=int, default=3)
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--time", type=float, default=0.3)
    ap.add_argument("--modes", default="analytic")
    ap.add_argument("--wetcloth", default=os.path.join(ROOT, "build", "release", "apps", "wetcloth"))
    ap.add_argument("--json")
    args = ap.parse_args()
    if not os.path.exists(args.wetcloth):
        sys.exit("compare_peer: %s not found (build with ./run test or cmake --build --preset release)" % args.wetcloth)
    glpeer = subprocess.run([os.path.join(ROOT, "perf", "build_peer.sh")], capture_output=True, text=True,
                            check=True).stdout.strip().splitlines()[-1]
    rows = []
    for mode in args.modes.split(","):
        for threads in [int(t) for t in args.threads.split(",")]:
            peer, ours, shaded = [], [], 0
            for _ in range(args.reps):  # interleaved: peer, ours, peer, ours...
                wait_idle()
                peer.append(run_peer(glpeer, args, threads, mode))
                wait_idle()
                ms, shaded = run_ours(args.wetcloth, args, threads, mode)
                ours.append(ms)
            p, o = median(peer), median(ours)
            # The host's speed drifts: each rep's two runs, adjacent in time, give a ratio of their
            # own (paired), and the fastest run of each shows both in the host's quiet moments.
            paired = median([a / b for a, b in zip(peer, ours)])
            rows.append(dict(mode=mode, threads=threads, peer_ms=p, wetcloth_ms=o, ratio=p / o,
                             paired_ratio=paired, best_ratio=min(peer) / min(ours),
                             ns_per_shaded_px=o * 1e6 / shaded, peer_runs=peer, wetcloth_runs=ours))
    print("| mode | threads | llvmpipe median ms | wetcloth median ms | speed-up | paired speed-up | best / best "
          "| wetcloth ns/shaded px |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %d | %.1f | %.2f | %.1fx | %.1fx | %.1fx | %.2f |" % (
            r["mode"], r["threads"], r["peer_ms"], r["wetcloth_ms"], r["ratio"], r["paired_ratio"], r["best_ratio"],
            r["ns_per_shaded_px"]))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
