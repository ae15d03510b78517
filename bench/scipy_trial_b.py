"""Trial B with scipy's solve_ivp (RK45 = Dormand-Prince 5(4)) at ode45's
defaults, timed: the notebook baseline `cargo xtask bench-core` compares
`forcetrack bench` with (docs/benchmarks.md). Not part of the build or the tests; needs numpy and scipy.

    python3 bench/scipy_trial_b.py [runs]

Same model as core/ (docs/model.md): state x, v, k_hat, b_hat; timed with the
contact onset located as an event (as forcetrack does) and without.
"""
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

m, b, ke, be, n = 1.0, 0.05, 50.0, 10.0, 1.8
mt, bt, kt, alpha, beta, K, xe, fd = 1.0, 2.0, 1.0, 1e-7, 1e-5, 25.0, 0.1, 1.0


def rhs(t, y):
    x, v, k_hat, b_hat = y
    if x > xe:
        depth, rate = x - xe, v
        dn = depth**n
    else:
        depth, rate, dn = 0.0, 0.0, 0.0
    f_e = max(dn * (ke + be * rate), 0.0)
    f_e_hat = dn * (k_hat + b_hat * rate)
    ratio = fd / k_hat
    pen = ratio ** (1.0 / n)
    e = x - (xe + pen)
    sigma = mt * v + bt * e
    k_rate = -mt * sigma * dn / (m * alpha)
    b_rate = -mt * sigma * dn * rate / (m * beta)
    xr_rate = (pen / ratio) * (-fd * k_rate) / (n * k_hat * k_hat)
    e_rate = v - xr_rate
    gamma = -K * sigma + kt * e
    f_in = (m / mt) * (-bt * e_rate - kt * e + gamma) + f_e_hat + b * v
    return [v, (f_in - f_e - b * v) / m, k_rate, b_rate]


def contact(t, y):
    return y[0] - xe


def solve(events):
    return solve_ivp(rhs, (0.0, 5.0), [0.09, 0.0, 37.5, 7.5], method="RK45",
                     rtol=1e-3, atol=1e-6, events=contact if events else None)


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 50
    for events in (True, False):
        sol = solve(events)
        times = []
        for _ in range(runs):
            start = time.perf_counter()
            solve(events)
            times.append(time.perf_counter() - start)
        print(f"events={events} runs={runs} per_run_us={np.median(times) * 1e6:.0f} "
              f"rhs_evals={sol.nfev} x_end={sol.y[0][-1]:.6f}")


if __name__ == "__main__":
    main()
