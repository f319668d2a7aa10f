"""SciPy peer: algebraic Riccati equations of shared/oracles.md (CAREX 1, 2 and
MATLAB's care example) by scipy.linalg.solve_continuous_are; prints one JSON
object with the median time per solve and the error against the closed forms.

usage: python3 care_scipy.py [REPEATS]
"""

import json
import sys
import time

import numpy as np
from scipy.linalg import solve_continuous_are

CASES = [
    # (A, B, Q, R, exact X)
    (np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]), np.diag([1.0, 2.0]), np.array([[1.0]]),
     np.array([[2.0, 1.0], [1.0, 2.0]])),
    (np.array([[4.0, 3.0], [-4.5, -3.5]]), np.array([[1.0], [-1.0]]), np.array([[9.0, 6.0], [6.0, 4.0]]),
     np.array([[1.0]]), (1 + np.sqrt(2)) * np.array([[9.0, 6.0], [6.0, 4.0]])),
]


def main(repeats):
    rows = []
    for a, b, q, r, exact in CASES:
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            x = solve_continuous_are(a, b, q, r)
            times.append(time.perf_counter() - t0)
        rows.append({"median_us": float(np.median(times) * 1e6),
                     "max_abs_error": float(np.max(np.abs(x - exact)))})
    print(json.dumps({"peer": "scipy", "cases": rows}))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
