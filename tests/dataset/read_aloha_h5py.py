"""Reads an exported ALOHA episode with h5py the way robot-learning training
code does (random access to one timestep's image, whole low-dimensional
arrays, root attributes) and prints what it read as one JSON object, for
export_test.cpp to compare with what egonav wrote.

Usage: /usr/bin/python3 read_aloha_h5py.py EPISODE.hdf5 SAMPLE [SAMPLE ...]
"""
import json
import sys

import h5py
import numpy as np


def main():
    path, samples = sys.argv[1], [int(s) for s in sys.argv[2:]]
    with h5py.File(path, "r") as root:
        images = root["/observations/images/cam_high"]
        out = {
            "sim": bool(root.attrs["sim"]),
            "sim_type": type(root.attrs["sim"]).__name__,
            "compress": bool(root.attrs.get("compress", False)),
            "instruction": root.attrs["instruction"],
            "episode_id": root.attrs["egonav_episode_id"],
            "episode_len": root["/action"].shape[0],
            "action_shape": list(root["/action"].shape),
            "qpos_shape": list(root["/observations/qpos"].shape),
            "qvel_shape": list(root["/observations/qvel"].shape),
            "base_action": root["/base_action"][()].tolist(),
            "images_shape": list(images.shape),
            "images_dtype": str(images.dtype),
            "images_chunks": list(images.chunks),
            "images_compression": images.compression,
            "cameras": sorted(root["/observations/images"].keys()),
            # The prompt in effect at each timestep, as str (h5py gives vlen strings as bytes).
            "prompts": root["/egonav/prompt"].asstr()[()].tolist(),
        }
        # One timestep at a time, as a dataset's __getitem__ reads them.
        out["images"] = {}
        for t in samples:
            image = images[t]
            out["images"][str(t)] = {
                "shape": list(image.shape),
                "byte_sum": int(image.astype(np.uint64).sum()),
                "centre_rgb": image[image.shape[0] // 2, image.shape[1] // 2].tolist(),
            }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
