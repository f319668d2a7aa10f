"""CasADi (IPOPT) peer: minimum-time transcriptions of the pitch-model problem.

Problem (the thesis's Figure 5 case): J x'' + B x' = u, J = 1, B = 0,
|u| <= 1, from (2, -1) to (3, 0) in minimum time; the exact answer is
tf = 1 + 2 sqrt(1.5) (shared/oracles.md). Direct multiple shooting with RK4
on N intervals of equal length tf/N, tf free. Prints one JSON object with the
median solve time and the final-time error against the closed form.

usage: python3 mintime_casadi.py [N] [REPEATS]
"""

import json
import math
import sys
import time

import casadi as ca

EXACT_TF = 1 + 2 * math.sqrt(1.5)


def solve(n):
    opti = ca.Opti()
    x = opti.variable(2, n + 1)
    u = opti.variable(1, n)
    tf = opti.variable()
    h = tf / n

    def f(xk, uk):
        return ca.vertcat(xk[1], uk)  # J = 1, B = 0

    for k in range(n):
        xk, uk = x[:, k], u[:, k]
        k1 = f(xk, uk)
        k2 = f(xk + h / 2 * k1, uk)
        k3 = f(xk + h / 2 * k2, uk)
        k4 = f(xk + h * k3, uk)
        opti.subject_to(x[:, k + 1] == xk + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4))
    opti.subject_to(opti.bounded(-1, u, 1))
    opti.subject_to(x[:, 0] == ca.vertcat(2, -1))
    opti.subject_to(x[:, n] == ca.vertcat(3, 0))
    opti.subject_to(tf >= 0.1)
    opti.set_initial(tf, 4.0)
    opti.minimize(tf)
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes"})
    sol = opti.solve()
    return float(sol.value(tf))


def main(n, repeats):
    times, tf = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        tf = solve(n)
        times.append(time.perf_counter() - t0)
    times.sort()
    print(json.dumps({"peer": "casadi", "intervals": n, "median_s": times[len(times) // 2],
                      "final_time": tf, "final_time_error": abs(tf - EXACT_TF)}))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 100, int(sys.argv[2]) if len(sys.argv) > 2 else 3)
