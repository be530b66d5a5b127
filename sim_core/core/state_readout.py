"""What a navigation system reads off the state vector, in one compiled call per control cycle:
attitude, velocity through the water (body axes) and over ground (NED), the local current."""

from numba import njit

from .environment import current
from .quaternion import body_to_ned, ned_to_body, to_euler


@njit(cache=True)
def readout(t, x, cur_t, cur_z, cur_v):
    """(roll, pitch, yaw, u_w, v_w, w_w, vn, ve, vd, p, q, r, cn, ce, cd) at time t."""
    q = (x[3], x[4], x[5], x[6])
    roll, pitch, yaw = to_euler(x[3], x[4], x[5], x[6])
    vc = current(cur_t, cur_z, cur_v, t, x[2])[0]
    vc_b = ned_to_body(q, vc)
    vg = body_to_ned(q, (x[7], x[8], x[9]))
    return (
        roll, pitch, yaw,
        x[7] - vc_b[0], x[8] - vc_b[1], x[9] - vc_b[2],
        vg[0], vg[1], vg[2],
        x[10], x[11], x[12],
        vc[0], vc[1], vc[2],
    )  # fmt: skip
