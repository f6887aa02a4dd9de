#!/usr/bin/python3
"""Writes scenes/robots/panda.urdf from the figures in shared/facts/franka-panda.md.

The URDF is the project's own description of a Franka Emika Panda: the joint origins
are the modified-DH table turned into URDF form, the collision shapes are capsules and
boxes sized from the facts file, and the inertias are those of solid cylinders/boxes of
the identified link masses. Run: /usr/bin/python3 scenes/robots/make_panda_urdf.py > scenes/robots/panda.urdf
"""
import math
import numpy as np

PI = math.pi

# Modified DH (Craig): frame i from i-1 by RotX(alpha) TransX(a) RotZ(q) TransZ(d).
# Since TransZ commutes with RotZ, the URDF origin is xyz = RotX(alpha) (a, 0, d), rpy = (alpha, 0, 0).
DH = [  # a, d, alpha
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -PI / 2),
    (0.0, 0.316, PI / 2),
    (0.0825, 0.0, PI / 2),
    (-0.0825, 0.384, -PI / 2),
    (0.0, 0.0, PI / 2),
    (0.088, 0.0, PI / 2),
]
FLANGE_D = 0.107
TCP_OFFSET = 0.1034

# The simulation of the paper used the wider limits of a common simulator model
# (franka-panda.md, "Joint limits"); we take those so that the home pose and the
# workspace match what the paper's agents learned in.
LOWER = [-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671]
UPPER = [2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671]
VELOCITY = [2.1750] * 4 + [2.6100] * 3
EFFORT = [87.0] * 4 + [12.0] * 3
MASS = [4.971, 0.647, 3.229, 3.588, 1.226, 1.667, 0.736]

# Capsules (start, end, radius) in each link's own frame, following the chain of the
# DH table: link i spans from joint i towards joint i+1 (the elbow offset belongs to
# link 4, the wrist housing to link 6). Radii 0.06 (links 1-4) and
# 0.05-0.055 (5-7) as in the facts file; the hemispherical caps overlap neighbours,
# whose contacts the world ignores (parent-child pairs).
CAPSULES = {
    "panda_link0": [((0, 0, 0.05), (0, 0, 0.10), 0.06)],
    "panda_link1": [((0, 0, -0.19), (0, 0, -0.03), 0.06)],
    "panda_link2": [((0, 0, -0.05), (0, 0, 0.05), 0.06), ((0, 0, 0), (0, -0.14, 0), 0.06)],
    "panda_link3": [((0, 0, -0.16), (0, 0, -0.03), 0.06)],
    "panda_link4": [((0, 0, -0.04), (0, 0, 0.04), 0.06), ((0, 0, 0), (-0.0825, 0, 0), 0.055)],
    "panda_link5": [((0, 0, -0.32), (0, 0, -0.14), 0.055)],
    "panda_link6": [((0, 0, -0.035), (0, 0, 0.035), 0.05), ((0, 0, 0), (0.088, 0, 0), 0.05)],
    "panda_link7": [((0, 0, 0.01), (0, 0, 0.05), 0.045)],
}
BASE_MASS = 2.8  # not in the facts file; the base is fixed, so it only has to be positive

HAND_MASS = 0.73
HAND_BOX = (0.06, 0.20, 0.06)     # x, y (finger travel), z; bottom at the flange
FINGER_MASS = 0.015
# A finger: its frame sits at the centre of its pad (the TCP height), so the mean of the
# two finger positions is the TCP. The box runs from the pad's tip up to the hand, its
# inner face 1 mm off the jaw plane so closed fingers do not touch each other.
FINGER_BOX = (0.02, 0.012, 0.07)  # pad width, thickness, length up to the hand
FINGER_BOX_Z = -0.01              # centre of the box along the hand's z from the pad centre
FINGER_INNER_GAP = 0.001
FINGER_EFFORT = 20.0              # gentle setting for fruit (the hand holds 70 N)
FINGER_VELOCITY = 0.1


def fmt(v):
    return " ".join(f"{x:.10g}" if abs(x) > 1e-12 else "0" for x in v)


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rpy_from_z(direction):
    """rpy (fixed-axis XYZ) of a frame whose z axis points along direction."""
    d = np.asarray(direction, float)
    d = d / np.linalg.norm(d)
    pitch = math.atan2(math.hypot(d[0], d[1]), d[2])  # rotate about y first... use roll/pitch:
    # R = Rz(yaw) Ry(pitch) Rx(roll); choose roll so that Rx(roll) maps z into the xz plane is
    # unnecessary: z' = Rz(yaw) Ry(pitch) z = (cos yaw sin p, sin yaw sin p, cos p).
    yaw = math.atan2(d[1], d[0]) if math.hypot(d[0], d[1]) > 1e-12 else 0.0
    return (0.0, pitch, yaw)


def rot_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def cylinder_inertia(m, r, h):
    """About the centre, axis z."""
    side = m * (3 * r * r + h * h) / 12.0
    return np.diag([side, side, m * r * r / 2.0])


def link_inertial(capsules, mass):
    """Mass split by volume over the capsules (as solid cylinders of length + r), combined."""
    vols, parts = [], []
    for a, b, r in capsules:
        a, b = np.array(a, float), np.array(b, float)
        h = np.linalg.norm(b - a) + r
        vols.append(math.pi * r * r * h)
        parts.append((0.5 * (a + b), b - a, r, h))
    total = sum(vols)
    com = sum(v / total * p[0] for v, p in zip(vols, parts))
    inertia = np.zeros((3, 3))
    for v, (c, axis, r, h) in zip(vols, parts):
        m = mass * v / total
        local = cylinder_inertia(m, r, h)
        if np.linalg.norm(axis) > 1e-12:
            rot = rot_rpy(*rpy_from_z(axis))
        else:
            rot = np.eye(3)
        i_c = rot @ local @ rot.T
        dvec = c - com
        inertia += i_c + m * (np.dot(dvec, dvec) * np.eye(3) - np.outer(dvec, dvec))
    return com, inertia


def inertial_xml(com, inertia, mass):
    i = inertia
    return (f'    <inertial>\n      <origin xyz="{fmt(com)}" rpy="0 0 0"/>\n'
            f'      <mass value="{mass:.6g}"/>\n'
            f'      <inertia ixx="{i[0,0]:.6g}" ixy="{i[0,1]:.6g}" ixz="{i[0,2]:.6g}" '
            f'iyy="{i[1,1]:.6g}" iyz="{i[1,2]:.6g}" izz="{i[2,2]:.6g}"/>\n    </inertial>\n')


def capsule_xml(a, b, r):
    a, b = np.array(a, float), np.array(b, float)
    c = 0.5 * (a + b)
    length = np.linalg.norm(b - a)
    rpy = rpy_from_z(b - a) if length > 1e-12 else (0, 0, 0)
    return (f'    <collision>\n      <origin xyz="{fmt(c)}" rpy="{fmt(rpy)}"/>\n'
            f'      <geometry><capsule radius="{r:.6g}" length="{length:.6g}"/></geometry>\n'
            f'    </collision>\n')


def box_xml(center, size):
    return (f'    <collision>\n      <origin xyz="{fmt(center)}" rpy="0 0 0"/>\n'
            f'      <geometry><box size="{fmt(size)}"/></geometry>\n    </collision>\n')


def box_inertia(m, size):
    x, y, z = size
    return np.diag([m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12])


def main():
    out = []
    out.append('<?xml version="1.0"?>\n')
    out.append('<!-- Franka Emika Panda with the Franka Hand, authored by fragaria from\n'
               '     shared/facts/franka-panda.md (written by scenes/robots/make_panda_urdf.py).\n'
               '     Joint origins reproduce the modified-DH table; position limits are the\n'
               '     wider ones the paper\'s simulation used; capsules are pybullet-style\n'
               '     <capsule radius length> (length between the cap centres, along z). -->\n')
    out.append('<robot name="panda">\n')
    for i in range(8):
        name = f"panda_link{i}"
        mass = BASE_MASS if i == 0 else MASS[i - 1]
        com, inertia = link_inertial(CAPSULES[name], mass)
        out.append(f'  <link name="{name}">\n')
        out.append(inertial_xml(com, inertia, mass))
        for a, b, r in CAPSULES[name]:
            out.append(capsule_xml(a, b, r))
        out.append('  </link>\n')
        if i < 7:
            a, d, alpha = DH[i]
            xyz = rot_x(alpha) @ np.array([a, 0.0, d])
            out.append(f'  <joint name="panda_joint{i+1}" type="revolute">\n'
                       f'    <parent link="panda_link{i}"/>\n    <child link="panda_link{i+1}"/>\n'
                       f'    <origin xyz="{fmt(xyz)}" rpy="{fmt((alpha, 0, 0))}"/>\n'
                       f'    <axis xyz="0 0 1"/>\n'
                       f'    <limit lower="{LOWER[i]}" upper="{UPPER[i]}" effort="{EFFORT[i]}" '
                       f'velocity="{VELOCITY[i]}"/>\n  </joint>\n')
    # Flange and hand: the hand is the flange turned -pi/4 about z.
    out.append('  <joint name="panda_hand_joint" type="fixed">\n'
               '    <parent link="panda_link7"/>\n    <child link="panda_hand"/>\n'
               f'    <origin xyz="0 0 {FLANGE_D}" rpy="0 0 {-PI/4:.9f}"/>\n  </joint>\n')
    # Collision shapes are capsules rather than boxes: Bullet's GJK misses contacts between
    # thin small-margin boxes and convex hulls in some orientations, capsules are robust.
    # The hand box becomes one capsule across the finger travel (its radius half the box's
    # height); each finger pad two capsules side by side spanning the pad's width.
    hz = HAND_BOX[2] / 2
    out.append('  <link name="panda_hand">\n')
    out.append(inertial_xml((0, 0, hz), box_inertia(HAND_MASS, HAND_BOX), HAND_MASS))
    half_travel = HAND_BOX[1] / 2 - hz
    out.append(capsule_xml((0, -half_travel, hz), (0, half_travel, hz), hz))
    out.append('  </link>\n')
    for side, sign in (("left", 1.0), ("right", -1.0)):
        r = FINGER_BOX[1] / 2
        center = (0.0, sign * (FINGER_INNER_GAP + r), FINGER_BOX_Z)
        out.append(f'  <link name="panda_{side}finger">\n')
        out.append(inertial_xml(center, box_inertia(FINGER_MASS, FINGER_BOX), FINGER_MASS))
        half_len = FINGER_BOX[2] / 2 - r
        dx = FINGER_BOX[0] / 2 - r
        for x in (-dx, dx):
            out.append(capsule_xml((x, center[1], center[2] - half_len), (x, center[1], center[2] + half_len), r))
        out.append('  </link>\n')
        out.append(f'  <joint name="panda_finger_joint{1 if sign > 0 else 2}" type="prismatic">\n'
                   f'    <parent link="panda_hand"/>\n    <child link="panda_{side}finger"/>\n'
                   f'    <origin xyz="0 0 {TCP_OFFSET}" rpy="0 0 0"/>\n'
                   f'    <axis xyz="0 {sign:.0f} 0"/>\n'
                   f'    <limit lower="0" upper="0.04" effort="{FINGER_EFFORT}" velocity="{FINGER_VELOCITY}"/>\n'
                   '  </joint>\n')
    out.append('  <joint name="panda_tcp_joint" type="fixed">\n'
               '    <parent link="panda_hand"/>\n    <child link="panda_tcp"/>\n'
               f'    <origin xyz="0 0 {TCP_OFFSET}" rpy="0 0 0"/>\n  </joint>\n')
    out.append('  <link name="panda_tcp"/>\n')
    out.append('</robot>\n')
    print("".join(out), end="")


if __name__ == "__main__":
    main()
