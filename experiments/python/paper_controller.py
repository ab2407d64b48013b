#!/usr/bin/python3
"""The paper's controller (Kawamura et al., eqs. 11-20) in numpy, as a vfgrasp controller.

    u   = u_s + u_p + u_o                                             (11), (16)
    u_s = f_d / sum(r_i) * sum_j J_0j^T (x_c - x_0j) - C qd           (12)
    x_c = mean_i x_0i                                                 (13)
    u_p = K_p sum_j J_0j^T (x_d - x)                                  (14), (17)
    u_o = K_o sum_i J_Oi^T sum_k (r_k x r_kd)                         (15), (19)

While the pose is available x, R are the measured object's; while it is lost, the virtual frame's
(x_c, inp.R_vir) with the goals latched at the loss (eq. 18: x_d,vir = x_c + x_d - x; eq. 20:
R_d,vir = R_vir R^T R_d). Before the first measurement only u_s acts.

Run it:  PYTHONPATH=build/python /usr/bin/python3 experiments/python/paper_controller.py [SCENARIO] [--duration S]
"""
import numpy as np

from example_cli import load_example_scenario


def attitude_error(R, R_d):
    """sum_k r_k x r_kd (columns of R and R_d)."""
    return sum(np.cross(R[:, k], R_d[:, k]) for k in range(3))


def grasp_torques(inp, x, R, x_goal, R_goal):
    """Eqs. 11-15 (or 16-19 for a virtual-frame target)."""
    x_c = inp.tip_positions.mean(axis=0)
    J_tip, J_omega = inp.J_tip, inp.J_omega
    u_s = -inp.damping * inp.qd
    gain = inp.f_d / sum(inp.radii)
    for j in range(len(J_tip)):
        u_s = u_s + gain * J_tip[j].T @ (x_c - inp.tip_positions[j])
    e_p = inp.K_p * (x_goal - x)
    e_o = inp.K_o * attitude_error(R, R_goal)
    u_p = np.zeros_like(u_s)
    u_o = np.zeros_like(u_s)
    for j in range(len(J_tip)):
        u_p = u_p + J_tip[j].T @ e_p
        u_o = u_o + J_omega[j].T @ e_o
    return u_s + u_p + u_o


class PaperController:
    """Eqs. 11-15 on the measurement, eqs. 16-20 on the virtual frame while it is lost."""

    def __init__(self):
        self.last = None      # last measurement (position, rotation)
        self.virtual = None   # (x_d_vir, R_d_vir) latched at the loss

    def __call__(self, inp):
        m = inp.measurement
        if m is not None:
            if not inp.what_if:
                self.last, self.virtual = (m["position"], m["rotation"]), None
            return grasp_torques(inp, m["position"], m["rotation"], inp.x_d, inp.R_d), "object"
        if self.last is None:
            return grasp_torques(inp, inp.x_d, inp.R_d, inp.x_d, inp.R_d), "grasp_only"
        virtual = self.virtual
        if virtual is None:  # entering: eqs. 18 and 20
            x, R = self.last
            virtual = (inp.x_c + (inp.x_d - x), inp.R_vir @ R.T @ inp.R_d)
            if not inp.what_if:
                self.virtual = virtual
        return grasp_torques(inp, inp.x_c, inp.R_vir, *virtual), "virtual_frame"


def main():
    import vfgrasp

    sc = load_example_scenario(__doc__.splitlines()[0])
    for name, controller in (("C++ paper", None), ("numpy paper", PaperController())):
        s = vfgrasp.run(sc, controller=controller)["summary"]
        print(f"{name:12s}: status {s['status']}, grasp kept {s['grasp_kept']}, "
              f"switches {s['switch_count']}, final error "
              f"{1e3 * s['final_position_error_m']:.3f} mm / "
              f"{s['final_attitude_error_deg']:.4f} deg, {s['real_time_factor']:.1f}x real time")


if __name__ == "__main__":
    main()
