#!/usr/bin/env python3
"""Writes the synthetic motion assets in assets/motions/ (plain Python 3, no
third-party packages, deterministic: running it again gives the same bytes).

Usage: python3 tools/motions/make_motions.py [OUT_DIR]   (default: assets/motions
next to this script's repository root)

Each file is a pose CSV as io::ReadPoseCsv reads it: `frame,time,` + the 57 DoF
of assets/models/adult.toml in model order (root_x/y/z in metres with 5
decimals, every angle in degrees with 3 decimals) + `score` (0). Sign
conventions are README.md's "Degrees of freedom and positive directions":
x is the direction of travel (anterior), y lateral (left), z up; a positive
root_somersault is forwards, a positive shoulder abduction takes the arm
sideways away from the body (both sides), a positive hip flexion takes the
thigh forwards.

The motions:

half_twisting_somersault.csv
    The paper's synthetic movement (Yeadon, Trewartha & Knight, "Tracking
    experiments on synthetic images" and Table 1): a half-twisting forward
    somersault in 11 frames in which exactly 10 variables change, over exactly
    Table 1's ranges (max - min over the 11 frames):
      pelvis vertical   root_z                 790 mm
      pelvis A-P        root_x                 980 mm
      pelvis lateral    root_y                  10 mm
      somersault        root_somersault        282 deg
      tilt              root_tilt                6 deg
      twist             root_twist             175 deg
      L/R arm abduction l/r_shoulder_abduction 130 deg each
      L/R thigh elev.   l/r_hip_flexion         40 deg each
    The paper gives no frame rate for its 11 simulated "sets"; one whole flight
    (take-off to landing) in 10 intervals at 12.5 frames/s (0.08 s) spans
    0.8 s, the flight time that a 790 mm rise needs (sqrt(8 h / g) = 0.80 s),
    and makes the sampling as coarse as the paper's (arm changes of up to 65
    deg between frames; the paper: "up to 70 deg"). The pelvis path is
    ballistic: root_x and root_y linear in time, root_z a parabola with second
    difference -g dt^2 (g = 9.81 m/s^2), the apex at frame 5.017, so
    the take-off is the lowest frame and landing is 10.4 mm higher. Somersault
    linear in time (30 -> 312 deg), twist a smoothstep over frames 2..8
    (0 -> 175 deg) while the arms are in, tilt a half sine (0 -> 6 -> 0 deg).
    Arms: overhead at take-off (170 deg), pulled in to 40 deg for the twist
    (left over frames 0..3, right faster over 1..3: 65 deg per frame) and
    opened again (left to 150 deg, right to 130/140 deg). Thighs: piked 40
    deg at take-off, straight (0) by frame 3 until frame 7, flexed again for
    landing (left 30, right 20 deg). All other DoF are constant: 10 deg of
    elbow flexion (a natural, slightly bent arm), every other angle 0.

star_jump.csv
    A star jump as in the paper's first video movement (37 fields at 50
    fields/s = 0.72 s): 19 frames at 25 frames/s, the whole sequence one
    flight (root_z a parabola, 0.636 m rise, small forward drift). Arms go
    from the sides (abduction 5 deg) up sideways to 150 deg and back, legs
    abduct to 40 deg and back, with a little hip and knee flexion, elbow
    flexion and a small somersault/tilt sway; twist constant (the paper did
    not track it).

piked_somersault.csv
    A piked forward somersault as in the paper's second video movement (43
    fields at 50 fields/s = 0.84 s): 22 frames at 25 frames/s, one flight
    (0.865 m rise, 0.35 m forward travel). Layout take-off with arms up
    (shoulder flexion 170 deg), pike in to 115 deg of hip flexion with the
    hands to the shins (shoulder flexion 60 deg), hold, open out for landing
    (hips 5 deg, arms 100 deg). Somersault -10 -> 350 deg (360 deg), its
    rate rising in the pike (angular momentum conserved: rate proportional to
    1 / (1 + 1.5 pike)), knees straight (2 deg) but flexed a little when
    opening, small tilt and twist wobble.
"""

import math
import os
import sys

G = 9.81  # m/s^2

# DoF of assets/models/adult.toml, in model order (body::DofNames).
JOINTS = [
    "lumbar", "thoracic", "neck", "l_sternoclavicular", "r_sternoclavicular",
    "l_shoulder", "r_shoulder", "l_elbow", "r_elbow", "l_wrist", "r_wrist",
    "l_hip", "r_hip", "l_knee", "r_knee", "l_ankle", "r_ankle",
]
DOF_NAMES = ["root_x", "root_y", "root_z", "root_somersault", "root_tilt", "root_twist"] + [
    j + "_" + a for j in JOINTS for a in ("flexion", "abduction", "rotation")
]
TRANSLATIONS = 3  # root_x/y/z: metres


def smoothstep(u):
    u = min(max(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


def keyed(keys, k):
    """Piecewise smoothstep through (frame, value) keys; constant outside."""
    if k <= keys[0][0]:
        return keys[0][1]
    for (k0, v0), (k1, v1) in zip(keys, keys[1:]):
        if k <= k1:
            return v0 + (v1 - v0) * smoothstep((k - k0) / (k1 - k0))
    return keys[-1][1]


def bump(u):
    """0 at u <= 0 and u >= 1, 1 at u = 0.5, smooth (sin^2)."""
    if u <= 0.0 or u >= 1.0:
        return 0.0
    return math.sin(math.pi * u) ** 2


def base_pose():
    return {name: 0.0 for name in DOF_NAMES}


def fmt(value, decimals):
    text = "%.*f" % (decimals, value)
    if float(text) == 0.0:
        text = "%.*f" % (decimals, 0.0)  # no "-0.000"
    return text


def write(path, fps, frames):
    """frames: list of dicts DoF name -> value."""
    lines = [",".join(["frame", "time"] + DOF_NAMES + ["score"])]
    for k, pose in enumerate(frames):
        assert set(pose) == set(DOF_NAMES), "unknown or missing DoF"
        fields = [str(k), "%.6f" % (k / fps)]
        for i, name in enumerate(DOF_NAMES):
            fields.append(fmt(pose[name], 5 if i < TRANSLATIONS else 3))
        fields.append("0")
        lines.append(",".join(fields))
    with open(path, "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def half_twisting_somersault():
    fps, n = 12.5, 11
    dt = 1.0 / fps
    # root_z = z0 + b k - c k^2: c = g dt^2 / 2; b from z5 - z0 = 0.79 (the apex is
    # at k = b / 2c = 5.017, so frame 5 is the highest and frame 0 the lowest).
    c = G * dt * dt / 2.0
    b = (0.79 + 25.0 * c) / 5.0
    frames = []
    for k in range(n):
        p = base_pose()
        p["root_x"] = 0.098 * k
        p["root_y"] = 0.001 * k
        p["root_z"] = 1.0 + b * k - c * k * k
        p["root_somersault"] = 30.0 + 28.2 * k
        p["root_tilt"] = 6.0 * math.sin(math.pi * k / 10.0)
        p["root_twist"] = 175.0 * smoothstep((k - 2) / 6.0)
        p["l_shoulder_abduction"] = keyed([(0, 170.0), (3, 40.0), (6, 40.0), (9, 150.0)], k)
        p["r_shoulder_abduction"] = keyed([(1, 170.0), (3, 40.0), (6, 40.0), (8, 130.0), (10, 140.0)], k)
        p["l_hip_flexion"] = keyed([(0, 40.0), (3, 0.0), (7, 0.0), (10, 30.0)], k)
        p["r_hip_flexion"] = keyed([(0, 40.0), (3, 0.0), (7, 0.0), (10, 20.0)], k)
        p["l_elbow_flexion"] = 10.0
        p["r_elbow_flexion"] = 10.0
        frames.append(p)
    return fps, frames


def ballistic_z(t, flight, rise, z0):
    v = G * flight / 2.0
    assert abs(v * v / (2.0 * G) - rise) < 1e-9
    return z0 + v * t - G * t * t / 2.0


def star_jump():
    fps, n = 25.0, 19
    flight = (n - 1) / fps  # 0.72 s
    rise = G * flight * flight / 8.0
    frames = []
    for k in range(n):
        t = k / fps
        u = k / (n - 1)
        s = bump(u)  # 0 -> 1 (the star, mid-flight) -> 0
        p = base_pose()
        p["root_x"] = 0.05 * u
        p["root_y"] = -0.01 * u
        p["root_z"] = ballistic_z(t, flight, rise, 1.0)
        p["root_somersault"] = 4.0 * math.sin(2.0 * math.pi * u) - 1.0
        p["root_tilt"] = 2.0 * math.sin(math.pi * u)
        p["root_twist"] = 3.0
        for side, sgn in (("l", 1.0), ("r", -1.0)):
            p[side + "_shoulder_abduction"] = 5.0 + 145.0 * s
            p[side + "_shoulder_flexion"] = 10.0 * s
            p[side + "_elbow_flexion"] = 15.0 - 10.0 * s
            p[side + "_hip_abduction"] = 40.0 * s
            p[side + "_hip_flexion"] = 5.0 + 10.0 * s
            p[side + "_knee_flexion"] = 5.0 + 5.0 * s
            p[side + "_ankle_flexion"] = -20.0 * s  # toes pointed
        # A slight asymmetry, as in a real jump.
        p["r_shoulder_abduction"] -= 5.0 * s
        p["l_hip_abduction"] += 2.0 * s
        frames.append(p)
    return fps, frames


def piked_somersault():
    fps, n = 25.0, 22
    flight = (n - 1) / fps  # 0.84 s
    rise = G * flight * flight / 8.0
    # Pike amount 0..1 by frame: in over frames 2..8, held to 13, out by 18.
    pike = [keyed([(2, 0.0), (8, 1.0), (13, 1.0), (18, 0.0)], k) for k in range(n)]
    # Somersault: rate ~ 1 / inertia, inertia ~ 1 / (1 + 1.5 pike); trapezoidal
    # integration, scaled so that the total is exactly 360 deg.
    rate = [1.0 + 1.5 * q for q in pike]
    cum = [0.0]
    for k in range(1, n):
        cum.append(cum[-1] + 0.5 * (rate[k - 1] + rate[k]))
    frames = []
    for k in range(n):
        t = k / fps
        u = k / (n - 1)
        q = pike[k]
        p = base_pose()
        p["root_x"] = 0.35 * u
        p["root_y"] = 0.02 * math.sin(math.pi * u)
        p["root_z"] = ballistic_z(t, flight, rise, 1.0)
        p["root_somersault"] = -10.0 + 360.0 * cum[k] / cum[-1]
        p["root_tilt"] = 3.0 * math.sin(2.0 * math.pi * u)
        p["root_twist"] = 4.0 * math.sin(math.pi * u)
        opening = keyed([(13, 0.0), (16, 1.0), (19, 0.0)], k)  # a little knee bend as the hips open
        for side in ("l", "r"):
            p[side + "_hip_flexion"] = 5.0 + 110.0 * q
            p[side + "_hip_abduction"] = 3.0 + 2.0 * q
            p[side + "_knee_flexion"] = 2.0 + 20.0 * opening
            p[side + "_ankle_flexion"] = -25.0 * q
            p[side + "_shoulder_flexion"] = keyed([(0, 170.0), (8, 60.0), (13, 60.0), (19, 100.0)], k)
            p[side + "_shoulder_abduction"] = 10.0 + 10.0 * q
            p[side + "_elbow_flexion"] = 10.0 + 15.0 * q
        p["lumbar_flexion"] = 20.0 * q
        p["thoracic_flexion"] = 15.0 * q
        p["neck_flexion"] = 10.0 * q
        p["r_hip_flexion"] -= 4.0 * q  # the right leg a little behind
        frames.append(p)
    return fps, frames


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "assets", "motions")
    os.makedirs(out, exist_ok=True)
    for name, make in (("half_twisting_somersault", half_twisting_somersault),
                       ("star_jump", star_jump), ("piked_somersault", piked_somersault)):
        fps, frames = make()
        path = os.path.join(out, name + ".csv")
        write(path, fps, frames)
        print("%s: %d frames at %g frames/s" % (os.path.normpath(path), len(frames), fps))


if __name__ == "__main__":
    main()
