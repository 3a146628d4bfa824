#!/usr/bin/env python3
"""Writes the seed corpora of the libFuzzer targets into fuzz/corpus/<target>/ (small files only).

Run from the repository root: python3 fuzz/make_seed_corpus.py. An input a fuzz run found that
crashed is added by hand beside these (named crash-*) and stays: scripts/fuzz.sh replays every
corpus file first, and the ctest FuzzCorpus.* (tests/fuzz_corpus/) replays them in every build.
"""
import json
import os
import struct
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(target, name, data):
    os.makedirs(os.path.join(ROOT, target), exist_ok=True)
    with open(os.path.join(ROOT, target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def map_yaml(image, extra=""):
    return (f"image: {image}\nresolution: 0.05\norigin: [-1.0, 2.5, 0.0]\nnegate: 0\n"
            f"occupied_thresh: 0.65\nfree_thresh: 0.196\n{extra}")


def png(width, height, rows):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def maps():
    pixels = [[0, 254, 205, 100], [254, 254, 0, 205], [10, 200, 210, 255]]
    p5 = b"P5\n# a comment\n4 3\n255\n" + bytes(sum(pixels, []))
    p2 = "P2\n4 3\n255\n" + "\n".join(" ".join(map(str, r)) for r in pixels) + "\n"
    put("map_loader", "p5_trinary", map_yaml("image.pgm").encode() + b"\0" + p5)
    put("map_loader", "p2_scale", map_yaml("image.pgm", "mode: scale\n").encode() + b"\0" + p2.encode())
    put("map_loader", "p5_raw_negate", map_yaml("image.pgm", "mode: raw\n").replace("negate: 0", "negate: 1").encode()
        + b"\0" + p5)
    put("map_loader", "p5_16bit", map_yaml("image.pgm").encode() + b"\0" + b"P5 2 2 65535\n" + bytes(8))
    put("map_loader", "png_gray", map_yaml("image.png").encode() + b"\0" + png(4, 3, pixels))
    put("map_loader", "flow_style", b"{image: image.pgm, resolution: 0.1, origin: [0, 0, 0.3], negate: 0, "
        b"occupied_thresh: 0.65, free_thresh: 0.2}\0" + p5)


def safetensors():
    def file(tensors, metadata=None):
        header, data = {}, b""
        if metadata:
            header["__metadata__"] = metadata
        for name, (dtype, shape, payload) in tensors.items():
            header[name] = {"dtype": dtype, "shape": shape, "data_offsets": [len(data), len(data) + len(payload)]}
            data += payload
        text = json.dumps(header).encode()
        return struct.pack("<Q", len(text)) + text + data
    f32 = lambda *v: struct.pack(f"<{len(v)}f", *v)
    put("safetensors", "two_layers", file({"layers.0.weight": ("F32", [2, 3], f32(1, 2, 3, 4, 5, 6)),
                                          "layers.0.bias": ("F32", [2], f32(0.5, -0.5))},
                                         {"fhdrl.obs.beams": "20", "format": "pt"}))
    put("safetensors", "dtypes", file({"a": ("F64", [2], struct.pack("<2d", 1.0, -2.0)),
                                      "b": ("F16", [2], struct.pack("<2H", 0x3C00, 0xC000)),
                                      "c": ("BF16", [1, 1], struct.pack("<H", 0x3F80)),
                                      "s": ("F32", [], f32(3.0))}))
    put("safetensors", "empty", file({}))


def configs():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    put("exploration_config", "small", "heuristic:\n  selector: fh\n  alpha: 1.6\n  beta: 4.9\n  gamma: 0.4\n"
        "loop:\n  control_hz: 10\n  time_limit_s: 600\nmapping:\n  backend: 'logodds'\n")
    put("exploration_config", "flow", "{obstacles: {count: 2}, lidar: {noise_stddev: 0.01}, "
        "td3_controller: {goal_mode: frontier, dynamic_shield: {enabled: false}}}\n")
    put("exploration_config", "empty", "")
    with open(os.path.join(here, "configs", "default.yaml"), "rb") as f:
        put("exploration_config", "shipped_default", f.read())
    with open(os.path.join(here, "configs", "td3.yaml"), "rb") as f:
        put("training_config", "shipped_td3", f.read())
    put("training_config", "small", "td3:\n  gamma: 0.99\n  batch_size: 64\ntraining:\n  total_steps: 1000\n")


if __name__ == "__main__":
    maps()
    safetensors()
    configs()
