#!/usr/bin/env python3
"""Composes the showcase scene (README "Showcase"): the paper's Figures 4 and 5, a character
walking in the rain while its clothes get wet.

From ../shared it takes Cesium Man (assets/CesiumMan: a man in a bodysuit, skinned, a 2 s walk
cycle in place; "Cesium Man" (c) 2017 Cesium, CC BY 4.0 with trademark limitations) and the
bench's sun (bench/drape.gltf). It writes into --out:

  showcase.gltf    the character (its nodes, skin, walk, texture), a ground, a camera, the
                   bench's sun, a reflection probe around the character, the wet material on
                   the bodysuit (material.extras.wet_cloth) and the rain (root extras.rain)
  CesiumMan0.bin, CesiumMan.jpg   copies of the character's buffer and texture (a scene reads
                   files only at or below its own folder)
  ground.bin       the ground's vertices and indices

The walk plays while the wetting time t runs (wetcloth animate --animation Walk --from 0 --to 1);
the HDR environment of probe mode is given to wetcloth (--mode probe --env FILE), not written
here. Python's standard library only.
"""

import argparse
import copy
import json
import math
import os
import shutil
import struct
import sys

# The wet material on the bodysuit (README "Material parameters"; names as in the bench's
# wet_cotton). Prints of about 2 cm on a 1.5 m figure: mask_frequency 36 per metre.
WET_CLOTH = {
    "mask_frequency": 36.0,
    "mask_octaves": 2,
    "mask_gain": 0.5,
    "anim_frequency": 3.0,
    "drift": [0.3, 0.2, 0.1],
    "f": 2.0,
    "dark_color": [0.03, 0.03, 0.035],
    "beta": 0.7,
    "roughness_dry": 0.9,
    "roughness_wet": 0.15,
    "specular_dry": 0.3,
    "specular_wet": 1.0,
    "k_d": 1.0,
    "k_s": 1.0,
    "time": 0.0,
}

# Root extras.rain (the schema the rain stage reads): drops per cubic metre, fall speed (m/s),
# wind (m/s), streak width (m), brightness, seed.
RAIN = {"density": 30.0, "speed": 8.0, "wind": [0.6, 0.0, 0.2], "width": 0.004, "brightness": 1.0, "seed": 7}

GROUND_HALF = 6.0  # metres: the ground is 12 m x 12 m, centred under the character
GROUND_QUADS = 8


class ComposeError(Exception):
    pass


def read_json(path, what):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise ComposeError(f"{path}: no such file ({what}; give the shared folder with --shared DIR)") from None
    except (OSError, ValueError) as e:
        raise ComposeError(f"{path}: cannot read {what} ({e})") from None


def look_at_rotation(eye, target):
    """Unit quaternion (x, y, z, w) turning a glTF camera (looking down -Z, +Y up) at `target`."""
    fx, fy, fz = (target[i] - eye[i] for i in range(3))
    n = math.sqrt(fx * fx + fy * fy + fz * fz)
    fx, fy, fz = fx / n, fy / n, fz / n
    # Right = forward x up(0,1,0); up' = right x forward. Columns of the rotation: right, up', -forward.
    rx, ry, rz = -fz, 0.0, fx
    n = math.sqrt(rx * rx + rz * rz)
    rx, rz = rx / n, rz / n
    ux, uy, uz = ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx
    m = [[rx, ux, -fx], [ry, uy, -fy], [rz, uz, -fz]]  # m[row][col]
    # Shepperd's method for the matrix-to-quaternion conversion.
    trace = m[0][0] + m[1][1] + m[2][2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = [(m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, 0.25 * s]
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2])
        q = [0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s]
    elif m[1][1] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2])
        q = [(m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1])
        q = [(m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s, (m[1][0] - m[0][1]) / s]
    n = math.sqrt(sum(c * c for c in q))
    return [c / n for c in q]


def ground_buffer():
    """A flat grid at y = 0: positions, normals, uvs (float32) and uint16 indices."""
    n = GROUND_QUADS
    positions, normals, uvs, indices = [], [], [], []
    for j in range(n + 1):
        for i in range(n + 1):
            x = -GROUND_HALF + 2.0 * GROUND_HALF * i / n
            z = -GROUND_HALF + 2.0 * GROUND_HALF * j / n
            positions += [x, 0.0, z]
            normals += [0.0, 1.0, 0.0]
            uvs += [i / n * 4.0, j / n * 4.0]
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            b, c, d = a + 1, a + n + 1, a + n + 2
            indices += [a, c, b, b, c, d]  # counter-clockwise seen from above (+Y)
    blob = struct.pack(f"<{len(positions)}f", *positions)
    blob += struct.pack(f"<{len(normals)}f", *normals)
    blob += struct.pack(f"<{len(uvs)}f", *uvs)
    blob += struct.pack(f"<{len(indices)}H", *indices)
    blob += b"\0" * (-len(blob) % 4)
    count = (n + 1) * (n + 1)
    return blob, count, len(indices)


def compose(shared, out, rain, character_yaw):
    src_dir = os.path.join(shared, "assets", "CesiumMan")
    character = read_json(os.path.join(src_dir, "CesiumMan.gltf"), "the character Cesium Man")
    bench = read_json(os.path.join(shared, "bench", "drape.gltf"), "the bench scene, for its sun")
    for name in ("CesiumMan0.bin", "CesiumMan.jpg"):
        if not os.path.isfile(os.path.join(src_dir, name)):
            raise ComposeError(f"{os.path.join(src_dir, name)}: no such file (Cesium Man's buffer or texture)")

    doc = copy.deepcopy(character)
    doc["asset"] = {"version": "2.0", "generator": "wetcloth examples/showcase/compose.py",
                    "copyright": "Cesium Man (c) 2017 Cesium, CC BY 4.0 with trademark limitations"}
    if len(doc.get("animations", [])) != 1 or len(doc.get("materials", [])) != 1:
        raise ComposeError(f"{src_dir}/CesiumMan.gltf: expected one animation and one material")
    doc["animations"][0]["name"] = "Walk"
    suit = doc["materials"][0]
    suit.setdefault("extras", {})["wet_cloth"] = dict(WET_CLOTH)

    # The character's root (node 0, Z-up to Y-up) under a node that turns it to face the camera.
    roots = doc["scenes"][doc.get("scene", 0)]["nodes"]
    nodes = doc["nodes"]
    turn = math.radians(character_yaw)
    nodes.append({"name": "character", "children": list(roots),
                  "rotation": [0.0, math.sin(turn / 2), 0.0, math.cos(turn / 2)]})
    scene_nodes = [len(nodes) - 1]

    # The ground.
    blob, vertex_count, index_count = ground_buffer()
    buffer = len(doc["buffers"])
    doc["buffers"].append({"uri": "ground.bin", "byteLength": len(blob)})
    views = doc["bufferViews"]
    accessors = doc["accessors"]
    offset = 0

    def view(length, target):
        nonlocal offset
        views.append({"buffer": buffer, "byteOffset": offset, "byteLength": length, "target": target})
        offset += length
        return len(views) - 1

    h = GROUND_HALF
    accessors.append({"bufferView": view(vertex_count * 12, 34962), "componentType": 5126, "count": vertex_count,
                      "type": "VEC3", "min": [-h, 0.0, -h], "max": [h, 0.0, h]})
    position = len(accessors) - 1
    accessors.append({"bufferView": view(vertex_count * 12, 34962), "componentType": 5126, "count": vertex_count,
                      "type": "VEC3"})
    normal = len(accessors) - 1
    accessors.append({"bufferView": view(vertex_count * 8, 34962), "componentType": 5126, "count": vertex_count,
                      "type": "VEC2"})
    uv = len(accessors) - 1
    accessors.append({"bufferView": view(index_count * 2, 34963), "componentType": 5123, "count": index_count,
                      "type": "SCALAR"})
    indices = len(accessors) - 1
    doc["materials"].append({"name": "ground", "pbrMetallicRoughness": {
        "baseColorFactor": [0.16, 0.16, 0.17, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.7}})
    doc["meshes"].append({"name": "ground", "primitives": [{
        "attributes": {"POSITION": position, "NORMAL": normal, "TEXCOORD_0": uv}, "indices": indices,
        "material": len(doc["materials"]) - 1}]})
    nodes.append({"name": "ground", "mesh": len(doc["meshes"]) - 1})
    scene_nodes.append(len(nodes) - 1)

    # The camera: a 3/4 view from the front, a little above the chest, 16:9.
    eye, target = [1.7, 1.1, 2.2], [0.0, 0.74, 0.0]
    doc["cameras"] = [{"type": "perspective", "perspective": {
        "yfov": 0.68, "aspectRatio": 16.0 / 9.0, "znear": 0.05, "zfar": 60.0}}]
    nodes.append({"name": "camera", "camera": 0, "translation": eye, "rotation": look_at_rotation(eye, target)})
    scene_nodes.append(len(nodes) - 1)

    # The bench's sun: its light and its node's rotation, as drape.gltf has them.
    bench_lights = bench.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    sun_nodes = [n for n in bench.get("nodes", []) if "KHR_lights_punctual" in n.get("extensions", {})]
    if not bench_lights or not sun_nodes:
        raise ComposeError(f"{shared}/bench/drape.gltf: has no KHR_lights_punctual sun")
    sun_node = sun_nodes[0]
    light = bench_lights[sun_node["extensions"]["KHR_lights_punctual"]["light"]]
    doc.setdefault("extensions", {})["KHR_lights_punctual"] = {"lights": [copy.deepcopy(light)]}
    used = doc.setdefault("extensionsUsed", [])
    if "KHR_lights_punctual" not in used:
        used.append("KHR_lights_punctual")
    nodes.append({"name": "sun", "rotation": sun_node["rotation"],
                  "extensions": {"KHR_lights_punctual": {"light": 0}}})
    scene_nodes.append(len(nodes) - 1)

    # A reflection probe around the character (probe mode bakes it from the environment).
    nodes.append({"name": "probe", "translation": [0.0, 0.85, 0.0],
                  "extras": {"reflection_probe": {"extent": [2.0, 2.0, 2.0]}}})
    scene_nodes.append(len(nodes) - 1)

    doc["scenes"] = [{"name": "showcase", "nodes": scene_nodes}]
    doc["scene"] = 0
    extras = {"ambient_radiance": bench.get("extras", {}).get("ambient_radiance", [0.18, 0.2, 0.24]),
              "exposure": 1.0}
    if rain:
        extras["rain"] = dict(RAIN)
    doc["extras"] = extras

    os.makedirs(out, exist_ok=True)
    for name in ("CesiumMan0.bin", "CesiumMan.jpg"):
        shutil.copyfile(os.path.join(src_dir, name), os.path.join(out, name))
    with open(os.path.join(out, "ground.bin"), "wb") as f:
        f.write(blob)
    path = os.path.join(out, "showcase.gltf")
    staged = path + ".tmp"
    with open(staged, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    os.replace(staged, path)
    return path


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    default_shared = os.environ.get("WETCLOTH_SHARED_DIR", os.path.join(here, "..", "..", "..", "shared"))
    p = argparse.ArgumentParser(description="Compose the showcase scene (README \"Showcase\").")
    p.add_argument("--shared", default=default_shared,
                   help="the shared folder holding assets/ and bench/ (default: $WETCLOTH_SHARED_DIR, else ../shared)")
    p.add_argument("--out", required=True, help="folder for showcase.gltf and the files it reads")
    p.add_argument("--no-rain", action="store_true", help="leave extras.rain out")
    p.add_argument("--yaw", type=float, default=-60.0,
                   help="the character's turn about +Y in degrees (default -60: facing the camera's side)")
    args = p.parse_args(argv)
    if not math.isfinite(args.yaw):
        print("compose.py: --yaw must be a finite number of degrees", file=sys.stderr)
        return 2
    try:
        path = compose(args.shared, args.out, not args.no_rain, args.yaw)
    except ComposeError as e:
        print(f"compose.py: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"compose.py: {args.out}: cannot write ({e.strerror or e})", file=sys.stderr)
        return 1
    print(f"wrote {path} (Cesium Man walking, {'rain' if not args.no_rain else 'no rain'}, wet bodysuit)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
