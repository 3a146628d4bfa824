#!/usr/bin/env python3
"""Writes the interop fixture for tests/nn/interop_test.cpp (tooling only, never run by tests).

An 8 -> 16 -> 16 -> 2 actor (relu, relu, tanh) with seeded weights drawn like PyTorch's nn.Linear
default, saved with safetensors.numpy.save_file under the fhdrl tensor names, plus the outputs of
a few inputs computed here with numpy in float64, so the C++ side is checked against an
independent implementation.

Usage: pip install numpy safetensors && python3 scripts/make_safetensors_fixture.py [out_dir]
"""
import json
import os
import sys

import numpy as np
from safetensors.numpy import save_file

SIZES = [8, 16, 16, 2]
ACTIVATIONS = ["relu", "relu", "tanh"]


def main() -> None:
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "nn")
    os.makedirs(out_dir, exist_ok=True)
    rng = np.random.default_rng(20240607)
    tensors = {}
    for i, (fan_in, fan_out) in enumerate(zip(SIZES[:-1], SIZES[1:])):
        bound = 1.0 / np.sqrt(fan_in)
        tensors[f"layers.{i}.weight"] = rng.uniform(-bound, bound, (fan_out, fan_in)).astype(np.float32)
        tensors[f"layers.{i}.bias"] = rng.uniform(-bound, bound, (fan_out,)).astype(np.float32)
    metadata = {
        "fhdrl.layer_sizes": ",".join(str(s) for s in SIZES),
        "fhdrl.activations": ",".join(ACTIVATIONS),
        "fhdrl.source": "scripts/make_safetensors_fixture.py",
    }
    save_file(tensors, os.path.join(out_dir, "actor_8_16_16_2.safetensors"), metadata=metadata)

    inputs = rng.uniform(-2.0, 2.0, (5, SIZES[0])).astype(np.float32)
    inputs[0, :] = 0.0
    outputs = []
    for x in inputs.astype(np.float64):
        h = x
        for i, act in enumerate(ACTIVATIONS):
            h = tensors[f"layers.{i}.weight"].astype(np.float64) @ h + tensors[f"layers.{i}.bias"].astype(np.float64)
            h = np.maximum(h, 0.0) if act == "relu" else np.tanh(h)
        outputs.append(h.tolist())
    with open(os.path.join(out_dir, "actor_8_16_16_2_outputs.json"), "w", encoding="utf-8") as f:
        json.dump({"inputs": inputs.astype(np.float64).tolist(), "outputs": outputs}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
