#!/usr/bin/env python3
"""Reference forward kinematics for the gtamp robot URDFs (python3 standard library only).

Run from anywhere:  python3 tests/kinematics/fk_reference.py [--no-write]

1. Computes the world pose of tool0 (base_link at identity) for each robot with a model
   that does NOT read the URDF:
     - Kinova Gen2 j2n6s300: the DH table of robots/README.md (Sources),
       T = Rz(theta) Tz(d) Tx(a) Rx(alpha) per row; tool offset = identity (DH frame 6
       already lies D6 = 0.16 m beyond actuator 6 with z along the approach).
     - ABB IRB 1600-x/1.45: a standard DH model built from the lengths in robots/README.md (Sources)
       (0.150 / 0.4865, 0.700, 0.600, 0.065), then the 0.15 m tool.
     - roof bolter and mobile base: closed-form geometric descriptions (see below and
       the comments at the top of robots/roof_bolter.urdf and robots/mobile_base.urdf).
   and writes tests/kinematics/fk_reference.json.
2. Parses each URDF with xml.etree, chains joint origins (rpy = fixed X, Y, Z) and joint
   motions, and asserts that it matches step 1 to 1e-6 at every reference case and at 50
   random configurations per robot; prints the largest error.
3. Checks that non-adjacent links keep clear of each other at every reference case that
   is marked as a documented home/zero configuration, and that an object held with the
   documented grasp does not touch the robot (surface sampling + signed distances).
"""
import json
import math
import os
import random
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
PI = math.pi
TOL = 1e-6


# ------------------------------------------------------------------ 4x4 homogeneous math
def eye():
    return [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def trans(x, y, z):
    t = eye()
    t[0][3], t[1][3], t[2][3] = x, y, z
    return t


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]]


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def rot_axis(axis, a):
    """Rodrigues rotation about a unit axis."""
    x, y, z = axis
    c, s, v = math.cos(a), math.sin(a), 1 - math.cos(a)
    return [[c + x * x * v, x * y * v - z * s, x * z * v + y * s, 0],
            [y * x * v + z * s, c + y * y * v, y * z * v - x * s, 0],
            [z * x * v - y * s, z * y * v + x * s, c + z * z * v, 0],
            [0, 0, 0, 1]]


def inv(t):
    r = [[t[j][i] for j in range(3)] for i in range(3)]
    p = [-sum(r[i][k] * t[k][3] for k in range(3)) for i in range(3)]
    return [r[0] + [p[0]], r[1] + [p[1]], r[2] + [p[2]], [0, 0, 0, 1]]


def apply(t, p):
    return [t[i][0] * p[0] + t[i][1] * p[1] + t[i][2] * p[2] + t[i][3] for i in range(3)]


def dh(a, alpha, d, theta):
    """T = Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    return mul(mul(rot_z(theta), trans(0, 0, d)), mul(trans(a, 0, 0), rot_x(alpha)))


def pose_err(a, b):
    return max(abs(a[i][j] - b[i][j]) for i in range(3) for j in range(4))


# ------------------------------------------------------------------ independent models
def kinova_fk(q):
    """Kinova Gen2 j2n6s300, DH table of robots.md (kinova-ros angle convention)."""
    rows = [
        (0.0, PI / 2, 0.2755, -q[0]),
        (0.410, PI, 0.0, q[1] - PI / 2),
        (0.0, PI / 2, -0.0098, q[2] + PI / 2),
        (0.0, PI / 3, -0.25008, q[3]),
        (0.0, PI / 3, -0.08556, q[4] - PI),
        (0.0, PI, -0.20278, q[5] + PI / 2),
    ]
    t = eye()
    for r in rows:
        t = mul(t, dh(*r))
    return t  # tool offset: identity (tool0 = DH frame 6)


def abb_fk(q):
    """ABB IRB 1600 1.45 m reach: base to J2 0.4865 up / 0.150 forward, upper arm 0.700,
    J3 to wrist centre 0.600 (no vertical elbow offset), wrist centre to flange 0.065,
    tool 0.15 beyond the flange along the flange z (approach).  Standard DH with the
    ABB sign convention (axis 2 positive = upper arm forward, axis 3 positive = forearm
    down, zero = upper arm vertical and forearm horizontal)."""
    rows = [
        (0.150, -PI / 2, 0.4865, q[0]),
        (0.700, 0.0, 0.0, q[1] - PI / 2),
        (0.0, -PI / 2, 0.0, q[2]),
        (0.0, PI / 2, 0.600, q[3]),
        (0.0, -PI / 2, 0.0, q[4]),
        (0.0, 0.0, 0.065, q[5] + PI),  # +pi: flange x points down at zero (ROS-I tool0)
    ]
    t = eye()
    for r in rows:
        t = mul(t, dh(*r))
    return mul(t, trans(0, 0, 0.15))


# Roof bolter (own design): mast axis 0.62 m in front of base_link; boom lift 0..1.2 m;
# drill-head reach 0..0.8 m along the boom, starting 0.30 m from the mast axis; tool0 on
# the wrist axis, 0.585 m above the floor at lift 0, z up.
BOLTER_MAST_X, BOLTER_REACH0, BOLTER_Z0 = 0.62, 0.30, 0.585


def bolter_fk(q):
    swing, lift, reach, wrist = q
    r = BOLTER_REACH0 + reach
    t = rot_z(swing + wrist)
    t[0][3] = BOLTER_MAST_X + r * math.cos(swing)
    t[1][3] = r * math.sin(swing)
    t[2][3] = BOLTER_Z0 + lift
    return t


# Mobile base (own design): tool0 0.515 m in front of the body centre, 0.10 m above the
# floor at lift 0, z pointing down, x forward.
MOBILE_X, MOBILE_Z0 = 0.515, 0.10


def mobile_fk(q):
    x, y, yaw, lift = q
    t = mul(rot_z(yaw), rot_x(PI))
    t[0][3] = x + MOBILE_X * math.cos(yaw)
    t[1][3] = y + MOBILE_X * math.sin(yaw)
    t[2][3] = MOBILE_Z0 + lift
    return t


def deg(d):
    return d * PI / 180


ROBOTS = [
    {
        "urdf": "robots/kinova_gen2_6dof.urdf",
        "fk": kinova_fk,
        "joints": ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"],
        "cases": [
            # home (recommended): upper arm vertical, hand straight down 0.29 m in front
            ([0.0, PI, 4 * PI / 3, PI / 2, PI, 0.0], True),
            ([0.0, PI, PI, 0.0, 0.0, 0.0], True),  # "candle": arm straight up
            ([0.7, 2.3, 1.4, -1.1, 2.6, 0.4], False),
            ([4.2, 4.1, 5.2, 2.0, -0.8, 3.9], False),
        ],
    },
    {
        "urdf": "robots/abb_irb1600.urdf",
        "fk": abb_fk,
        "joints": ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"],
        "cases": [
            ([0.0, 0.0, 0.0, 0.0, PI / 2, 0.0], True),  # home (recommended): tool pointing down
            ([0.0] * 6, True),  # all-zero (ABB calibration pose)
            ([0.5, 0.4, -0.3, 1.2, -0.9, 2.5], False),
            ([-2.1, -0.7, -2.9, -3.0, 1.6, -5.5], False),
        ],
    },
    {
        "urdf": "robots/roof_bolter.urdf",
        "fk": bolter_fk,
        "joints": ["mast_swing", "boom_lift", "drill_reach", "wrist_rotate"],
        "cases": [
            ([0.0, 0.0, 0.0, 0.0], True),  # home = all-zero
            ([0.6, 0.4, 0.5, -1.0], False),
            ([-1.4, 1.1, 0.8, 2.9], False),
            ([0.0, 0.605, 0.58, 0.3], False),  # 1.2 m bolt, tip 0.01 below the 2.4 m roof, 1.5 m ahead
        ],
    },
    {
        "urdf": "robots/mobile_base.urdf",
        "fk": mobile_fk,
        "joints": ["base_planar/x", "base_planar/y", "base_planar/yaw", "lift"],
        "cases": [
            ([0.0, 0.0, 0.0, 0.33], True),  # home (recommended): platform raised
            ([0.0, 0.0, 0.0, 0.0], True),  # all-zero
            ([1.2, -0.7, 2.4, 0.1], False),  # top grasp of a 0.2 m box on the floor
            ([-3.0, 2.5, -1.9, 0.2], False),
        ],
    },
]

# Objects held with the documented grasps (for the clearance check), per robot:
# (shape, pose of tool0 in the object frame).
GRASP_CHECKS = {
    "robots/kinova_gen2_6dof.urdf": [
        ("cube 0.044 m, top grasp", ("box", (0.044, 0.044, 0.044)), mul(trans(0, 0, 0), rot_x(PI))),
        ("box 0.08 m, top grasp", ("box", (0.08, 0.08, 0.08)), mul(trans(0, 0, 0), rot_x(PI))),
    ],
    "robots/abb_irb1600.urdf": [
        # bolt axis along tool0 y, grasped at its middle
        ("bolt r 0.0125 x 1.2 m, side grasp", ("cylinder", (0.0125, 1.2)), rot_x(PI / 2)),
    ],
    "robots/roof_bolter.urdf": [
        # tool0 at the bolt's bottom end, identity rotation
        ("bolt r 0.0125 x 1.2 m, end grasp", ("cylinder", (0.0125, 1.2)), trans(0, 0, -0.6)),
        ("bolt r 0.0125 x 1.8 m, end grasp", ("cylinder", (0.0125, 1.8)), trans(0, 0, -0.9)),
    ],
    "robots/mobile_base.urdf": [
        ("box 0.2 m, top grasp", ("box", (0.2, 0.2, 0.2)), mul(trans(0, 0, 0.1), rot_x(PI))),
    ],
}


# ------------------------------------------------------------------ URDF model
def floats(s, n=3):
    v = [float(x) for x in s.split()] if s else [0.0] * n
    assert len(v) == n, s
    return v


def origin_of(el):
    o = el.find("origin")
    xyz = floats(o.get("xyz")) if o is not None else [0.0, 0.0, 0.0]
    rpy = floats(o.get("rpy")) if o is not None else [0.0, 0.0, 0.0]
    # URDF: rotation = Rz(yaw) Ry(pitch) Rx(roll), i.e. fixed axes X, Y, Z
    return mul(trans(*xyz), mul(rot_z(rpy[2]), mul(rot_y(rpy[1]), rot_x(rpy[0]))))


class Urdf:
    def __init__(self, path):
        self.root_el = ET.parse(path).getroot()
        self.joints = {}
        self.child_joint = {}
        for j in self.root_el.findall("joint"):
            ax = j.find("axis")
            axis = floats(ax.get("xyz")) if ax is not None else [1.0, 0.0, 0.0]
            n = math.sqrt(sum(a * a for a in axis))
            lim = j.find("limit")
            rec = {
                "name": j.get("name"),
                "type": j.get("type"),
                "parent": j.find("parent").get("link"),
                "child": j.find("child").get("link"),
                "origin": origin_of(j),
                "axis": [a / n for a in axis],
                "lower": float(lim.get("lower")) if lim is not None and lim.get("lower") else None,
                "upper": float(lim.get("upper")) if lim is not None and lim.get("upper") else None,
            }
            self.joints[rec["name"]] = rec
            self.child_joint[rec["child"]] = rec
        self.links = {}
        for l in self.root_el.findall("link"):
            shapes = []
            for c in l.findall("collision"):
                g = c.find("geometry")
                if g.find("box") is not None:
                    shp = ("box", tuple(floats(g.find("box").get("size"))))
                elif g.find("cylinder") is not None:
                    cy = g.find("cylinder")
                    shp = ("cylinder", (float(cy.get("radius")), float(cy.get("length"))))
                elif g.find("sphere") is not None:
                    shp = ("sphere", (float(g.find("sphere").get("radius")),))
                else:
                    raise ValueError("unsupported geometry in link " + l.get("name"))
                shapes.append((shp, origin_of(c)))
            self.links[l.get("name")] = shapes
        roots = [n for n in self.links if n not in self.child_joint]
        assert roots == ["base_link"], roots

    def chain(self, tip):
        out = []
        link = tip
        while link in self.child_joint:
            j = self.child_joint[link]
            out.append(j)
            link = j["parent"]
        assert link == "base_link"
        return list(reversed(out))

    def movable(self, tip):
        names = []
        for j in self.chain(tip):
            if j["type"] == "planar":
                names += [j["name"] + "/x", j["name"] + "/y", j["name"] + "/yaw"]
            elif j["type"] != "fixed":
                names.append(j["name"])
        return names

    @staticmethod
    def motion(j, val):
        """Joint motion in the joint frame; val is a dict of coordinate values."""
        t, a = j["type"], j["axis"]
        if t == "fixed":
            return eye()
        if t in ("revolute", "continuous"):
            return rot_axis(a, val[j["name"]])
        if t == "prismatic":
            d = val[j["name"]]
            return trans(a[0] * d, a[1] * d, a[2] * d)
        if t == "planar":
            # translation in the plane normal to the axis, then rotation about the axis
            assert max(abs(a[0]), abs(a[1])) < 1e-12 and a[2] > 0, "planar axis must be +z"
            x, y, yaw = (val[j["name"] + s] for s in ("/x", "/y", "/yaw"))
            return mul(trans(x, y, 0), rot_z(yaw))
        raise ValueError("unsupported joint type " + t)

    def fk(self, tip, val):
        t = eye()
        for j in self.chain(tip):
            t = mul(t, mul(j["origin"], self.motion(j, val)))
        return t

    def all_link_poses(self, val):
        poses = {"base_link": eye()}
        pending = list(self.child_joint.values())
        while pending:
            rest = []
            for j in pending:
                if j["parent"] in poses:
                    poses[j["child"]] = mul(poses[j["parent"]], mul(j["origin"], self.motion(j, val)))
                else:
                    rest.append(j)
            assert len(rest) < len(pending)
            pending = rest
        return poses

    def adjacent(self, a, b):
        ja, jb = self.child_joint.get(a), self.child_joint.get(b)
        return (ja is not None and ja["parent"] == b) or (jb is not None and jb["parent"] == a)


# ------------------------------------------------------------------ clearance by sampling
def sdf(shape, p):
    kind, dims = shape
    if kind == "box":
        q = [abs(p[i]) - dims[i] / 2 for i in range(3)]
        outside = math.sqrt(sum(max(v, 0.0) ** 2 for v in q))
        return outside + min(max(q), 0.0)
    if kind == "cylinder":
        r, length = dims
        dr = math.hypot(p[0], p[1]) - r
        dz = abs(p[2]) - length / 2
        return min(max(dr, dz), 0.0) + math.hypot(max(dr, 0.0), max(dz, 0.0))
    if kind == "sphere":
        return math.sqrt(sum(v * v for v in p)) - dims[0]
    raise ValueError(kind)


def grid(lo, hi, step):
    n = max(1, int(math.ceil((hi - lo) / step)))
    return [lo + (hi - lo) * i / n for i in range(n + 1)]


def surface(shape, step):
    kind, dims = shape
    pts = []
    if kind == "box":
        h = [d / 2 for d in dims]
        for ax in range(3):
            u, v = [i for i in range(3) if i != ax]
            for s in (-h[ax], h[ax]):
                for a in grid(-h[u], h[u], step):
                    for b in grid(-h[v], h[v], step):
                        p = [0.0, 0.0, 0.0]
                        p[ax], p[u], p[v] = s, a, b
                        pts.append(p)
    elif kind == "cylinder":
        r, length = dims
        n = max(8, int(math.ceil(2 * PI * r / step)))
        for z in grid(-length / 2, length / 2, step):
            for i in range(n):
                pts.append([r * math.cos(2 * PI * i / n), r * math.sin(2 * PI * i / n), z])
        for z in (-length / 2, length / 2):
            for rr in grid(0, r, step):
                m = max(1, int(math.ceil(2 * PI * rr / step)))
                for i in range(m):
                    pts.append([rr * math.cos(2 * PI * i / m), rr * math.sin(2 * PI * i / m), z])
    else:
        r = dims[0]
        n = max(8, int(math.ceil(PI * r / step)))
        for i in range(n + 1):
            th = PI * i / n
            m = max(1, int(math.ceil(2 * PI * r * math.sin(th) / step)))
            for k in range(m):
                ph = 2 * PI * k / m
                pts.append([r * math.sin(th) * math.cos(ph), r * math.sin(th) * math.sin(ph), r * math.cos(th)])
    return pts


def bounding_radius(shape):
    kind, dims = shape
    if kind == "box":
        return math.sqrt(sum((d / 2) ** 2 for d in dims))
    if kind == "cylinder":
        return math.hypot(dims[0], dims[1] / 2)
    return dims[0]


def clearance(sa, ta, sb, tb, step=0.004, far=0.05):
    """Approximate distance between two placed shapes (negative = penetration depth).
    Returns a lower bound when the bounding spheres are more than `far` apart."""
    ca, cb = [ta[i][3] for i in range(3)], [tb[i][3] for i in range(3)]
    lb = math.dist(ca, cb) - bounding_radius(sa) - bounding_radius(sb)
    if lb > far:
        return lb
    best = float("inf")
    for (s1, t1, s2, t2) in ((sa, ta, sb, tb), (sb, tb, sa, ta)):
        rel = mul(inv(t2), t1)
        for p in surface(s1, step):
            best = min(best, sdf(s2, apply(rel, p)))
    return best


def self_clearance(model, val):
    poses = model.all_link_poses(val)
    names = [n for n in model.links if model.links[n]]
    worst = (float("inf"), None)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if model.adjacent(a, b):
                continue
            for sa, oa in model.links[a]:
                for sb, ob in model.links[b]:
                    d = clearance(sa, mul(poses[a], oa), sb, mul(poses[b], ob))
                    if d < worst[0]:
                        worst = (d, (a, b))
    return worst


def grasp_clearance(model, val, shape, tool_in_object):
    poses = model.all_link_poses(val)
    t_obj = mul(poses["tool0"], inv(tool_in_object))
    worst = (float("inf"), None)
    for n, shapes in model.links.items():
        for s, o in shapes:
            d = clearance(shape, t_obj, s, mul(poses[n], o))
            if d < worst[0]:
                worst = (d, n)
    return worst


# ------------------------------------------------------------------ main
def coord_values(names, q):
    return dict(zip(names, q))


def random_config(model, names, rng):
    q = []
    for n in names:
        if "/" in n:
            q.append(rng.uniform(-PI, PI) if n.endswith("/yaw") else rng.uniform(-5, 5))
            continue
        j = model.joints[n]
        if j["type"] == "continuous":
            q.append(rng.uniform(-2 * PI, 2 * PI))
        else:
            q.append(rng.uniform(j["lower"], j["upper"]))
    return q


def within_limits(model, names, q):
    for n, v in zip(names, q):
        if "/" in n:
            continue
        j = model.joints[n]
        if j["lower"] is not None and not (j["lower"] - 1e-12 <= v <= j["upper"] + 1e-12):
            return False
    return True


def clean(v):
    """Round away float noise (|v| < 1e-12 -> 0.0) so the JSON stays readable."""
    v = float(round(v, 12))
    return 0.0 if v == 0 else v


def dump(out):
    """The JSON with one line per case."""
    lines = ['{"robots": [']
    for i, r in enumerate(out["robots"]):
        lines.append('  {"urdf": %s, "tool_link": %s,' % (json.dumps(r["urdf"]), json.dumps(r["tool_link"])))
        lines.append('   "joints": %s,' % json.dumps(r["joints"]))
        lines.append('   "cases": [')
        for k, c in enumerate(r["cases"]):
            lines.append("    " + json.dumps(c) + ("," if k + 1 < len(r["cases"]) else ""))
        lines.append("   ]}" + ("," if i + 1 < len(out["robots"]) else ""))
    lines.append("]}")
    return "\n".join(lines) + "\n"


def main():
    write = "--no-write" not in sys.argv
    rng = random.Random(20240611)
    out = {"robots": []}
    max_err = 0.0
    failures = []
    for rob in ROBOTS:
        model = Urdf(os.path.join(ROOT, rob["urdf"]))
        names = model.movable("tool0")
        assert names == rob["joints"], (rob["urdf"], names)
        entry = {"urdf": rob["urdf"], "tool_link": "tool0", "joints": names, "cases": []}
        rob_err = 0.0
        configs = [c for c, _ in rob["cases"]] + [random_config(model, names, rng) for _ in range(50)]
        for k, q in enumerate(configs):
            assert within_limits(model, names, q), (rob["urdf"], q)
            ref = rob["fk"](q)
            got = model.fk("tool0", coord_values(names, q))
            e = pose_err(ref, got)
            rob_err = max(rob_err, e)
            if e > TOL:
                failures.append("%s config %d %s: error %.3g" % (rob["urdf"], k, q, e))
            if k < len(rob["cases"]):
                entry["cases"].append({
                    "q": [float(v) for v in q],
                    "position": [clean(ref[i][3]) for i in range(3)],
                    "rotation": [clean(ref[i][j]) for i in range(3) for j in range(3)],
                })
        max_err = max(max_err, rob_err)
        print("%-32s FK max |URDF - reference| = %.3e over %d configurations" % (rob["urdf"], rob_err, len(configs)))
        for (q, is_home), case in zip(rob["cases"], entry["cases"]):
            if not is_home:
                continue
            d, pair = self_clearance(model, coord_values(names, q))
            print("    self clearance at %s: %.4f m (closest non-adjacent pair %s)" % ([round(v, 4) for v in q], d, pair))
            if d <= 0.005:
                failures.append("%s: non-adjacent links %s only %.4f m apart at %s" % (rob["urdf"], pair, d, q))
        home = rob["cases"][0][0]
        for label, shape, tio in GRASP_CHECKS.get(rob["urdf"], []):
            d, link = grasp_clearance(model, coord_values(names, home), shape, tio)
            print("    held %s at home: clearance %.4f m (closest link %s)" % (label, d, link))
            if d <= 0.005:
                failures.append("%s: held %s touches %s (%.4f m)" % (rob["urdf"], label, link, d))
        out["robots"].append(entry)
    print("max FK error over all robots: %.3e (tolerance %.0e)" % (max_err, TOL))
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        sys.exit(1)
    if write:
        path = os.path.join(HERE, "fk_reference.json")
        with open(path, "w") as f:
            f.write(dump(out))
        assert json.load(open(path)) == out
        print("wrote", os.path.relpath(path, ROOT))


if __name__ == "__main__":
    main()
