"""NumPy peer: the Chapter III closed loop Monte Carlo, vectorized over samples.

Same problem and discretization as the Rust engine's thesis scheme: the
Riccati equation (Eq. 3.7) integrated backward by RK4 at 0.1 s, the gain
u = -(R12 x1 + R22 x2)/K held over each 0.1 s step, RK4 with the step's
noise held constant (variance W/dt, W = I), and the minimum of |x|/0.1 on
the step grid (Eq. 3.9). Prints one JSON object.

usage: python3 mc_numpy.py SAMPLES [K] [SEED]
"""

import json
import sys
import time

import numpy as np

A = np.array([[0.0, 1.0], [-2.0, -3.0]])
B = np.array([[0.0], [1.0]])
DT, STEPS, RHO0, RADIUS = 0.1, 30, 3.0, 0.1


def gains(k):
    """Riccati gains g_k = B' R(t_k) / K on the grid, by RK4 backward from R(3) = 0."""
    def f(r):
        return -(r @ A + A.T @ r - r @ B @ B.T @ r / k + np.eye(2))

    r = np.zeros((2, 2))
    out = np.zeros((STEPS, 2))
    for step in reversed(range(STEPS)):
        h = -DT
        k1 = f(r)
        k2 = f(r + k1 * h / 2)
        k3 = f(r + k2 * h / 2)
        k4 = f(r + k3 * h)
        r = r + (k1 + 2 * k2 + 2 * k3 + k4) * h / 6
        out[step] = (B.T @ r / k).ravel()
    return out


def step_maps(g):
    """Per-step affine maps x+ = F x + G w of RK4 on x' = (A - B g) x + w with w held."""
    maps = []
    for gk in g:
        acl = A - B @ gk[None, :]
        i = np.eye(2)
        h = DT
        # RK4 on a linear system with held input: x+ = P x + Q w.
        p = i + h * acl + h**2 / 2 * acl @ acl + h**3 / 6 * acl @ acl @ acl + h**4 / 24 * np.linalg.matrix_power(acl, 4)
        q = h * (i + h / 2 * acl + h**2 / 6 * acl @ acl + h**3 / 24 * acl @ acl @ acl)
        maps.append((p, q / np.sqrt(DT)))  # w = z / sqrt(dt), z standard normal
    return maps


def run(samples, k, seed):
    maps = step_maps(gains(k))
    rng = np.random.default_rng(seed)
    hits = 0
    chunk = 1 << 16
    done = 0
    start = time.perf_counter()
    threshold = (RHO0 * RADIUS) ** 2
    while done < samples:
        n = min(chunk, samples - done)
        # Elementwise on the two state components: faster than (n x 2) @ (2 x 2).
        x1 = np.ones(n)
        x2 = np.ones(n)
        best = x1 * x1 + x2 * x2
        for p, q in maps:
            z = rng.standard_normal((2, n))
            y1 = p[0, 0] * x1 + p[0, 1] * x2 + q[0, 0] * z[0] + q[0, 1] * z[1]
            x2 = p[1, 0] * x1 + p[1, 1] * x2 + q[1, 0] * z[0] + q[1, 1] * z[1]
            x1 = y1
            np.minimum(best, x1 * x1 + x2 * x2, out=best)
        hits += int(np.count_nonzero(best <= threshold))
        done += n
    elapsed = time.perf_counter() - start
    return {
        "peer": "numpy",
        "samples": samples,
        "k": k,
        "probability": hits / samples,
        "seconds": elapsed,
        "sample_steps_per_s": samples * STEPS / elapsed,
    }


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    k = float(sys.argv[2]) if len(sys.argv) > 2 else 60.0
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    print(json.dumps(run(n, k, seed)))
