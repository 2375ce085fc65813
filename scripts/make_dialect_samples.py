#!/usr/bin/env python3
"""Writes tests/data/dialects/: kinema's sample walk as three other tools write ASF/AMC.

Each file reproduces the structure of one exporter's output (issue 10), not its data: the
skeleton and motion are data/sample.asf and data/sample.amc (the first 61 frames).

- mocapplayer.amc: what the USC/CMU mocapPlayer's `interpolate` writes (Motion::writeAMCfile
  with forceAllJointsBe3DOF): `:FULLY-SPECIFIED`, `:FORCE-ALL-JOINTS-BE-3DOF`, `:DEGREES`;
  every bone with DOFs given three rotations (its own, then those it lacks in the order x,
  y, z), the first bone after the root and bones without DOFs left out, numbers as C++
  streams print them (6 significant digits). The frames between keyframes (every 4th) are
  slerped as quaternions of Rz·Ry·Rx and turned back into Euler angles, as its quaternion
  interpolation does, so the added rotations are small but not zero. Read with
  data/sample.asf.
- hdm05.asf/.amc: a VICON BodyLanguage export as in the HDM05 database: its header and
  :documentation, zero-length finger bones (`length 0`) without DOFs that the AMC still
  gives `0 0 0`, and numbers with Windows' three-digit exponents (6.3e-015).
- motiondata.asf/.amc: a "MotionData" exporter: `:name` left empty, a dummy bone of
  `direction 0 0 0` between the root and the legs and spine, CRLF line ends, `:RADIANS`, and
  bones it does not animate (toes, hands) never listed.

    python3 scripts/make_dialect_samples.py
"""
import math
import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "tests", "data", "dialects")
FRAMES = 61
KEY_EVERY = 4


def read_sample():
    asf = open(os.path.join(ROOT, "data", "sample.asf")).read()
    frames, current = [], None
    for line in open(os.path.join(ROOT, "data", "sample.amc")):
        t = line.split()
        if not t or t[0].startswith("#") or t[0].startswith(":"):
            continue
        if len(t) == 1:
            current = []
            frames.append(current)
        else:
            current.append((t[0], [float(v) for v in t[1:]]))
    return asf, frames[:FRAMES]


def bone_dofs(asf):
    dofs, name = {"root": ["tx", "ty", "tz", "rx", "ry", "rz"]}, None
    for line in asf.splitlines():
        t = line.split()
        if t and t[0] == "name":
            name = t[1]
            dofs[name] = []
        elif t and t[0] == "dof":
            dofs[name] = t[1:]
    return dofs


# Quaternions (w, x, y, z) for mocapPlayer's R = Rz·Ry·Rx.
def q_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def q_axis(axis, deg):
    h = math.radians(deg) / 2
    v = [0.0, 0.0, 0.0]
    v[axis] = math.sin(h)
    return (math.cos(h), *v)


def euler_to_q(rx, ry, rz):
    return q_mul(q_axis(2, rz), q_mul(q_axis(1, ry), q_axis(0, rx)))


def q_to_euler(q):
    w, x, y, z = q
    r00 = 1 - 2 * (y * y + z * z)
    r10 = 2 * (x * y + w * z)
    r20 = 2 * (x * z - w * y)
    r21 = 2 * (y * z + w * x)
    r22 = 1 - 2 * (x * x + y * y)
    ry = math.degrees(math.asin(max(-1.0, min(1.0, -r20))))
    return math.degrees(math.atan2(r21, r22)), ry, math.degrees(math.atan2(r10, r00))


def slerp(a, b, t):
    d = sum(p * q for p, q in zip(a, b))
    if d < 0:
        b, d = tuple(-v for v in b), -d
    if d > 0.9995:
        r = tuple(p + t * (q - p) for p, q in zip(a, b))
    else:
        th = math.acos(d)
        r = tuple((math.sin((1 - t) * th) * p + math.sin(t * th) * q) / math.sin(th)
                  for p, q in zip(a, b))
    n = math.sqrt(sum(v * v for v in r))
    return tuple(v / n for v in r)


def g6(v):
    """A C++ stream's default: 6 significant digits, %g."""
    return "%g" % v


def mocapplayer(asf, frames):
    dofs = bone_dofs(asf)
    order = [n for n in dofs if n != "root"]  # ASF order
    def rotations(name, values):
        r = {"rx": 0.0, "ry": 0.0, "rz": 0.0}
        own = dofs[name][3:] if name == "root" else dofs[name]
        for d, v in zip(own, values[3:] if name == "root" else values):
            r[d] = v
        return r
    poses = [{n: v for n, v in f} for f in frames]
    out = [":FULLY-SPECIFIED", ":FORCE-ALL-JOINTS-BE-3DOF", ":DEGREES"]
    for f in range(len(frames)):
        k0 = f - f % KEY_EVERY
        k1 = min(k0 + KEY_EVERY, len(frames) - 1)
        t = 0.0 if k1 == k0 else (f - k0) / (k1 - k0)
        out.append(str(f + 1))
        for name in ["root"] + order[1:]:  # writeAMCfile starts at bone 2
            if not dofs[name]:
                continue
            a = rotations(name, poses[k0].get(name, [0.0] * 6))
            b = rotations(name, poses[k1].get(name, [0.0] * 6))
            rx, ry, rz = q_to_euler(slerp(euler_to_q(a["rx"], a["ry"], a["rz"]),
                                          euler_to_q(b["rx"], b["ry"], b["rz"]), t))
            r = {"rx": rx, "ry": ry, "rz": rz}
            if name == "root":
                p0, p1 = poses[k0]["root"][:3], poses[k1]["root"][:3]
                pos = [p + t * (q - p) for p, q in zip(p0, p1)]
                out.append("root " + " ".join(g6(v) for v in pos + [rx, ry, rz]))
                continue
            own = dofs[name]
            listed = own + [d for d in ("rx", "ry", "rz") if d not in own]
            out.append(name + " " + " ".join(g6(r[d]) for d in listed))
    return "\n".join(out) + "\n"


def windows_exponent(v):
    s = "%g" % v
    return re.sub(r"e([+-])(\d\d)$", r"e\g<1>0\2", s)


def hdm05(asf, frames):
    header = ("# AST/ASF file generated using VICON BodyLanguage\n"
              "# -----------------------------------------------\n"
              ":version 1.10\n:name VICON\n:units\n  mass 1.0\n  length 0.45\n  angle deg\n"
              ":documentation\n"
              "   .ast/.asf automatically generated from VICON data using\n"
              "   VICON BodyBuilder and BodyLanguage model BRILLIANT.MOD\n")
    body = asf[asf.index(":root"):]
    fingers = ""
    for i, side in enumerate("lr"):
        fingers += ("  begin\n     id %d\n     name %sfingers\n     direction 0 -1 0\n"
                    "     length 0\n     axis 0 0 0  XYZ\n  end\n" % (30 + i, side))
    body = body.replace(":hierarchy", fingers + ":hierarchy")
    body = body.replace("    lhand\n", "    lhand lfingers\n") if "    lhand\n" in body else body
    body = re.sub(r"(\n\s*)end\s*$", r"\1lhand lfingers\1rhand rfingers\1end\n", body)
    out = ["#!OML:ASF D:\\HDM05\\Data\\HDM_bd.asf", ":FULLY-SPECIFIED", ":DEGREES"]
    for f, frame in enumerate(frames):
        out.append(str(f + 1))
        for name, values in frame:
            # A touch of capture noise where the sample is exactly zero, as VICON prints it.
            vals = [v if v != 0 else 6.33626e-15 * (1 if (f + len(name)) % 2 else -1)
                    for v in values]
            out.append(name + " " + " ".join(windows_exponent(v) for v in vals))
            if name in ("lhand", "rhand"):
                out.append(name[0] + "fingers 0 0 0")
    return header + body, "\n".join(out) + "\n"


def motiondata(asf, frames):
    body = asf[asf.index(":units"):]
    header = "# MotionData exporter 2.1\n:version 1.10\n:name\n"
    dummy = ("  begin\n    id 99\n    name hips\n    direction 0 0 0\n    length 0\n"
             "    axis 0 0 0 XYZ\n  end\n")
    body = body.replace(":bonedata\n", ":bonedata\n" + dummy)
    hier = body[body.index(":hierarchy"):]
    root_line = re.search(r"\n(\s*)root (.*)\n", hier)
    new_hier = hier.replace(root_line.group(0),
                            "\n%sroot hips\n%ships %s\n" % (root_line.group(1), root_line.group(1),
                                                            root_line.group(2)))
    body = body.replace(hier, new_hier)
    skipped = {"ltoes", "rtoes", "lhand", "rhand"}
    out = ["# MotionData exporter 2.1", ":FULLY-SPECIFIED", ":RADIANS"]
    dofs = bone_dofs(asf)
    for f, frame in enumerate(frames):
        out.append(str(f))
        for name, values in frame:
            if name in skipped:
                continue
            own = dofs[name]
            conv = [math.radians(v) if d.startswith("r") else v for d, v in zip(own, values)]
            out.append(name + " " + " ".join("%.7f" % v for v in conv))
    return (header + body).replace("\n", "\r\n"), "\r\n".join(out) + "\r\n"


def main():
    asf, frames = read_sample()
    os.makedirs(OUT, exist_ok=True)
    def write(name, text):
        with open(os.path.join(OUT, name), "w", newline="") as f:
            f.write(text)
    write("mocapplayer.amc", mocapplayer(asf, frames))
    a, m = hdm05(asf, frames)
    write("hdm05.asf", a)
    write("hdm05.amc", m)
    a, m = motiondata(asf, frames)
    write("motiondata.asf", a)
    write("motiondata.amc", m)


if __name__ == "__main__":
    main()
