#!/usr/bin/env python3
"""Speed against error: frame time and image error of each configuration against the reference.

For every scene in SCENES and time t in TIMES, the reference image is rendered once with
`wetcloth reference` (ray cast, double precision, N x N samples per pixel) and cached in the
output folder. Then, for every configuration in CONFIGS (a name and extra command-line
arguments for `wetcloth render` / `wetcloth bench`), the script times frames with
`wetcloth bench` (median over --frames after --warmup), renders the image with `wetcloth render`
and compares it with the reference with `wetcloth compare --json` (PSNR on the 8-bit sRGB values
with peak 255, SSIM on their luma; see engine/image/image_compare.h).

Outputs under --out (default perf/results/):
  sweep.csv                       one row per (scene, t, configuration)
  sweep_<scene>.svg               frame time (log x) against PSNR (y), per configuration averaged
                                  over the times, Pareto front marked, points labelled
  images/<scene>_t<t>_<config>.png and ref/<scene>_t<t>_<size>_spp<N>.png (+ .json: its time)

Prints the default configuration's PSNR and its speed-up against the reference's time.

Usage: perf/sweep.py [--size 640x360] [--spp 8] [--times 0,0.3,0.6] [--frames 10] [--warmup 2]
                     [--threads 0] [--scenes builtin,sheencloth,bench] [--configs default,...]
                     [--out perf/results] [--wetcloth build/release/apps/wetcloth] [--fresh-reference]
"""
import argparse, csv, json, math, os, re, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("WETCLOTH_SHARED_DIR", os.path.join(ROOT, "..", "shared"))

# Configurations: (name, extra arguments for render and bench). Extend here; the reference is
# always rendered from the scene's own arguments, never with these.
CONFIGS = [
    ("default", []),
    ("mask_octaves=1", ["--set", "mask_octaves=1"]),
    ("kernels=reference", ["--kernels", "reference"]),
    ("mask-filter", ["--mask-filter"]),
    ("fast-smith", ["--fast-smith"]),
    ("wet-rate=2", ["--wet-rate", "2"]),
    ("fast-smith+wet-rate=2", ["--fast-smith", "--wet-rate", "2"]),
    ("mask-filter+fast-smith", ["--mask-filter", "--fast-smith"]),
    ("mask-filter+wet-rate=2", ["--mask-filter", "--wet-rate", "2"]),
    ("static-per-vertex", ["--static-per-vertex"]),
    ("cheapest", ["--set", "mask_octaves=1", "--fast-smith", "--wet-rate", "2"]),
]

# Scenes: (name, scene arguments shared by reference, render and bench).
SCENES = [
    ("builtin", []),
    ("sheencloth", [os.path.join(SHARED, "assets", "SheenCloth", "SheenCloth.gltf"), "--wet", "all"]),
    ("bench", [os.path.join(SHARED, "bench", "drape.gltf")]),
]

TIMES = [0.0, 0.3, 0.6]


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("sweep: command failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), (p.stdout + p.stderr).strip()))
    return p.stdout


def reference_image(args, scene_name, scene_args, t):
    os.makedirs(os.path.join(args.out, "ref"), exist_ok=True)
    base = os.path.join(args.out, "ref", "%s_t%g_%s_spp%d" % (scene_name, t, args.size, args.spp))
    png, meta = base + ".png", base + ".json"
    if not args.fresh_reference and os.path.exists(png) and os.path.exists(meta):
        with open(meta) as fh:
            info = json.load(fh)
        if info.get("scene_args") == scene_args:
            return png, info["ms"]
    out = run([args.wetcloth, "reference", *scene_args, "--size", args.size, "--spp", str(args.spp),
               "--time", str(t), "--threads", str(args.threads), "--out", png])
    ms = float(re.search(r"([0-9.]+) ms", out).group(1))
    with open(meta, "w") as fh:
        json.dump({"ms": ms, "scene_args": scene_args, "line": out.strip()}, fh)
    return png, ms


def measure(args, scene_name, scene_args, t, config_name, config_args, ref_png):
    # The reference draws no rain (README "Rain"), so the comparison excludes it: --no-rain.
    common = [*scene_args, *config_args, "--no-rain", "--size", args.size, "--time", str(t),
              "--threads", str(args.threads)]
    bench = run([args.wetcloth, "bench", *common, "--frames", str(args.frames), "--warmup", str(args.warmup)])
    fields = dict(re.findall(r"(\w+)=([\w.]+)", bench))
    os.makedirs(os.path.join(args.out, "images"), exist_ok=True)
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", config_name)
    png = os.path.join(args.out, "images", "%s_t%g_%s.png" % (scene_name, t, safe))
    run([args.wetcloth, "render", *common, "--out", png])
    metrics = json.loads(run([args.wetcloth, "compare", ref_png, png, "--json"]))
    return float(fields["median_ms"]), metrics


def pareto(points):
    """Indices of points (ms, psnr) that no other point beats on both axes (faster and better)."""
    front, best = [], -math.inf
    for i in sorted(range(len(points)), key=lambda i: (points[i][0], -points[i][1])):
        if points[i][1] > best:
            front.append(i)
            best = points[i][1]
    return front


def svg_plot(path, title, labels, points, ref_ms=None):
    """Hand-written SVG: log-scale x (frame time, ms), linear y (PSNR, dB)."""
    W, H, L, R, T, B = 760, 480, 70, 30, 50, 60
    xs = [p[0] for p in points] + ([ref_ms] if ref_ms else [])
    ys = [min(p[1], 99.0) for p in points]
    x0, x1 = math.log10(min(xs) / 1.5), math.log10(max(xs) * 1.5)
    y0, y1 = min(ys) - 2.0, max(ys) + 2.0
    if x1 - x0 < 1e-9:
        x0, x1 = x0 - 0.5, x1 + 0.5
    X = lambda ms: L + (math.log10(ms) - x0) / (x1 - x0) * (W - L - R)
    Y = lambda db: T + (y1 - min(db, 99.0)) / (y1 - y0) * (H - T - B)
    e = lambda s: str(s).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">'
           % (W, H), '<rect width="100%" height="100%" fill="white"/>',
           '<text x="%d" y="24" font-size="15">%s</text>' % (L, e(title))]
    # Axes and ticks: decades and 2, 5 within them on x; every 2 or 5 dB on y.
    out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#444"/>' % (L, T, W - L - R, H - T - B))
    for d in range(math.floor(x0), math.ceil(x1) + 1):
        for m in (1, 2, 5):
            v = m * 10 ** d
            if x0 <= math.log10(v) <= x1:
                x = X(v)
                out.append('<line x1="%.1f" y1="%d" x2="%.1f" y2="%d" stroke="#ddd"/>' % (x, T, x, H - B))
                out.append('<text x="%.1f" y="%d" text-anchor="middle">%g</text>' % (x, H - B + 16, v))
    step = 2 if y1 - y0 <= 20 else 5
    for v in range(int(math.ceil(y0 / step) * step), int(y1) + 1, step):
        y = Y(v)
        out.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (L, y, W - R, y))
        out.append('<text x="%d" y="%.1f" text-anchor="end">%d</text>' % (L - 6, y + 4, v))
    out.append('<text x="%d" y="%d" text-anchor="middle">frame time, ms (log scale)</text>' % ((L + W - R) // 2, H - 18))
    out.append('<text x="18" y="%d" transform="rotate(-90 18 %d)" text-anchor="middle">PSNR vs reference, dB</text>'
               % ((T + H - B) // 2, (T + H - B) // 2))
    if ref_ms:
        x = X(ref_ms)
        out.append('<line x1="%.1f" y1="%d" x2="%.1f" y2="%d" stroke="#c60" stroke-dasharray="4 3"/>' % (x, T, x, H - B))
        out.append('<text x="%.1f" y="%d" text-anchor="end" fill="#c60">reference %.0f ms</text>' % (x - 4, T + 14, ref_ms))
    front = pareto(points)
    fp = sorted(front, key=lambda i: points[i][0])
    if len(fp) > 1:
        out.append('<polyline fill="none" stroke="#2a7" stroke-width="2" points="%s"/>'
                   % " ".join("%.1f,%.1f" % (X(points[i][0]), Y(points[i][1])) for i in fp))
    for i, (ms, db) in enumerate(points):
        on = i in front
        out.append('<circle cx="%.1f" cy="%.1f" r="%d" fill="%s" stroke="#222"/>'
                   % (X(ms), Y(db), 6 if on else 4, "#2a7" if on else "#bbb"))
        out.append('<text x="%.1f" y="%.1f">%s</text>' % (X(ms) + 8, Y(db) - 6, e(labels[i])))
    out.append('<text x="%d" y="%d" fill="#2a7">green: Pareto front (no other configuration is both faster and closer)</text>'
               % (L + 6, H - B - 8))
    out.append("</svg>")
    with open(path, "w") as fh:
        fh.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", default="640x360")
    ap.add_argument("--spp", type=int, default=8, help="reference: N x N samples per pixel")
    ap.add_argument("--times", default=",".join("%g" % t for t in TIMES))
    ap.add_argument("--frames", type=int, default=10)
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--scenes", default=",".join(s[0] for s in SCENES))
    ap.add_argument("--configs", default=",".join(c[0] for c in CONFIGS))
    ap.add_argument("--out", default=os.path.join(ROOT, "perf", "results"))
    ap.add_argument("--wetcloth", default=os.path.join(ROOT, "build", "release", "apps", "wetcloth"))
    ap.add_argument("--fresh-reference", action="store_true", help="re-render cached reference images")
    args = ap.parse_args()
    if not os.path.exists(args.wetcloth):
        sys.exit("sweep: %s not found (build with ./run test or cmake --build --preset release)" % args.wetcloth)
    scenes = [s for s in SCENES if s[0] in args.scenes.split(",")]
    configs = [c for c in CONFIGS if c[0] in args.configs.split(",")]
    unknown = set(args.scenes.split(",")) - {s[0] for s in SCENES} | set(args.configs.split(",")) - {c[0] for c in CONFIGS}
    if unknown:
        sys.exit("sweep: unknown scene or configuration: %s" % ", ".join(sorted(unknown)))
    times = [float(t) for t in args.times.split(",")]
    os.makedirs(args.out, exist_ok=True)

    rows = []
    for scene_name, scene_args in scenes:
        for t in times:
            ref_png, ref_ms = reference_image(args, scene_name, scene_args, t)
            for config_name, config_args in configs:
                ms, m = measure(args, scene_name, scene_args, t, config_name, config_args, ref_png)
                rows.append(dict(scene=scene_name, t=t, config=config_name, args=" ".join(config_args), median_ms=ms,
                                 psnr=m["psnr"], ssim=m["ssim"], rms=m["rms"], max=m["max"], ref_ms=ref_ms))
                print("%-10s t=%-4g %-20s %8.2f ms  psnr=%6.2f dB  ssim=%.4f" % (scene_name, t, config_name, ms,
                                                                              m["psnr"], m["ssim"]), flush=True)
    with open(os.path.join(args.out, "sweep.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    print("\nconfiguration means over t = %s (%s, reference %dx%d spp):" % (args.times, args.size, args.spp, args.spp))
    for scene_name, _ in scenes:
        labels, points = [], []
        ref_by_t = {r["t"]: r["ref_ms"] for r in rows if r["scene"] == scene_name}
        ref_ms = sum(ref_by_t.values()) / len(ref_by_t)
        for config_name, _ in configs:
            rs = [r for r in rows if r["scene"] == scene_name and r["config"] == config_name]
            ms = sum(r["median_ms"] for r in rs) / len(rs)
            psnr = sum(min(r["psnr"], 99.0) for r in rs) / len(rs)
            ssim = sum(r["ssim"] for r in rs) / len(rs)
            labels.append(config_name)
            points.append((ms, psnr))
            note = "  (default: speed-up %.0fx against the reference's %.0f ms)" % (ref_ms / ms, ref_ms) \
                if config_name == "default" else ""
            print("  %-10s %-20s %8.2f ms  psnr=%6.2f dB  ssim=%.4f%s" % (scene_name, config_name, ms, psnr, ssim, note))
        svg_plot(os.path.join(args.out, "sweep_%s.svg" % scene_name),
                 "%s, %s: frame time against PSNR (mean over t = %s)" % (scene_name, args.size, args.times),
                 labels, points, ref_ms)
    print("wrote %s and sweep_<scene>.svg" % os.path.join(args.out, "sweep.csv"))


if __name__ == "__main__":
    main()
