#!/usr/bin/env python3
"""Derives the physical parameters of vehicles/{alr,autosub5,ah1}.yaml from the paper's
dimensions (Table 1, Sec. 2). Formulas and their sources: docs/VEHICLES.md. Run it to
reproduce every derived number in the YAML files: `python3 vehicles/derive.py`."""
from math import pi, sqrt, log

RHO, G = 1025.0, 9.81


def lamb_k(a, b):
    """Lamb's k-factors of a prolate spheroid, semi-axes a > b (Lamb 1932; Fossen 2021 §8.4)."""
    e = sqrt(1 - (b / a) ** 2)
    l = log((1 + e) / (1 - e))
    a0 = 2 * (1 - e * e) / e ** 3 * (0.5 * l - e)
    b0 = 1 / e ** 2 - (1 - e * e) / (2 * e ** 3) * l
    k1 = a0 / (2 - a0)
    k2 = b0 / (2 - b0)
    kp = e ** 4 * (b0 - a0) / ((2 - e * e) * (2 * e * e - (2 - e * e) * (b0 - a0)))
    return k1, k2, kp


def torpedo(name, L, D, V, reserve_kg, bg, cd_axial, t_surge, t_sway, t_yaw, z_roll, z_pitch):
    R = D / 2
    disp = RHO * V
    m = disp - reserve_kg
    # solid cylinder of mass m, radius R, length L
    ix, iy = 0.5 * m * R * R, m * (3 * R * R + L * L) / 12
    k1, k2, kp = lamb_k(L / 2, R)
    # added mass: k-factors applied to the displaced water rho*V; rotational k' to the
    # displaced water's inertia (same cylinder formula); roll: 0.3·Ix for fins (as Fossen's r44)
    iy_w = disp * (3 * R * R + L * L) / 12
    ma = [k1 * disp, k2 * disp, k2 * disp, 0.3 * ix, kp * iy_w, kp * iy_w]
    M = [m + ma[0], m + ma[1], m + ma[2], ix + ma[3], iy + ma[4], iy + ma[5]]
    W = m * G
    B = disp * G
    wr = sqrt(B * bg / M[3])
    wp = sqrt(B * bg / M[4])
    lin = [M[0] / t_surge, M[1] / t_sway, M[2] / t_sway, 2 * z_roll * wr * M[3],
           2 * z_pitch * wp * M[4], M[5] / t_yaw]
    xuu = 0.5 * RHO * cd_axial * pi * R * R
    S = 0.7 * L * D
    AR = D * D / S
    cla = pi * AR / (1 + sqrt(1 + (AR / 2) ** 2))
    print(f"--- {name}: L={L} D={D} V={V}")
    print(f"  displaced mass {disp:.1f} kg, mass {m:.1f} kg, W={W:.1f} N, B={B:.1f} N")
    print(f"  inertia [{ix:.1f}, {iy:.1f}, {iy:.1f}] kg m2")
    print(f"  k1={k1:.4f} k2={k2:.4f} k'={kp:.4f}")
    print("  added mass", [round(x, 1) for x in ma])
    print("  linear damping", [round(x, 1) for x in lin])
    print(f"  X_uu = {xuu:.2f}; hull S = {S:.3f} m2, AR={AR:.3f}, CL_alpha={cla:.3f}")
    print(f"  roll period {2*pi/wr:.1f} s, pitch period {2*pi/wp:.1f} s")


def box(name, L, Wd, H, V, reserve_kg, bg, cd, t_lin, z_roll, z_pitch, t_yaw):
    disp = RHO * V
    m = disp - reserve_kg
    ix, iy, iz = m * (Wd * Wd + H * H) / 12, m * (L * L + H * H) / 12, m * (L * L + Wd * Wd) / 12
    # bluff frame: added mass fractions of the displaced water (estimates, see VEHICLES.md)
    ma = [0.3 * disp, 0.6 * disp, 0.8 * disp, 0.3 * ix, 0.5 * iy, 0.3 * iz]
    M = [m + ma[0], m + ma[1], m + ma[2], ix + ma[3], iy + ma[4], iz + ma[5]]
    B = disp * G
    wr, wp = sqrt(B * bg / M[3]), sqrt(B * bg / M[4])
    lin = [M[0] / t_lin, M[1] / t_lin, M[2] / t_lin, 2 * z_roll * wr * M[3],
           2 * z_pitch * wp * M[4], M[5] / t_yaw]
    q = 0.5 * RHO * cd
    # faces: X sees W*H, Y sees L*H, Z sees L*W. Rotation: strip theory over the two faces
    # swept, N = q * h * r|r| * 2 * int_0^{l/2} x^3 dx = q*h*(l/2)^4/2 * r|r|
    rot = lambda h, l: q * h * (l / 2) ** 4 / 2
    quad = [q * Wd * H, q * L * H, q * L * Wd,
            rot(L, Wd) + rot(L, H), rot(Wd, L) + rot(L, H), rot(H, L) + rot(H, Wd)]
    print(f"--- {name}: L={L} W={Wd} H={H} V={V}")
    print(f"  displaced mass {disp:.1f} kg, mass {m:.1f} kg")
    print(f"  inertia [{ix:.1f}, {iy:.1f}, {iz:.1f}]")
    print("  added mass", [round(x, 1) for x in ma])
    print("  linear damping", [round(x, 1) for x in lin])
    print("  quadratic damping", [round(x, 1) for x in quad])


torpedo("ALR", 3.6, 0.9, 1.2, reserve_kg=4.0, bg=0.04, cd_axial=0.2,
        t_surge=100, t_sway=20, t_yaw=5, z_roll=0.3, z_pitch=0.8)
torpedo("Autosub5", 5.5, 0.9, 2.5, reserve_kg=8.0, bg=0.05, cd_axial=0.25,
        t_surge=100, t_sway=20, t_yaw=5, z_roll=0.3, z_pitch=0.8)
box("AH-1", 1.8, 0.9, 0.8, 0.45, reserve_kg=1.0, bg=0.05, cd=1.0,
    t_lin=10, z_roll=0.5, z_pitch=0.5, t_yaw=5)

# REMUS 100 (Fossen's MSS remus100.m, revision 2024-06-23): rho = 1026
rho = 1026.0
L, D = 1.6, 0.19
a, b = L / 2, D / 2
m = 4 / 3 * pi * rho * a * b * b
ix, iy = 2 / 5 * m * b * b, 1 / 5 * m * (a * a + b * b)
k1, k2, kp = lamb_k(a, b)
ma = [k1 * m, k2 * m, k2 * m, 0.3 * ix, kp * iy, kp * iy]
M = [m + x for x in ma[:3]] + [ix + ma[3], iy + ma[4], iy + ma[5]]
W = m * 9.81
zg = 0.02
wr, wp = sqrt(W * zg / M[3]), sqrt(W * zg / M[4])
lin = [M[0] / 20, M[1] / 20, M[2] / 20, 2 * 0.3 * wr * M[3], 2 * 0.8 * wp * M[4], M[5] / 1]
S = 0.7 * L * D
AR = D * D / S
cla = pi * AR / (1 + sqrt(1 + (AR / 2) ** 2))
xuu = 0.5 * rho * 0.42 * pi * b * b
k_prop = 0.9 * rho * 0.14 ** 4 * 0.1798 / (2 * pi) ** 2
print(f"--- REMUS100: m={m:.3f} Ix={ix:.4f} Iy={iy:.4f}")
print("  added mass", [round(x, 4) for x in ma])
print("  linear damping", [round(x, 4) for x in lin])
print(f"  X_uu={xuu:.4f} S={S:.4f} CL_alpha={cla:.4f} k_prop={k_prop:.6f}")
