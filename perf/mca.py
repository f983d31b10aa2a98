#!/usr/bin/env python3
"""Device cycles per element from llvm-mca: regenerates devices/mca/cycles.json.

Each hot kernel's source (material/noise_simd.cpp, shade_simd.cpp, probe_simd.cpp,
engine/raster/tile_kernels.cpp) is compiled to assembly once per build, with Highway's static
dispatch to one target (HWY_COMPILE_ONLY_STATIC and that target's -march):

  neon  aarch64-linux-gnu-g++ -march=armv8-a  -> Highway NEON (128-bit, 4 float lanes)
  sse4  g++ -march=x86-64-v2 -mpclmul -maes   -> Highway SSE4 (128-bit, 4 lanes)
  avx2  g++ -march=x86-64-v3 -mpclmul -maes   -> Highway AVX2 (256-bit, 8 lanes)

with the project's own release flags (-O3 -DNDEBUG -std=c++20 -ffp-contract=off). The
kernel's function is found by its symbol (wc::N_<TARGET>::<Kernel>), its natural loops from
its control-flow graph (basic blocks, dominators, back edges), and the kernel's step loop (the
rule per kernel is in KERNELS and pick_loop: the loop with the most vector instructions whose
inner loops each hold at most a tenth of them, its lighter sibling, or the loop around it) is
given to llvm-mca-14 for each core (-mcpu=cortex-a53 / cortex-a55 / cortex-a76 for neon,
znver3 for sse4 and avx2), its blocks in layout order. llvm-mca's cycles per iteration (Total
Cycles / Iterations over 200 iterations) divided by the elements one iteration handles (the
vector's lanes) is the kernel's cycles per element.

What the model leaves out: llvm-mca treats the loop body as straight-line code (every block of
the loop once an iteration: a rarely taken side path is charged, a small inner loop is
counted once); loads hit L1 (the profile's memory term adds the framebuffer's DRAM traffic);
calls in the loop (a table's one-time initialisation, exp2f in the probe) are dropped; the
per-chunk passes outside the step loop (the noise's lattice split) are not counted. LLVM 14
models cortex-a76 with its Cortex-A57 scheduling model ("scheduling_models" in the table).
--validate measures the same kernels on the host against znver3 (the ratio is the error bar).

Usage: perf/mca.py [--validate [--repeats N] [--app WETCLOTH] [--scene GLTF]] [--out FILE]
                   [--keep DIR] [--list-loops]
--validate runs `wetcloth bench-noise` and `wetcloth profile --threads 1` N times (default 5)
and writes the host validation (else the checked-in one is kept); --keep writes the assembly
and the extracted loops to DIR; --list-loops prints every loop of every kernel function.

Needs llvm-mca-14 (Debian llvm-14), g++ 12 and aarch64-linux-gnu-g++ 12 (crossbuild-essential-
arm64) with libhwy-dev (the headers are shared between architectures).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MCA = "llvm-mca-14"
COMMON_FLAGS = ["-std=c++20", "-O3", "-DNDEBUG", "-ffp-contract=off", "-DHWY_COMPILE_ONLY_STATIC=1",
                "-DHWY_WANT_AVX3_DL=1", "-fno-asynchronous-unwind-tables"]

# Builds: the compiler, the flags that pick the Highway target, llvm-mca's triple, the target's
# namespace (wc::N_<name>), the float lanes of one vector, and the cores it is analysed for.
BUILDS = {
    "neon": {"cxx": "aarch64-linux-gnu-g++", "flags": ["-march=armv8-a"], "triple": "aarch64-linux-gnu",
             "namespace": "N_NEON", "lanes": 4, "simd_bits": 128,
             "cores": ["cortex-a53", "cortex-a55", "cortex-a76"]},
    "sse4": {"cxx": "g++", "flags": ["-march=x86-64-v2", "-mpclmul", "-maes"], "triple": "x86_64-linux-gnu",
             "namespace": "N_SSE4", "lanes": 4, "simd_bits": 128, "cores": ["znver3"]},
    "avx2": {"cxx": "g++", "flags": ["-march=x86-64-v3", "-mpclmul", "-maes"], "triple": "x86_64-linux-gnu",
             "namespace": "N_AVX2", "lanes": 8, "simd_bits": 256, "cores": ["znver3"]},
}

# The kernels: their source, the function holding the loop (a regular expression over the
# demangled name after wc::N_<TARGET>::), which loop (rule), and what one element is. The
# profile charges a stage with sum(counter x cycles per element); "element" names the counter
# expression the profile uses (engine/profile/mca.cpp, mca_elements).
KERNELS = [
    {"kernel": "noise2", "source": "material/noise_simd.cpp", "function": r"Noise2Run\(", "rule": "vector",
     "element": "2D Perlin sample (mask D: one per octave per wet-material pixel)",
     "stage": "mask noise"},
    {"kernel": "noise3", "source": "material/noise_simd.cpp", "function": r"Noise3Run\(", "rule": "vector",
     "element": "3D Perlin sample (w_P(t): moving and static term per wet-material pixel)",
     "stage": "threshold noise"},
    {"kernel": "shade", "source": "material/shade_simd.cpp", "function": r"ShadeBatch\(", "rule": "vector_outer",
     "element": "shaded pixel (wet mix + Lambert + Cook-Torrance, one light + ambient)", "stage": "BRDF"},
    {"kernel": "probe", "source": "material/probe_simd.cpp", "function": r"ProbeBatch\(", "rule": "vector",
     "element": "probe pixel (cube lookup + environment BRDF)", "stage": "probe sampling"},
    {"kernel": "raster", "source": "engine/raster/tile_kernels.cpp", "function": r"RasterTriangles?\(",
     "rule": "vector", "element": "pixel of a touched 8x8 block (coverage + depth test)",
     "stage": "raster+depth"},
    {"kernel": "gather_pack", "source": "engine/raster/tile_kernels.cpp", "function": r"GatherTriangle\(",
     "rule": "vector_small", "element": "pixel of a touched 8x8 block (visible-id compress)",
     "stage": "interpolation"},
    {"kernel": "gather_interpolate", "source": "engine/raster/tile_kernels.cpp", "function": r"GatherTriangle\(",
     "rule": "vector", "element": "shaded pixel (barycentrics + attributes)", "stage": "interpolation"},
    # The 8-bit frame's output path where no rain falls on a tile (tile_kernels.h, the packed path):
    # each batch encodes its colours to 8-bit words, the tile's resolve unpacks them into the rows.
    {"kernel": "encode", "source": "engine/raster/tile_kernels.cpp", "function": r"EncodeSrgb8Words\(",
     "rule": "vector", "element": "shaded pixel (8-bit sRGB encoding into a packed word)",
     "stage": "resolve+output"},
    {"kernel": "resolve", "source": "engine/raster/tile_kernels.cpp", "function": r"ResolveTilePacked\(",
     "rule": "vector", "element": "framebuffer pixel (background blend + unpack + interleaved store)",
     "stage": "resolve+output"},
]

# Every stage of the profile (engine/profile/profile.cpp frame_stages): the kernels that charge it,
# or why core_factor does.
STAGES = {
    "llvm-mca": {"raster+depth": ["raster"], "interpolation": ["gather_pack", "gather_interpolate"],
                 "mask noise": ["noise2"], "threshold noise": ["noise3"], "BRDF": ["shade"],
                 "probe sampling": ["probe"], "resolve+output": ["encode", "resolve"],
                 "shading": ["noise2", "noise3", "shade", "probe"]},
    "core_factor": {
        "vertex": "per-vertex transform and gather setup: scalar engine code, no kernel row",
        "clip+setup+bin": "clipping, triangle setup and binning: scalar engine code, no kernel row",
        "bin merge": "one thread, scalar",
        "texture": "texture sampling (engine/scene): no kernel row",
        "shading rest": "shading time outside the timed parts (bookkeeping)",
        "other": "frame set-up and counter sums, one thread",
        "skinning": "pose_scene (node transforms, linear blend skinning), one thread, when a pose is drawn",
        "rain": "rain streaks: generation, binning and the tiles' blend, when rain falls: no kernel row",
    },
}
MEMORY = ("memory term = framebuffer_bytes / (the device's memory_gb_s) of DRAM time, all cores waiting, not "
          "overlapped with the kernels (llvm-mca's loads hit L1); a device file without memory_gb_s has none")

X86_BRANCH = re.compile(r"^\s*j[a-z]+\s+(\.L\w+)")
ARM_BRANCH = re.compile(r"^\s*(?:b(?:\.?(?:eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al))?\s|"
                        r"cbn?z\s+\w+,|tbn?z\s+\w+,\s*#?\d+,)\s*(\.L\w+)")
CALL = re.compile(r"^(?:bl|call|callq)\s")
LABEL = re.compile(r"^([.\w$]+):")


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def tool_version(cmd):
    return run([cmd, "--version"]).stdout.splitlines()[0].strip()


def compile_asm(build, source, out_dir):
    b = BUILDS[build]
    out = os.path.join(out_dir, f"{os.path.basename(source)}.{build}.s")
    cmd = [b["cxx"], *COMMON_FLAGS, *b["flags"], "-I", os.path.join(ROOT, "include"), "-I", ROOT, "-S",
           os.path.join(ROOT, source), "-o", out]
    run(cmd)
    return out


def functions(asm_path):
    """{mangled symbol: [lines]} for every function of the assembly."""
    text = open(asm_path).read().splitlines()
    names = set(re.findall(r"\.type\s+([\w.$]+),\s*[@%]function", "\n".join(text)))
    funcs, current = {}, None
    for line in text:
        m = LABEL.match(line)
        if m and m.group(1) in names:
            current = m.group(1)
            funcs[current] = []
            continue
        if current is None:
            continue
        if line.strip().startswith(".size") and current in line:
            current = None
            continue
        funcs[current].append(line)
    return funcs


def demangle(names):
    out = run(["c++filt"], input="\n".join(names)).stdout.splitlines()
    return dict(zip(names, out))


def is_instruction(line):
    s = line.strip()
    return bool(s) and not s.startswith(".") and not s.startswith("#") and not s.startswith("//") \
        and not LABEL.match(s)


def blocks(lines, arm):
    """The function's basic blocks: [(label or None, [instructions], [successor labels],
    falls_through)] in layout order."""
    branch = ARM_BRANCH if arm else X86_BRANCH
    out = [[None, [], [], True]]
    for line in lines:
        m = LABEL.match(line)
        if m:
            if out[-1][1] or out[-1][0] is not None:
                out.append([m.group(1), [], [], True])
            else:
                out[-1][0] = m.group(1)
            continue
        if not is_instruction(line):
            continue
        ins = line.strip()
        out[-1][1].append(ins)
        m = branch.match(line)
        op = ins.split()[0]
        unconditional = op in ("b", "jmp", "ret", "retq", "br") or (op == "rep" and "ret" in ins)
        if m or unconditional:
            if m:
                out[-1][2].append(m.group(1))
            out[-1][3] = not unconditional
            out.append([None, [], [], True])
    return [b for b in out if b[1] or b[0] is not None]


def loops(lines, arm):
    """The natural loops of a function: {header index: set of block indices}, one per header
    (the blocks that reach a back edge's source without passing through the header; a back
    edge is a branch to a block at or before its own)."""
    bl = blocks(lines, arm)
    index = {b[0]: i for i, b in enumerate(bl) if b[0] is not None}
    succ = []
    for i, b in enumerate(bl):
        s = [index[t] for t in b[2] if t in index]
        if b[3] and i + 1 < len(bl):
            s.append(i + 1)
        succ.append(s)
    pred = [[] for _ in bl]
    for i, s in enumerate(succ):
        for j in s:
            pred[j].append(i)
    dom = dominators(succ, pred)
    found = {}
    for i, s in enumerate(succ):
        for h in s:
            if not (dom[i] >> h) & 1:
                continue  # not a back edge: h does not dominate i
            body_set = found.setdefault(h, {h})
            stack = [i]
            while stack:
                n = stack.pop()
                if n in body_set:
                    continue
                body_set.add(n)
                stack.extend(pred[n])
    return bl, found


def dominators(succ, pred):
    """dom[i]: the blocks that dominate block i, as a bit set (block 0 is the entry; blocks it
    does not reach dominate nothing)."""
    n = len(succ)
    reach, stack = {0}, [0]
    while stack:
        for j in succ[stack.pop()]:
            if j not in reach:
                reach.add(j)
                stack.append(j)
    full = (1 << n) - 1
    dom = [full] * n
    dom[0] = 1
    changed = True
    while changed:
        changed = False
        for i in range(1, n):
            if i not in reach:
                continue
            d = full
            for p in pred[i]:
                if p in reach:
                    d &= dom[p]
            d |= 1 << i
            if d != dom[i]:
                dom[i] = d
                changed = True
    for i in range(n):
        if i not in reach:
            dom[i] = 1 << i
    return dom


def body(bl, blockset):
    return [ins for i in sorted(blockset) for ins in bl[i][1]]


ARM_VECTOR = re.compile(r"\bv\d+\.(?:4s|2d|8h|16b|2s|8b|4h)\b|\bq\d+\b")
X86_VECTOR = re.compile(r"%[xy]mm\d+")


def vector_ops(instructions, arm):
    pattern = ARM_VECTOR if arm else X86_VECTOR
    return sum(1 for i in instructions if pattern.search(i))


def pick_loop(lines, arm, rule):
    """The kernel's loop by its rule: "vector" the natural loop whose inner loops each hold at
    most a tenth of its vector-register instructions, with the most of them (the kernel's arithmetic,
    not a copy or a scalar tail); "vector_small" the innermost loop with the fewest, among those
    with at least 8 (a second, lighter vector loop of the same function); "vector_outer" the call-free loop around
    another loop with the most vector instructions (the per-pixel loop around a per-light loop:
    one light counted). Returns the loop's
    instructions in layout order, or None."""
    bl, found = loops(lines, arm)
    ops = lambda s: vector_ops(body(bl, s), arm)
    # A loop may hold small inner loops (counted once: a per-lane hash the compiler did not
    # unroll, a rare refinement), each with at most a tenth of its vector instructions; one that
    # holds a larger vector loop is a chunk loop around the kernel's step, not the step.
    inner = [s for h, s in found.items()
             if not any(o != h and o in s and ops(found[o]) > 0.1 * ops(s) for o in found)]
    if not inner:
        return None
    best = max(inner, key=ops)
    if rule == "vector":
        return body(bl, best)
    if rule == "vector_outer":
        calls = lambda st: any(CALL.match(i) for i in body(bl, st))
        outer = [st for h, st in found.items() if not calls(st) and any(o != h and o in st for o in found)]
        return body(bl, max(outer, key=ops)) if outer else None
    real = [s for s in inner if ops(s) >= 8]
    return body(bl, min(real or inner, key=ops))


def mca_cycles(instructions, triple, core, iterations=200):
    src = "\n".join(instructions) + "\n"
    res = subprocess.run([MCA, f"-mtriple={triple}", f"-mcpu={core}", f"-iterations={iterations}"],
                         input=src, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"llvm-mca -mcpu={core} failed: {res.stderr.strip().splitlines()[:3]}")
    total = int(re.search(r"Total Cycles:\s+(\d+)", res.stdout).group(1))
    rthr = float(re.search(r"Block RThroughput:\s+([\d.]+)", res.stdout).group(1))
    return total / iterations, rthr


def scheduling_model(triple, core):
    """The name of the scheduling model llvm-mca uses for a core (its first resource's prefix):
    LLVM 14 has none of its own for cortex-a76 and uses the Cortex-A57's."""
    nop = "nop\n"
    res = run([MCA, f"-mtriple={triple}", f"-mcpu={core}", "-iterations=1", "-resource-pressure=1"], input=nop)
    m = re.search(r"\[[\d.]+\]\s+-\s+([A-Za-z]+\d*[A-Za-z]*?)Unit|\[[\d.]+\]\s+-\s+(Zn\d)", res.stdout)
    return (m.group(1) or m.group(2)) if m else "unknown"


def find_function(funcs, names, namespace, pattern):
    """The symbol of wc::<namespace>::<pattern> with the largest innermost loop (a kernel may be
    split into a lambda or a clone; the one holding the loop is the one to analyse)."""
    hits = [m for m, d in names.items() if f"::{namespace}::" in d and re.search(
        rf"::{namespace}::(?:\w+::)*{pattern}", d)]
    return hits


def elements(kernel, c, static_per_vertex=False):
    """The frame's elements of a kernel, as engine/profile/mca.cpp's mca_elements counts them."""
    noise3 = c["wet_material_pixels"] * (1 if static_per_vertex else 2)
    return {"noise2": max(0, c["noise_evaluations"] - noise3), "noise3": min(noise3, c["noise_evaluations"]),
            "shade": c["shaded_pixels"], "gather_interpolate": c["shaded_pixels"], "probe": c["probe_pixels"],
            "raster": 64 * c["blocks_touched"], "gather_pack": 64 * c["blocks_touched"],
            "encode": c["shaded_pixels"], "resolve": c["framebuffer_bytes"] / 3}[kernel]


def median(v):
    v = sorted(v)
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def host_ghz():
    return json.load(open(os.path.join(ROOT, "devices", "host.json")))["clock_ghz"]


# The measurements run at a raised priority (nice -10, as root) where they can: the machine is
# shared, and wall-clock stage times under a load above its cores would time the other jobs too.
NICE = ["nice", "-n", "-10"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []


def measure_noise(app, repeats, loads):
    """Host cycles per sample of noise2 (mask2d_ns) and noise3 at SSE4 and AVX2 from
    `wetcloth bench-noise`, the median of `repeats` invocations."""
    runs = {}
    for _ in range(repeats):
        loads.append(os.getloadavg()[0])
        out = run([*NICE, app, "bench-noise", "--points", "1000000"]).stdout
        for line in out.splitlines():
            f = dict(kv.split("=") for kv in line.split())
            build = {"SSE4": "sse4", "AVX2": "avx2"}.get(f.get("target"))
            if build:
                runs.setdefault(("noise2", build), []).append(float(f["mask2d_ns"]) * host_ghz())
                runs.setdefault(("noise3", build), []).append(float(f["noise3_ns"]) * host_ghz())
    return runs


def measure_stages(app, scene, repeats, loads, work, extra=()):
    """Host cycles per stage (one thread) at SSE4 and AVX2 from `wetcloth profile --threads 1`
    with two one-core devices of 128 and 256 bits and core_factor 1, and the frame's counters."""
    devs = []
    for build, bits in (("sse4", 128), ("avx2", 256)):
        path = os.path.join(work, f"validate-{build}.json")
        json.dump({"name": f"host at {bits} bits", "cores": 1, "clock_ghz": host_ghz(), "simd_bits": bits,
                   "width": 0, "height": 0, "fps": 30, "core_factor": 1.0}, open(path, "w"))
        devs += ["--device", path]
    runs, counters = {}, None
    for _ in range(repeats):
        loads.append(os.getloadavg()[0])
        out = os.path.join(work, "profile")
        run([*NICE, app, "profile", scene, "--threads", "1", "--size", "1280x720", "--frames", "5", "--out", out,
             *devs, *extra])
        rep = json.load(open(os.path.join(out, "report.json")))
        counters = rep["run"]["counters"]
        pixels = rep["run"]["width"] * rep["run"]["height"]
        for d, build in zip(rep["devices"], ("sse4", "avx2")):
            for st in d["stages"]:
                runs.setdefault((st["name"], build), []).append(st["cycles_per_px"] * pixels)
    return runs, counters


def validate(table, app, scene, repeats, work):
    """The host validation: measured cycles per element / llvm-mca's znver3 cycles per element,
    per kernel (or per stage where a stage holds two kernels) at SSE4 and AVX2."""
    mca = {(k["kernel"], b): e["cores"]["znver3"]["cycles_per_element"]
           for k in table["kernels"] for b, e in k["builds"].items() if "znver3" in e["cores"]}
    loads = []
    noise = measure_noise(app, repeats, loads)
    stages, counters = measure_stages(app, scene, repeats, loads, work)
    probe_stages, probe_counters = measure_stages(app, scene, repeats, loads, work, ("--mode", "probe"))
    groups = {"raster": ("raster+depth", ["raster"]), "interpolation": ("interpolation", ["gather_pack",
              "gather_interpolate"]), "shade": ("BRDF", ["shade"]), "resolve": ("resolve+output", ["encode", "resolve"]),
              "probe": ("probe sampling", ["probe"])}
    rows = {}
    for build in ("sse4", "avx2"):
        for k in ("noise2", "noise3"):
            measured = median(noise[(k, build)])
            rows.setdefault(k, {})[build] = {"measured_cycles_per_element": round(measured, 3),
                                             "mca_cycles_per_element": mca[(k, build)],
                                             "ratio": round(measured / mca[(k, build)], 3),
                                             "from": "wetcloth bench-noise (%s_ns x host GHz)" % (
                                                 "mask2d" if k == "noise2" else "noise3")}
        for name, (stage, kernels) in groups.items():
            st, c = (probe_stages, probe_counters) if name == "probe" else (stages, counters)
            model = sum(elements(k, c) * mca[(k, build)] for k in kernels)
            measured = median(st[(stage, build)])
            n = elements(kernels[-1], c)
            rows.setdefault(name, {})[build] = {"measured_cycles_per_element": round(measured / n, 3),
                                                "mca_cycles_per_element": round(model / n, 3),
                                                "ratio": round(measured / model, 3),
                                                "from": f"wetcloth profile --threads 1: stage '{stage}' / "
                                                        f"{kernels[-1]} elements"}
    # resolve+output also times the batches' scatter of their words into the tile's plane: not
    # the two kernels alone, so it is shown but neither bounds the error bar nor gets its own.
    rows["resolve"]["isolated"] = False
    validated = [row for name, row in rows.items() if name != "resolve"]
    ratios = [row[b]["ratio"] for row in validated for b in ("sse4", "avx2")]
    kernels = {}
    for name, row in rows.items():
        lo, hi = (min(row[b]["ratio"] for b in ("sse4", "avx2")), max(row[b]["ratio"] for b in ("sse4", "avx2")))
        if name == "resolve":
            lo, hi = min(ratios), max(ratios)
        for k in groups.get(name, (None, [name]))[1]:
            kernels[k] = dict(row, ratio=row["sse4"]["ratio"], ratio_low=lo, ratio_high=hi)
    return {"host": run(["sh", "-c", "grep -m1 'model name' /proc/cpuinfo"]).stdout.split(":")[-1].strip(),
            "host_ghz": host_ghz(), "scene": os.path.relpath(scene, ROOT), "repeats": repeats,
            "load_average": {"min": min(loads), "median": median(loads), "max": max(loads)},
            "ratio_low": min(ratios), "ratio_high": max(ratios),
            "note": "ratio = measured host cycles per element (host_ghz x time) / llvm-mca znver3 cycles per "
                    "element, the median of `repeats` runs; each kernel's error bar is its ratio_low..ratio_high "
                    "over SSE4 and AVX2, which the profile applies to the device's cycles of that kernel; "
                    "resolve (its stage is not the kernel alone) takes the range over the other kernels, "
                    "ratio_low..ratio_high",
            "kernels": kernels}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "devices", "mca", "cycles.json"))
    ap.add_argument("--keep", help="write the assembly and extracted loops here")
    ap.add_argument("--list-loops", action="store_true")
    ap.add_argument("--validate", action="store_true",
                    help="measure the host (bench-noise, profile --threads 1) and write the validation")
    ap.add_argument("--app", default=os.path.join(ROOT, "build", "release", "apps", "wetcloth"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "..", "shared", "bench", "drape.gltf"))
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    work = args.keep or tempfile.mkdtemp(prefix="wetcloth-mca-")
    os.makedirs(work, exist_ok=True)
    method = " ".join(" ".join(p.split()) for p in __doc__.split("\n\n")[1:5])
    table = {"tool": "perf/mca.py", "method": method, "llvm_mca": tool_version(MCA), "builds": {}, "kernels": []}
    asm_cache = {}
    for build, b in BUILDS.items():
        table["builds"][build] = {"compiler": tool_version(b["cxx"]),
                                  "flags": " ".join(COMMON_FLAGS + b["flags"]),
                                  "highway_target": b["namespace"][2:], "lanes": b["lanes"],
                                  "simd_bits": b["simd_bits"], "cores": b["cores"],
                                  "scheduling_models": {c: scheduling_model(b["triple"], c) for c in b["cores"]}}
    for k in KERNELS:
        row = {"kernel": k["kernel"], "stage": k["stage"], "element": k["element"], "source": k["source"],
               "loop_rule": k["rule"], "builds": {}}
        for build, b in BUILDS.items():
            key = (build, k["source"])
            if key not in asm_cache:
                path = compile_asm(build, k["source"], work)
                funcs = functions(path)
                asm_cache[key] = (funcs, demangle(list(funcs)))
            funcs, names = asm_cache[key]
            arm = build == "neon"
            cands = find_function(funcs, names, b["namespace"], k["function"])
            best = None
            for sym in cands:
                lp = pick_loop(funcs[sym], arm, k["rule"])
                if args.list_loops:
                    bl, found = loops(funcs[sym], arm)
                    for h, st in sorted(found.items()):
                        b_ = body(bl, st)
                        print(f"{build} {k['kernel']} {names[sym][:50]} loop at {bl[h][0]}: {len(st)} blocks "
                              f"{len(b_)} instr {vector_ops(b_, arm)} vec")
                if lp and (best is None or vector_ops(lp, arm) > vector_ops(best[1], arm)):
                    best = (sym, lp)
            if best is None:
                sys.exit(f"perf/mca.py: {k['kernel']}: no loop found in {b['namespace']} {k['function']}")
            sym, instr = best
            # A call inside the loop is a cold path (the tables' one-time initialisation):
            # llvm-mca would charge it 100 cycles on every iteration.
            calls = [i for i in instr if CALL.match(i)]
            instr = [i for i in instr if not CALL.match(i)]
            if args.keep:
                with open(os.path.join(work, f"{k['kernel']}.{build}.loop.s"), "w") as f:
                    f.write("\n".join(instr) + "\n")
            entry = {"function": names[sym], "instructions": len(instr), "calls_dropped": [
                names.get(c.split()[-1], c.split()[-1]) for c in calls], "elements_per_iteration": b["lanes"],
                     "cores": {}}
            for core in b["cores"]:
                cyc, rthr = mca_cycles(instr, b["triple"], core)
                entry["cores"][core] = {"cycles_per_iteration": round(cyc, 3),
                                        "block_rthroughput": rthr,
                                        "cycles_per_element": round(cyc / b["lanes"], 4)}
            row["builds"][build] = entry
            print(f"{k['kernel']:>18} {build}: {len(instr):4d} instr " + " ".join(
                f"{c}={v['cycles_per_element']:.2f}" for c, v in entry["cores"].items()), flush=True)
        table["kernels"].append(row)
    old = {}
    if os.path.exists(args.out):
        try:
            old = json.load(open(args.out))
        except ValueError:
            old = {}
    table["stages"] = STAGES
    table["memory"] = MEMORY
    # The host validation is measured with --validate; otherwise the checked-in one is kept.
    if args.validate:
        table["validation"] = validate(table, args.app, os.path.abspath(args.scene), args.repeats, work)
    elif "validation" in old:
        table["validation"] = old["validation"]
    else:
        sys.exit("perf/mca.py: no validation in the old table: run with --validate")
    with open(args.out, "w") as f:
        json.dump(table, f, indent=2)
        f.write("\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
