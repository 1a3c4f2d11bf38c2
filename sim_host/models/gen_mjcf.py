#!/usr/bin/env python3
"""Writes go1.xml and aliengo.xml (MJCF, MuJoCo 2.2) from the numbers of
Unitree's published Go1 and Aliengo link data (the URDFs' masses, inertias, joints).

Lumping: trunk = URDF trunk + 4 hip rotors; hip = hip link + thigh rotor; thigh = thigh link +
calf rotor; calf = calf link + foot (full inertia tensors about the body COM, body frame).
Collision: primitives only; robot geoms collide with the world only (no self-collision).
Joint order in qpos = body order here = FR, FL, RR, RL x (hip, thigh, calf) = pronk order.
Joint limits are written with the same digits as firmware/core/robots/{go1,aliengo}.c.
Run: python3 sim_host/models/gen_mjcf.py   (outputs are committed; test-sim-model checks them).
"""
import os

LEGS = ["FR", "FL", "RR", "RL"]

# name: (mass, com xyz, fullinertia ixx iyy izz ixy ixz iyz), per leg and body (Unitree's URDF)
GO1 = dict(
    name="go1",
    trunk=(5.56, (0.02087216, 0.001871942, -0.0004679856),
           (0.0180397, 0.06789157, 0.07731604, -0.0002445379, -0.0002908141, -4.153989e-05)),
    hip_pos={"FR": (0.1881, -0.04675, 0), "FL": (0.1881, 0.04675, 0),
             "RR": (-0.1881, -0.04675, 0), "RL": (-0.1881, 0.04675, 0)},
    hip_off=0.08, thigh=0.213, calf=0.213, foot_r=0.023,
    legs={
        "FR": [(0.68, (-0.004916599, 0.00762615, -8.865e-05), (0.0003993798, 0.0007334194, 0.0004684221, 1.459011e-05, 1.246099e-06, -1.575326e-06)),
               (1.009, (-0.003047215, 0.019315, -0.03050042), (0.004598796, 0.004689224, 0.0008174479, -6.137391e-05, -0.0002275291, -0.0006108083)),
               (0.195862, (0.004298623, 0.0009766759, -0.1461969), (0.001484484, 0.001497635, 3.606827e-05, -6.188266e-07, -1.772092e-05, -3.566262e-06))],
        "FL": [(0.68, (-0.004916599, -0.00762615, -8.865e-05), (0.0003993798, 0.0007334194, 0.0004684221, -1.459011e-05, 1.246099e-06, 1.575326e-06)),
               (1.009, (-0.003047215, -0.019315, -0.03050042), (0.004598796, 0.004689224, 0.0008174479, 6.137391e-05, -0.0002275291, 0.0006108083)),
               (0.195862, (0.004298623, 0.0009766759, -0.1461969), (0.001484484, 0.001497635, 3.606827e-05, -6.188266e-07, -1.772092e-05, -3.566262e-06))],
        "RR": [(0.68, (0.004916599, 0.00762615, -8.865e-05), (0.0003993798, 0.0007334194, 0.0004684221, -1.459011e-05, -1.246099e-06, -1.575326e-06)),
               (1.009, (-0.003047215, 0.019315, -0.03050042), (0.004598796, 0.004689224, 0.0008174479, -6.137391e-05, -0.0002275291, -0.0006108083)),
               (0.195862, (0.004298623, 0.0009766759, -0.1461969), (0.001484484, 0.001497635, 3.606827e-05, -6.188266e-07, -1.772092e-05, -3.566262e-06))],
        "RL": [(0.68, (0.004916599, -0.00762615, -8.865e-05), (0.0003993798, 0.0007334194, 0.0004684221, 1.459011e-05, -1.246099e-06, 1.575326e-06)),
               (1.009, (-0.003047215, -0.019315, -0.03050042), (0.004598796, 0.004689224, 0.0008174479, 6.137391e-05, -0.0002275291, 0.0006108083)),
               (0.195862, (0.004298623, 0.0009766759, -0.1461969), (0.001484484, 0.001497635, 3.606827e-05, -6.188266e-07, -1.772092e-05, -3.566262e-06))],
    },
    # limits as in firmware/core/robots/go1.c
    rng={"hip": (-0.863, 0.863), "thigh": (-0.686, 4.501), "calf": (-2.818, -0.888)},
    # collision primitives (the URDF's trunk box, hip cylinder, thigh box -> capsule)
    trunk_box=(0.1881, 0.04675, 0.057),
    hip_cyl=(0.046, 0.02), thigh_cap_r=0.017, calf_cap_r=0.010,
    z0=0.35,
)

ALIENGO = dict(
    name="aliengo",
    trunk=(12.228, (0.008390193, 0.003655652, 0.0002599617),
           (0.05402692, 0.2587598, 0.284296, 0.001684806, 0.0002346033, 0.0001192002)),
    hip_pos={"FR": (0.2407, -0.051, 0), "FL": (0.2407, 0.051, 0),
             "RR": (-0.2407, -0.051, 0), "RL": (-0.2407, 0.051, 0)},
    hip_off=0.0868, thigh=0.25, calf=0.25, foot_r=0.0265,
    legs={
        "FR": [(2.139, (-0.02067633, -0.01614436, -1.397616e-05), (0.002559307, 0.004131567, 0.004327706, 0.0006422927, 1.899719e-06, -1.254094e-06)),
               (0.771, (-0.004647047, 0.02028249, -0.03994703), (0.005577995, 0.004734426, 0.001493562, -6.90628e-05, -0.0003484398, -0.0006145085)),
               (0.267, (0.002156056, 4.88427e-05, -0.1666713), (0.002683514, 0.002696057, 5.479694e-05, 3.085011e-08, -8.147234e-06, -8.309826e-07))],
        "FL": [(2.139, (-0.02067633, 0.01614436, -1.397616e-05), (0.002559307, 0.004131567, 0.004327706, -0.0006422927, 1.899719e-06, 1.254094e-06)),
               (0.771, (-0.004647047, -0.02028249, -0.03994703), (0.005577995, 0.004734426, 0.001493562, 6.90628e-05, -0.0003484398, 0.0006145085)),
               (0.267, (0.002156056, 4.88427e-05, -0.1666713), (0.002683514, 0.002696057, 5.479694e-05, 3.085011e-08, -8.147234e-06, -8.309826e-07))],
        "RR": [(2.139, (0.02067633, -0.01614436, -1.397616e-05), (0.002559307, 0.004131567, 0.004327706, -0.0006422927, -1.899719e-06, -1.254094e-06)),
               (0.771, (-0.004647047, 0.02028249, -0.03994703), (0.005577995, 0.004734426, 0.001493562, -6.90628e-05, -0.0003484398, -0.0006145085)),
               (0.267, (0.002156056, 4.88427e-05, -0.1666713), (0.002683514, 0.002696057, 5.479694e-05, 3.085011e-08, -8.147234e-06, -8.309826e-07))],
        "RL": [(2.139, (0.02067633, 0.01614436, -1.397616e-05), (0.002559307, 0.004131567, 0.004327706, 0.0006422927, -1.899719e-06, 1.254094e-06)),
               (0.771, (-0.004647047, -0.02028249, -0.03994703), (0.005577995, 0.004734426, 0.001493562, 6.90628e-05, -0.0003484398, 0.0006145085)),
               (0.267, (0.002156056, 4.88427e-05, -0.1666713), (0.002683514, 0.002696057, 5.479694e-05, 3.085011e-08, -8.147234e-06, -8.309826e-07))],
    },
    # limits as in firmware/core/robots/aliengo.c (thigh from const.xacro)
    rng={"hip": (-1.2217, 1.2217), "thigh": (-2.0944, 4.1888), "calf": (-2.7751, -0.6458)},
    trunk_box=(0.3235, 0.075, 0.056),
    hip_cyl=(0.05, 0.025), thigh_cap_r=0.02, calf_cap_r=0.012,
    z0=0.45,
)


def v(t):
    return " ".join("%.10g" % x for x in t)


def leg_xml(r, leg):
    right = leg[1] == "R"
    s = -1.0 if right else 1.0
    hip, thigh, calf = r["legs"][leg]
    hr, hh = r["hip_cyl"]
    L1, L2 = r["thigh"], r["calf"]
    out = []
    out.append('    <body name="%s_hip" pos="%s">' % (leg, v(r["hip_pos"][leg])))
    out.append('      <inertial pos="%s" mass="%.10g" fullinertia="%s"/>' % (v(hip[1]), hip[0], v(hip[2])))
    out.append('      <joint name="%s_hip_joint" axis="1 0 0" range="%s"/>' % (leg, v(r["rng"]["hip"])))
    out.append('      <geom name="%s_hip_geom" class="robot" type="cylinder" size="%.4g %.4g" pos="0 %.5g 0" zaxis="0 1 0"/>'
               % (leg, hr, hh, s * r["hip_off"]))
    out.append('      <body name="%s_thigh" pos="0 %.5g 0">' % (leg, s * r["hip_off"]))
    out.append('        <inertial pos="%s" mass="%.10g" fullinertia="%s"/>' % (v(thigh[1]), thigh[0], v(thigh[2])))
    out.append('        <joint name="%s_thigh_joint" axis="0 1 0" range="%s"/>' % (leg, v(r["rng"]["thigh"])))
    out.append('        <geom name="%s_thigh_geom" class="robot" type="capsule" size="%.4g" fromto="0 0 0 0 0 %.5g"/>'
               % (leg, r["thigh_cap_r"], -L1))
    out.append('        <body name="%s_calf" pos="0 0 %.5g">' % (leg, -L1))
    out.append('          <inertial pos="%s" mass="%.10g" fullinertia="%s"/>' % (v(calf[1]), calf[0], v(calf[2])))
    out.append('          <joint name="%s_calf_joint" axis="0 1 0" range="%s"/>' % (leg, v(r["rng"]["calf"])))
    # The calf capsule ends inside the foot sphere so a foot contact is never a calf contact.
    cr = r["calf_cap_r"]
    out.append('          <geom name="%s_calf_geom" class="robot" type="capsule" size="%.4g" fromto="0 0 0 0 0 %.5g"/>'
               % (leg, cr, -L2 + (r["foot_r"] - cr)))
    out.append('          <geom name="%s_foot" class="foot" type="sphere" size="%.4g" pos="0 0 %.5g"/>' % (leg, r["foot_r"], -L2))
    out.append('          <site name="%s_foot_site" pos="0 0 %.5g" size="0.005"/>' % (leg, -L2))
    out.append('        </body>')
    out.append('      </body>')
    out.append('    </body>')
    return out


def robot_xml(r):
    m, com, I = r["trunk"]
    o = []
    o.append('<!-- Generated by sim_host/models/gen_mjcf.py from the Unitree URDF link data. Do not edit. -->')
    o.append('<mujoco model="%s">' % r["name"])
    o.append('  <compiler angle="radian" autolimits="true"/>')
    o.append('  <!-- 1 kHz, Euler, pyramidal cone -->')
    o.append('  <option timestep="0.001" integrator="Euler" cone="pyramidal"/>')
    o.append('  <size nconmax="100" njmax="500"/>')
    o.append('  <default>')
    o.append('    <!-- armature 0.01 (menagerie); damping 0.01 N m s/rad: tiny, the motor PD does the rest -->')
    o.append('    <joint armature="0.01" damping="0.01" frictionloss="0"/>')
    o.append('    <!-- contact time constant 10 ms (MuJoCo default 20 ms): feet sink <= ~1 cm at landing, not ~2 cm')
    o.append('         (which let the calf capsule, ending 13 mm above the foot centre, touch the ground);')
    o.append('         the ground and the platforms (pks_model.cpp) use this main default too -->')
    o.append('    <geom solref="0.01 1"/>')
    o.append('    <!-- robot geoms collide with the world only (contype 1 / conaffinity 0) -->')
    o.append('    <default class="robot"><geom contype="1" conaffinity="0" condim="3" friction="0.6 0.005 0.0001" rgba="0.3 0.3 0.35 1"/></default>')
    o.append('    <default class="foot"><geom contype="1" conaffinity="0" condim="3" friction="0.8 0.005 0.0001" rgba="0.1 0.1 0.1 1"/></default>')
    o.append('  </default>')
    o.append('  <worldbody>')
    o.append('  <body name="trunk" pos="0 0 %.4g">' % r["z0"])
    o.append('    <freejoint name="root"/>')
    o.append('    <inertial pos="%s" mass="%.10g" fullinertia="%s"/>' % (v(com), m, v(I)))
    o.append('    <geom name="trunk_geom" class="robot" type="box" size="%s"/>' % v(r["trunk_box"]))
    o.append('    <site name="imu" pos="0 0 0" size="0.01"/>')
    for leg in LEGS:
        o += leg_xml(r, leg)
    o.append('  </body>')
    o.append('  </worldbody>')
    o.append('  <sensor>')
    o.append('    <accelerometer name="imu_acc" site="imu"/>')
    o.append('    <gyro name="imu_gyro" site="imu"/>')
    o.append('    <subtreecom name="com_pos" body="trunk"/>')
    o.append('    <subtreelinvel name="com_vel" body="trunk"/>')
    o.append('  </sensor>')
    o.append('</mujoco>')
    return "\n".join(o) + "\n"


if __name__ == "__main__":
    import sys
    here = os.path.dirname(os.path.abspath(__file__))
    check = "--check" in sys.argv  # exit 1 if the committed XML differs from what this writes
    bad = 0
    for r in (GO1, ALIENGO):
        path = os.path.join(here, r["name"] + ".xml")
        if check:
            with open(path) as f:
                if f.read() != robot_xml(r):
                    print("gen_mjcf: %s is stale; run python3 sim_host/models/gen_mjcf.py" % path)
                    bad = 1
        else:
            with open(path, "w") as f:
                f.write(robot_xml(r))
    sys.exit(bad)
