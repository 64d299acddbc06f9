#!/usr/bin/python3
"""numpy.linalg.eigvals on the iteration matrices oilc bench wrote, for a side-by-side timing.

Input: a binary file of int64 count, int64 dimension, then count row-major float64 matrices.
Output (stdout): one JSON object with the seconds per matrix and the spectral radii.
"""
import json
import sys
import time

import numpy as np


def main(path):
    with open(path, "rb") as f:
        count, dim = np.frombuffer(f.read(16), dtype=np.int64)
        data = np.frombuffer(f.read(), dtype=np.float64)
    matrices = data.reshape(int(count), int(dim), int(dim))
    radii = []
    start = time.perf_counter()
    for a in matrices:
        radii.append(float(np.max(np.abs(np.linalg.eigvals(a)))))
    elapsed = time.perf_counter() - start
    json.dump({"numpy": np.__version__, "matrices": int(count), "dimension": int(dim),
               "seconds_per_matrix": elapsed / int(count), "spectral_radii": radii}, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])
