#!/usr/bin/env python3
"""Fossen's REMUS 100 model, written out independently, and the reference data of the
Seahelm comparison (tools/remus100_reference/README.md).

The model is T. I. Fossen's `remus100.m` of the MSS toolbox (github.com/cybergalactic/MSS),
revision 2024-06-23 (commit dc4ec51), after Fossen (2021) "Handbook of Marine Craft
Hydrodynamics and Motion Control", 2nd ed., Sec. 8.4.2, and Allen, Vorus & Prestero (2000).
Everything is re-derived here from the model's equations and parameters; nothing of MSS is
imported. Equations (origin at the hull's centre CO, SNAME body axes, ZYX Euler angles):

    M·ν̇ = τ_prop,fins + τ_lift,drag + τ_crossflow − (C_RB(ν) + C_A(ν_r))·ν_r − D(U)·ν_r − g(η)
    η̇ = J(η)·ν

Run it (numpy only) to rewrite data/*.csv and print the four figures:

    python3 tools/remus100_reference/remus100_fossen.py
"""

import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")

# --- parameters (remus100.m, revision 2024-06-23) ---------------------------------------
RHO = 1026.0  # sea water, kg/m³
G = 9.81  # m/s² (see README: MSS evaluates gravity() at 63.4 "radians", 9.80 m/s²)
L = 1.6  # hull length, m
D = 0.19  # hull diameter, m
A_SEMI = L / 2  # spheroid semi-axes, m
B_SEMI = D / 2
S_PLAN = 0.7 * L * D  # planform area for hull lift and drag, m²
R_BG = np.array([0.0, 0.0, 0.02])  # CG from the CO, m
R_BB = np.array([0.0, 0.0, 0.0])  # CB from the CO, m
R44 = 0.3  # roll added inertia as a fraction of I_x
CD_AXIAL = 0.42  # axial drag coefficient on the frontal area (Allen et al. 2000)
OSWALD = 0.7  # Oswald efficiency of the hull's induced drag
# propeller: 5.5 in, 3 blades, BAR 0.718; K_T, K_Q linear in the advance ratio J
D_PROP, T_DEDUCT, WAKE = 0.14, 0.1, 0.944
J_MAX, KT_0, KQ_0, KT_MAX, KQ_MAX = 0.6632, 0.4566, 0.0700, 0.1798, 0.0312
N_MAX_RPM = 1525.0
# fins
S_FIN = 0.00665
A_R, CL_R, X_R = 2 * S_FIN, 0.5, -A_SEMI  # tail rudder
A_S, CL_S, X_S = 2 * S_FIN, 0.7, -A_SEMI  # stern planes (pair)
DELTA_MAX = math.radians(20.0)
# low-speed linear damping: time constants and damping ratios
T1, T2, T6, ZETA4, ZETA5 = 20.0, 20.0, 1.0, 0.3, 0.8
FADE = 3.0  # D11, D22 multiplied by exp(−3·U_r)
# cross-flow drag: 21 stations −L/2 … L/2 at L/20, ρ = 1025 as in MSS crossFlowDrag, and
# Hoerner's 2-D coefficient at B/(2T) = 0.5, interpolated between his curve's points
# (0.493252, 1.21082) and (0.558473, 1.08356)
RHO_CF = 1025.0
CD_2D = 1.21082 + (0.5 - 0.493252) / (0.558473 - 0.493252) * (1.08356 - 1.21082)


def skew(a):
    """S(a) with S(a)·b = a × b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def rzyx(phi, theta, psi):
    c, s = math.cos, math.sin
    return np.array(
        [
            [c(psi) * c(theta), -s(psi) * c(phi) + c(psi) * s(theta) * s(phi),
             s(psi) * s(phi) + c(psi) * c(phi) * s(theta)],
            [s(psi) * c(theta), c(psi) * c(phi) + s(phi) * s(theta) * s(psi),
             -c(psi) * s(phi) + s(theta) * s(psi) * c(phi)],
            [-s(theta), c(theta) * s(phi), c(theta) * c(phi)],
        ]
    )


def tzyx(phi, theta):
    c, s, t = math.cos, math.sin, math.tan
    return np.array(
        [
            [1.0, s(phi) * t(theta), c(phi) * t(theta)],
            [0.0, c(phi), -s(phi)],
            [0.0, s(phi) / c(theta), c(phi) / c(theta)],
        ]
    )


def coriolis_from_mass(mass, nu):
    """C(ν) of a 6×6 mass matrix in the skew form (Fossen 2021, Thm 3.2)."""
    a1 = mass[:3, :3] @ nu[:3] + mass[:3, 3:] @ nu[3:]
    a2 = mass[3:, :3] @ nu[:3] + mass[3:, 3:] @ nu[3:]
    c = np.zeros((6, 6))
    c[:3, 3:] = -skew(a1)
    c[3:, :3] = -skew(a1)
    c[3:, 3:] = -skew(a2)
    return c


class Remus100:
    def __init__(self):
        a, b = A_SEMI, B_SEMI
        self.m = 4.0 / 3.0 * math.pi * RHO * a * b * b
        ix = 0.4 * self.m * b * b
        iy = 0.2 * self.m * (a * a + b * b)
        self.inertia_cg = np.diag([ix, iy, iy])
        # H(r) moves ν from the CO to the CG: ν_CG = H·ν_CO
        self.h = np.eye(6)
        self.h[:3, 3:] = skew(R_BG).T
        m_rb_cg = np.diag([self.m, self.m, self.m, ix, iy, iy])
        self.m_rb = self.h.T @ m_rb_cg @ self.h
        # Lamb's k-factors of the prolate spheroid
        e = math.sqrt(1.0 - (b / a) ** 2)
        ln = math.log((1 + e) / (1 - e))
        alpha0 = 2 * (1 - e * e) / e**3 * (0.5 * ln - e)
        beta0 = 1 / e**2 - (1 - e * e) / (2 * e**3) * ln
        k1 = alpha0 / (2 - alpha0)
        k2 = beta0 / (2 - beta0)
        kp = e**4 * (beta0 - alpha0) / ((2 - e * e) * (2 * e * e - (2 - e * e) * (beta0 - alpha0)))
        self.m_a = np.diag([self.m * k1, self.m * k2, self.m * k2, R44 * ix, kp * iy, kp * iy])
        self.mass = self.m_rb + self.m_a
        self.mass_inv = np.linalg.inv(self.mass)
        self.w = self.m * G
        self.b = self.w  # neutrally buoyant
        bg = R_BG[2] - R_BB[2]
        w4 = math.sqrt(self.w * bg / self.mass[3, 3])
        w5 = math.sqrt(self.w * bg / self.mass[4, 4])
        mm = self.mass
        self.d_lin = np.array(
            [mm[0, 0] / T1, mm[1, 1] / T2, mm[2, 2] / T2,
             mm[3, 3] * 2 * ZETA4 * w4, mm[4, 4] * 2 * ZETA5 * w5, mm[5, 5] / T6]
        )
        self.cd0 = CD_AXIAL * math.pi * b * b / S_PLAN
        self.ar = D * D / S_PLAN
        self.cl_alpha = math.pi * self.ar / (1 + math.sqrt(1 + (self.ar / 2) ** 2))

    def c_rb(self, nu):
        w = nu[3:]
        c_cg = np.zeros((6, 6))
        c_cg[:3, :3] = self.m * skew(w)
        c_cg[3:, 3:] = -skew(self.inertia_cg @ w)
        return self.h.T @ c_cg @ self.h

    def c_a(self, nu_r):
        c = coriolis_from_mass(self.m_a, nu_r)
        # the model drops the Munk moments and the terms that go with them (pitch, yaw)
        for i, j in ((4, 2), (4, 0), (5, 0), (5, 1)):
            c[i, j] = 0.0
            c[j, i] = 0.0
        return c

    def lift_drag(self, nu_r):
        u, w = nu_r[0], nu_r[2]
        alpha = math.atan2(w, u)
        ur2 = float(nu_r[:3] @ nu_r[:3])
        cl = self.cl_alpha * alpha
        cd = self.cd0 + cl * cl / (math.pi * OSWALD * self.ar)
        f_d = 0.5 * RHO * ur2 * S_PLAN * cd
        f_l = 0.5 * RHO * ur2 * S_PLAN * cl
        ca, sa = math.cos(alpha), math.sin(alpha)
        return np.array([-ca * f_d + sa * f_l, 0, -sa * f_d - ca * f_l, 0, 0, 0])

    def cross_flow(self, nu_r):
        v, w, q, r = nu_r[1], nu_r[2], nu_r[4], nu_r[5]
        dx = L / 20
        k = 0.5 * RHO_CF * D * CD_2D * dx
        tau = np.zeros(6)
        for i in range(21):
            x = -L / 2 + i * dx
            uh = (v + x * r) * abs(v + x * r)
            uv = (w + x * q) * abs(w + x * q)
            tau[1] -= k * uh
            tau[2] -= k * uv
            tau[4] -= k * x * uv
            tau[5] -= k * x * uh
        return tau

    def restoring(self, rot):
        down = rot.T @ np.array([0.0, 0.0, 1.0])
        f_w = self.w * down
        f_b = -self.b * down
        m = np.cross(R_BG, f_w) + np.cross(R_BB, f_b)
        return -np.concatenate([f_w + f_b, m])

    def controls(self, nu, nu_r, rudder, stern, rpm):
        rudder = max(-DELTA_MAX, min(DELTA_MAX, rudder))
        stern = max(-DELTA_MAX, min(DELTA_MAX, stern))
        n = max(-N_MAX_RPM, min(N_MAX_RPM, rpm)) / 60.0
        speed = float(np.linalg.norm(nu[:3]))
        va = WAKE * speed
        if n > 0:
            x_prop = RHO * D_PROP**4 * (KT_0 * n * n + (KT_MAX - KT_0) / J_MAX * (va / D_PROP) * n)
            k_prop = RHO * D_PROP**5 * (KQ_0 * n * n + (KQ_MAX - KQ_0) / J_MAX * (va / D_PROP) * n)
        else:
            x_prop = RHO * D_PROP**4 * KT_0 * abs(n) * n
            k_prop = RHO * D_PROP**5 * KQ_0 * abs(n) * n
        u_h2 = nu_r[0] ** 2 + nu_r[1] ** 2
        u_v2 = nu_r[0] ** 2 + nu_r[2] ** 2
        qr = 0.5 * RHO * u_h2 * A_R * CL_R
        qs = 0.5 * RHO * u_v2 * A_S * CL_S
        y_r, z_s = -qr * rudder, -qs * stern
        return np.array(
            [
                (1 - T_DEDUCT) * x_prop - qr * rudder**2 - qs * stern**2,
                y_r,
                z_s,
                k_prop / 10.0,
                -X_S * z_s,  # the pitch moment of the stern-plane force at x_s (2024-06-23)
                X_R * y_r,
            ]
        )

    def derivative(self, x, u):
        eta, nu = x[:6], x[6:]
        nu_r = nu  # still water
        rot = rzyx(*eta[3:])
        speed_r = float(np.linalg.norm(nu_r[:3]))
        d = self.d_lin.copy()
        d[0] *= math.exp(-FADE * speed_r)
        d[1] *= math.exp(-FADE * speed_r)
        tau = (
            self.controls(nu, nu_r, *u)
            + self.lift_drag(nu_r)
            + self.cross_flow(nu_r)
            - (self.c_rb(nu) + self.c_a(nu_r)) @ nu_r
            - d * nu_r
            - self.restoring(rot)
        )
        nu_dot = self.mass_inv @ tau
        eta_dot = np.concatenate([rot @ nu[:3], tzyx(eta[3], eta[4]) @ nu[3:]])
        return np.concatenate([eta_dot, nu_dot])


def simulate(model, commands, depth0, t_end, dt=0.01, every=0.5):
    """RK4 from rest at depth0 (CO), commands = (rudder rad, stern rad, rpm) held; rows every
    `every` s, position and velocity moved to the CG (Seahelm's body origin)."""
    x = np.zeros(12)
    x[2] = depth0 - R_BG[2]  # the CG at depth0
    rows = []
    steps = int(round(t_end / dt))
    out_every = int(round(every / dt))
    for k in range(steps + 1):
        if k % out_every == 0:
            eta, nu = x[:6], x[6:]
            rot = rzyx(*eta[3:])
            p_cg = eta[:3] + rot @ R_BG
            v_cg = nu[:3] + np.cross(nu[3:], R_BG)
            yaw = math.atan2(math.sin(eta[5]), math.cos(eta[5]))
            rows.append([k * dt, *p_cg, eta[3], eta[4], yaw, *v_cg, *nu[3:]])
        if k == steps:
            break
        k1 = model.derivative(x, commands)
        k2 = model.derivative(x + dt / 2 * k1, commands)
        k3 = model.derivative(x + dt / 2 * k2, commands)
        k4 = model.derivative(x + dt * k3, commands)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return np.array(rows)


HEADER = "t,north_m,east_m,depth_m,roll_rad,pitch_rad,yaw_rad,u_mps,v_mps,w_mps,p_radps,q_radps,r_radps"

# The manoeuvres: name, rudder (deg), stern planes (deg), duration (s). All at 1300 rpm from
# rest at 20 m (clear of the surface, which the model does not have).
RPM = 1300.0
DEPTH0 = 20.0
MANOEUVRES = [("straight", 0.0, 0.0, 120.0), ("turn", 10.0, 0.0, 200.0), ("dive", 0.0, 5.0, 120.0)]


def figures(name, traj):
    """The comparison's figures, defined as the Rust test computes them."""
    t = traj[:, 0]
    if name == "straight":
        late = t >= 100.0
        return {
            "steady_speed_mps": float(np.mean(traj[late, 7])),
            "max_abs_pitch_deg_after_20s": float(np.degrees(np.max(np.abs(traj[t >= 20.0, 5])))),
            "depth_change_m": float(traj[-1, 3] - traj[0, 3]),
        }
    if name == "turn":
        late = t >= 100.0
        xn, ye = traj[late, 1], traj[late, 2]
        a = np.column_stack([xn, ye, np.ones_like(xn)])
        sol = np.linalg.lstsq(a, -(xn**2 + ye**2), rcond=None)[0]
        r = math.sqrt(sol[0] ** 2 / 4 + sol[1] ** 2 / 4 - sol[2])
        return {"turning_diameter_m": 2 * r}
    if name == "dive":
        i60 = int(np.argmin(np.abs(t - 60.0)))
        return {"dive_rate_mps": float((traj[-1, 3] - traj[i60, 3]) / (t[-1] - t[i60]))}
    raise ValueError(name)


def main():
    model = Remus100()
    os.makedirs(DATA, exist_ok=True)
    rad_s = RPM * 2 * math.pi / 60
    for name, rudder_deg, stern_deg, t_end in MANOEUVRES:
        with open(os.path.join(DATA, f"{name}_commands.csv"), "w") as f:
            f.write("t,propeller,rudder,stern_planes\n")
            for t in (0.0, t_end):
                f.write(f"{t:g},{rad_s:.6f},{math.radians(rudder_deg):.9f},{math.radians(stern_deg):.9f}\n")
        traj = simulate(model, (math.radians(rudder_deg), math.radians(stern_deg), RPM), DEPTH0, t_end)
        with open(os.path.join(DATA, f"{name}_fossen.csv"), "w") as f:
            f.write(HEADER + "\n")
            for row in traj:
                f.write(f"{row[0]:g}," + ",".join(f"{v:.6f}" for v in row[1:]) + "\n")
        for k, v in figures(name, traj).items():
            print(f"{name}: {k} = {v:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
