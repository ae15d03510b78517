"""Evaluations three embedded Runge-Kutta pairs take on trial B, with the
same step-size control as core/src/integrator.rs (Hairer's PI control,
SAFETY 0.9, factors clamped to [0.2, 10], the HINIT first step, the error
norm of HNW eq. II.4.11): the measurement behind docs/design.md's answer
("Tried and not kept") to whether a higher-order pair would take fewer
evaluations. Not part of the build or the tests; needs
numpy (the venv `cargo xtask bench-core` makes has it).

    python3 bench/rk_pairs_trial_b.py

A model, not the core: the right-hand side is bench/scipy_trial_b.py's
(no projection of k_hat), and the contact onset is located on the cubic
Hermite interpolant of a step's ends (not the pair's own dense output) and
restarted there, as the core restarts at its events. Its DP5 row is
therefore near, not equal to, `forcetrack bench`'s (trial B at ode45's
tolerances: 103 + 11 steps and 687 evaluations here, 109 + 13 and 735
there): compare the pairs with each other.

Pairs:
- DP5: J. R. Dormand, P. J. Prince, J. Comput. Appl. Math. 6 (1980) 19-26
  (the core's and scipy's RK45).
- Tsit5: Ch. Tsitouras, "Runge-Kutta pairs of order 5(4) satisfying only
  the first column simplifying assumption", Comput. Math. Appl. 62 (2011)
  770-775 (the error weights with the sign of the last one as corrected
  in later implementations: they sum to 0).
- Vern6: J. H. Verner's "most efficient" 6(5) pair, Numer. Algorithms 53
  (2010) 383-396: 9 stages, the last evaluated at the new point (FSAL), so
  8 evaluations a step; its 5th-order interpolant needs a 10th stage
  (c = 1/2) in every step that is interpolated.
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from scipy_trial_b import rhs, xe  # noqa: E402


def f(t, y):
    return np.array(rhs(t, y))


def dp5():
    c = [0, 1/5, 3/10, 4/5, 8/9, 1, 1]
    A = [[], [1/5], [3/40, 9/40], [44/45, -56/15, 32/9],
         [19372/6561, -25360/2187, 64448/6561, -212/729],
         [9017/3168, -355/33, 46732/5247, 49/176, -5103/18656],
         [35/384, 0, 500/1113, 125/192, -2187/6784, 11/84]]
    e = [71/57600, 0, -71/16695, 71/1920, -17253/339200, 22/525, -1/40]
    return dict(c=c, A=A, e=e, expo=0.2, name="DP5")


def tsit5():
    c = [0, .161, .327, .9, .9800255409045097, 1., 1.]
    a = np.zeros((7, 7))
    a[1, 0] = c[1]
    a[2, 1] = 0.3354806554923570; a[2, 0] = c[2] - a[2, 1]
    a[3, 1] = -6.359448489975075; a[3, 2] = 4.362295432869581; a[3, 0] = c[3] - a[3, 2] - a[3, 1]
    a[4, 1] = -11.74888356406283; a[4, 2] = 7.495539342889836; a[4, 3] = -0.09249506636175525; a[4, 0] = c[4] - a[4, 3] - a[4, 2] - a[4, 1]
    a[5, 1] = -12.92096931784711; a[5, 2] = 8.159367898576159; a[5, 3] = -0.071584973281401; a[5, 4] = -0.02826905039406838; a[5, 0] = c[5] - a[5, 4] - a[5, 3] - a[5, 2] - a[5, 1]
    a[6, :6] = [.09646076681806523, .01, .4798896504144996, 1.379008574103742, -3.290069515436081, 2.324710524099774]
    e = [0.00178001105222577714, 0.0008164344596567469, -0.007880878010261995, 0.1447110071732629, -0.5823571654525552, 0.45808210592918697, -1/66]
    return dict(c=c, A=[list(a[i, :i]) for i in range(7)], e=e, expo=0.2, name="Tsit5")


def vern6():
    c = [0, 0.06, 0.9593333333333333333e-1, 0.1439, 0.4973, 0.9725, 0.9995, 1.0, 1.0]
    A = [[], [0.06], [0.1923996296296296296e-1, 0.7669337037037037037e-1], [0.35975e-1, 0.0, 0.107925],
         [1.318683415233148260919747276431735612861, 0.0, -5.042058063628562225427761634715637693344, 4.220674648395413964508014358283902080483],
         [-41.87259166432751461803757780644346812905, 0.0, 159.4325621631374917700365669070346830453, -122.1192135650100309202516203389242140663, 5.531743066200053768252631238332999150076],
         [-54.43015693531650433250642051294142461271, 0.0, 207.0672513650184644273657173866509835987, -158.6108137845899991828742424365058599469, 6.991816585950242321992597280791793907096, -0.1859723106220323397765171799549294623692e-1],
         [-54.66374178728197680241215648050386959351, 0.0, 207.9528062553893734515824816699834244238, -159.2889574744995071508959805871426654216, 7.018743740796944434698170760964252490817, -0.1833878590504572306472782005141738268361e-1, -0.5119484997882099077875432497245168395840e-3],
         [0.3438957868357036009278820124728322386520e-1, 0.0, 0.0, 0.2582624555633503404659558098586120858767, 0.4209371189673537150642551514069801967032, 4.405396469669310170148836816197095664891, -176.4831190242986576151740942499002125029, 172.3641334014150730294022582711902413315]]
    e = [0.01471009780025453721628034803242903449959, 0, 0, -0.03315123261169792512581627780462455292820, 0.04853110633560248887893970109775854455210, -3.598817244670423399385420635297573866747, 176.4831190242986576151740942499002125029, -172.9712528905928690091695534177158630437, 0.05686113944047569241147603178766138153594]
    return dict(c=c, A=A, e=e, expo=1/6, name="Vern6")


def norm(v, a, b, rtol, atol):
    """Weighted RMS norm, weights atol + rtol max(|a|, |b|) (HNW eq. II.4.11)."""
    scale = atol + rtol * np.maximum(abs(a), abs(b))
    return np.sqrt(np.mean((v / scale) ** 2))


def initial_step(y, fy, order, rtol, atol, t_end):
    """Hairer's HINIT; returns (h, evaluations it took)."""
    d0, d1 = norm(y, y, y, rtol, atol), norm(fy, y, y, rtol, atol)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, t_end)
    f1 = f(h0, y + h0 * fy)
    d2 = norm(f1 - fy, y, y, rtol, atol) / h0
    if max(d1, d2) <= 1e-15:
        h1 = max(h0 * 1e-3, 1e-6)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1 / order)
    return min(100 * h0, h1, t_end), 1


def contact_onset(t0, y0, f0, t1, y1, f1):
    """Where x crosses x_e inside a step, on the cubic Hermite interpolant
    of its ends (bisection): (t, y) there."""
    h = t1 - t0

    def hermite(theta):
        t2, t3 = theta * theta, theta * theta * theta
        return ((2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + theta) * h * f0
                + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * h * f1)

    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if (hermite(mid)[0] > xe) == (y0[0] > xe):
            lo = mid
        else:
            hi = mid
    return t0 + hi * h, hermite(hi)


def run(tableau, rtol=1e-3, atol=1e-6, t_end=5.0, beta=0.04):
    """Trial B from t = 0 to t_end: (accepted, rejected, evaluations, y_end)."""
    c, a, e = tableau["c"], tableau["A"], np.array(tableau["e"])
    stages = len(c)
    # Hairer's PI control: h_new = h * 0.9 * err^-expo1 * err_prev^beta.
    expo1 = tableau["expo"] - beta * 0.75
    t, y = 0.0, np.array([0.09, 0.0, 37.5, 7.5])
    fy = f(t, y)
    h, evals = initial_step(y, fy, 1 / tableau["expo"], rtol, atol, t_end)
    evals += 1
    accepted = rejected = 0
    err_prev, just_rejected = 1e-4, False
    while t < t_end:
        if h >= (t_end - t) * (1 - 1e-12):
            h = t_end - t
        k = [fy]
        for i in range(1, stages):
            y_stage = y + h * sum(aij * kj for aij, kj in zip(a[i], k))
            k.append(f(t + c[i] * h, y_stage))
        evals += stages - 1
        # FSAL: the last stage's input is the new solution.
        y_new = y + h * sum(aij * kj for aij, kj in zip(a[-1], k))
        err = norm(h * sum(ei * ki for ei, ki in zip(e, k)), y, y_new, rtol, atol)
        if err > 1:
            rejected += 1
            just_rejected = True
            h *= max(0.2, 0.9 * err ** -expo1)
            continue
        h_next = h * min(10, max(0.2, 0.9 * err ** -expo1 * err_prev ** beta))
        if just_rejected:
            h_next = min(h_next, h)
        err_prev, just_rejected = max(err, 1e-4), False
        t0, y0, f0 = t, y, fy
        t, y, fy = t + h, y_new, k[-1]
        accepted += 1
        if (y0[0] > xe) != (y[0] > xe):
            t, y = contact_onset(t0, y0, f0, t, y, fy)
            fy = f(t, y)
            evals += 1
        h = h_next
    return accepted, rejected, evals, y


def main():
    for rtol, atol in ((1e-3, 1e-6), (1e-6, 1e-9), (1e-9, 1e-12)):
        for tab in (dp5(), tsit5(), vern6()):
            acc, rej, ev, y = run(tab, rtol, atol)
            line = f"{tab['name']:6} rtol={rtol:g} accepted={acc} rejected={rej} rhs_evals={ev}"
            if tab["name"] == "Vern6":
                # Its 5th-order interpolant needs one more stage (c = 1/2) in
                # every step that is interpolated (the trace, the events'
                # bounds and the metrics interpolate every step).
                line += f" with_dense_stage={ev + acc}"
            print(line + f" x_end={y[0]:.9f}")


if __name__ == "__main__":
    main()
