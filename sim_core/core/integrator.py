"""Fixed-step classical Runge–Kutta over the compiled right-hand side."""

import math

import numpy as np
from numba import njit

from . import layout as L
from .dynamics import WORK_SHAPE, rhs

# integration status codes
OK = 0
NOT_FINITE = 1  # a state component became NaN or infinite
MASS_MATRIX = 2  # the mass matrix stopped being positive definite
RUNAWAY = 3  # speed or rotation rate beyond any physical glider: the run diverged

MAX_SPEED = 50.0  # m/s
MAX_RATE = 50.0  # rad/s


class Scratch:
    """Work arrays for one integration, allocated once per vehicle and reused every step."""

    def __init__(self, n_state: int, n_masses: int) -> None:
        self.k = np.zeros((5, n_state))
        self.work = np.zeros(WORK_SHAPE)
        self.mass = np.zeros((3, max(n_masses, 1), 3))

    def arrays(self) -> tuple:
        return self.k, self.work, self.mass[0], self.mass[1], self.mass[2]


@njit(cache=True)
def step(t, x, u, dt, vp, ep, k, work, mpos, mvel, macc):
    """Advance x in place by one RK4 step; returns a status code."""
    n = x.shape[0]
    k1, k2, k3, k4, xt = k[0], k[1], k[2], k[3], k[4]
    ok = rhs(t, x, u, vp, ep, k1, work, mpos, mvel, macc)
    for i in range(n):
        xt[i] = x[i] + 0.5 * dt * k1[i]
    ok &= rhs(t + 0.5 * dt, xt, u, vp, ep, k2, work, mpos, mvel, macc)
    for i in range(n):
        xt[i] = x[i] + 0.5 * dt * k2[i]
    ok &= rhs(t + 0.5 * dt, xt, u, vp, ep, k3, work, mpos, mvel, macc)
    for i in range(n):
        xt[i] = x[i] + dt * k3[i]
    ok &= rhs(t + dt, xt, u, vp, ep, k4, work, mpos, mvel, macc)
    if not ok:
        return MASS_MATRIX
    finite = True
    for i in range(n):
        x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        finite &= math.isfinite(x[i])
    if not finite:
        return NOT_FINITE
    qn = math.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
    for i in range(L.X_QUAT, L.X_QUAT + 4):
        x[i] /= qn
    speed = math.sqrt(x[7] * x[7] + x[8] * x[8] + x[9] * x[9])
    rate = math.sqrt(x[10] * x[10] + x[11] * x[11] + x[12] * x[12])
    if speed > MAX_SPEED or rate > MAX_RATE:
        return RUNAWAY
    return OK


# nogil: a run's physics between control updates leaves the interpreter to other threads
# (the server's requests, streams and other runs)
@njit(cache=True, nogil=True)
def integrate(
    t0, x, u, dt, n_steps, record_every, step0, vp, ep, k, work, mpos, mvel, macc, out_t, out_x
):
    """Run n_steps of RK4 from (t0, x) under held commands u, x updated in place.

    ``step0`` counts the steps of the run before this call: the state is written to the next
    row of out_x whenever the run's step count is a multiple of ``record_every`` (at step 0
    too), so pieces of one run record on one regular grid. Returns (status, steps, rows).
    """
    rows = 0
    if step0 == 0 and out_x.shape[0] > 0:
        out_t[0] = t0
        out_x[0, :] = x
        rows = 1
    t = t0
    for i in range(n_steps):
        status = step(t, x, u, dt, vp, ep, k, work, mpos, mvel, macc)
        t = t0 + (i + 1) * dt
        if status != OK:
            return status, i, rows
        if (step0 + i + 1) % record_every == 0 and rows < out_x.shape[0]:
            out_t[rows] = t
            out_x[rows, :] = x
            rows += 1
    return OK, n_steps, rows
