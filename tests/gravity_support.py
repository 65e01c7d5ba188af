"""Shared by the gravity and inertia tests: the gravity kernels evaluated on numbers, the two oracles
(Pinocchio, iDynTree: each with its own URDF parser) and the hand-made URDFs of each inertial case.

Quarter turns. screwgen takes an rpy angle within 1e-9 of k·π/2 as exactly k·π/2 (documented in its
URDF reader); a URDF that writes π/2 as 1.57079632679 then differs from Pinocchio's reading by
5e-12 in the rotation. The oracles read a copy of the URDF whose such angles are written as the
double nearest k·π/2 (:func:`snapped_urdf`), so that a 1e-12 comparison compares the gravity, not
the rounding of π.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import sympy as sp

from screwgen.codegen.robots import robot

from robot_support import Generated, PinocchioOracle, load_module, urdf_mimics

SNAP_ANGLE = 1e-9


# ----------------------------------------------------------------------------------------------
# the description, and the oracles' copy of it
# ----------------------------------------------------------------------------------------------

def load(path: Path) -> robot.Robot:
    """The mechanism of a description, with its inertials (screwgen's reader)."""
    return robot.read(path)


def generate(source: Path, frames: list[str], out: Path, payload: str | None = None,
             allow_nonphysical: bool = False) -> Generated:
    """``screwgen robot SOURCE --frame F ... --gravity [--payload P] --out OUT``, the loops built, both
    modules loaded."""
    from screwgen.codegen.output import build
    from screwgen.codegen.output import generate as gen

    ks, target, rb = robot.load(source, frames, None, gravity=True, payload=payload,
                                allow_nonphysical=allow_nonphysical)
    gen.generate(ks, out, target)
    build.build(out)
    tag = f"gravity_{rb.name}_{abs(hash(str(out)))}"
    return Generated(rb, dict(target.constants)["FRAMES"], out, load_module(tag + "_np", out / "numpy" / "__init__.py"),
                     load_module(tag + "_ca", out / "casadi" / "__init__.py"), ks, target)


def snapped_urdf(path: Path, out_dir: Path) -> Path:
    """A copy of the URDF whose rpy angles within 1e-9 of k·π/2 are written as the double nearest
    k·π/2 (the rule of screwgen's reader), for the oracles."""
    text = Path(path).read_text()

    def fix(m):
        vals = []
        for a in m.group(2).split():
            try:
                x = float(a)
            except ValueError:  # not a number (an unexpanded xacro expression the reader never reads)
                vals.append(a)
                continue
            k = round(x / (math.pi / 2))
            vals.append(repr(k * (math.pi / 2)) if abs(x - k * math.pi / 2) <= SNAP_ANGLE else a)
        return f'{m.group(1)}"{" ".join(vals)}"'

    out = Path(out_dir) / Path(path).name
    out.write_text(re.sub(r'(\brpy\s*=\s*)"([^"]*)"', fix, text))
    return out


# ----------------------------------------------------------------------------------------------
# screwgen's derivations on numbers
# ----------------------------------------------------------------------------------------------

class Derived:
    """τ_g(q, g), U(q, g), c(q), J_c(q) from screwgen's gravity kernels (the barycentric recursion),
    their lowered straight-line code run in Python (math's functions; each temporary once), with a
    payload (m_p, c_p) on the link ``payload`` if given."""

    def __init__(self, mech: robot.Robot, payload: str | None = None, frames: str = "cheapest",
                 only: tuple[str, ...] | None = None):
        from screwgen.codegen.lowering import lower
        from screwgen.codegen.robots import gravity as rg

        self.n = mech.n
        self.mass = float(rg.Model(mech).mass)
        ks = {k.name: k for k in rg.kernels(mech, payload, frames=frames) if only is None or k.name in only}
        self._f = {name: _python(lower(k)) for name, k in ks.items()}
        self.payload = payload

    def tau(self, q, g, mp=0.0, cp=(0.0, 0.0, 0.0)) -> np.ndarray:
        if self.payload is None:
            return np.array(self._f["gravity_torque"](q, g)[0], dtype=float)
        return np.array(self._f["gravity_torque_payload"](q, g, [mp], cp)[0], dtype=float)

    def U(self, q, g, mp=0.0, cp=(0.0, 0.0, 0.0)) -> float:
        if self.payload is None:
            return float(self._f["potential_energy"](q, g)[0][0])
        return float(self._f["potential_energy_payload"](q, g, [mp], cp)[0][0])

    def com(self, q) -> tuple[np.ndarray, np.ndarray]:
        c, J = self._f["com"](q)
        return np.array(c, dtype=float), np.array(J, dtype=float).reshape(3, self.n)


def _python(low):
    """The lowered kernel as a Python function of flat inputs returning flat outputs: each temporary
    assigned once, in order (SymPy's Python printer, math's functions)."""
    from sympy.printing.pycode import pycode

    names = {}
    lines = []
    params = []
    for i, (arg, m) in enumerate(low.inputs):
        params.append(f"a{i}")
        for k, e in enumerate(m):
            if isinstance(e, sp.Symbol):
                names[e] = f"a{i}[{k}]"
    sub = {s: sp.Symbol(v) for s, v in names.items()}
    for t, e in low.temps:
        lines.append(f"    {t} = {pycode(e.xreplace(sub))}")
    outs = ", ".join("[" + ", ".join(pycode(sp.sympify(e).xreplace(sub)) for e in es) + "]" for _, es in low.outputs)
    src = f"def f({', '.join(params)}):\n" + "\n".join(lines) + f"\n    return ({outs},)\n"
    scope = {"math": math}
    exec(compile(src, f"<{low.kernel.name}>", "exec"), scope)
    return scope["f"]


# ----------------------------------------------------------------------------------------------
# Pinocchio
# ----------------------------------------------------------------------------------------------

class PinocchioGravity(PinocchioOracle):
    """Pinocchio's computeGeneralizedGravity, computePotentialEnergy, centerOfMass and
    jacobianCenterOfMass in screwgen's coordinates (τ = Aᵀ τ_all, J_c = J_c,all A), with its
    model.gravity set to g; a payload as a body appended to the joint of frame ``payload``."""

    def __init__(self, urdf: Path, mech: robot.Robot, payload: str | None = None):
        super().__init__(urdf, mech)
        self.payload = payload

    def _model(self, mp=0.0, cp=(0.0, 0.0, 0.0)):
        pin = self.pin
        if self.payload is None or mp == 0:
            return self.model, self.data
        model = self.model.copy()
        f = model.frames[model.getFrameId(self.payload, pin.FrameType.BODY)]
        lever = f.placement.act(np.asarray(cp, dtype=float))
        model.appendBodyToJoint(f.parentJoint, pin.Inertia(mp, lever, np.zeros((3, 3))), pin.SE3.Identity())
        return model, model.createData()

    def tau(self, q, g, mp=0.0, cp=(0.0, 0.0, 0.0)) -> np.ndarray:
        model, data = self._model(mp, cp)
        model.gravity.linear = np.asarray(g, dtype=float)
        t = self.pin.computeGeneralizedGravity(model, data, self.config(q))
        return np.array([t[iv] for _, _, _, iv in self.slots]) @ self.A

    def U(self, q, g, mp=0.0, cp=(0.0, 0.0, 0.0)) -> float:
        model, data = self._model(mp, cp)
        model.gravity.linear = np.asarray(g, dtype=float)
        return float(self.pin.computePotentialEnergy(model, data, self.config(q)))

    def com(self, q):
        qp = self.config(q)
        c = self.pin.centerOfMass(self.model, self.data, qp).copy()
        J = self.pin.jacobianCenterOfMass(self.model, self.data, qp)
        return c, np.stack([J[:, iv] for _, _, _, iv in self.slots], axis=1) @ self.A

    def mass(self) -> float:
        """The mass of the bodies carried by joints 1..n (the root's group is merged into the universe)."""
        return float(sum(self.model.inertias[i].mass for i in range(1, self.model.njoints)))


# ----------------------------------------------------------------------------------------------
# iDynTree (its own URDF parser)
# ----------------------------------------------------------------------------------------------

class IDynTreeGravity:
    """iDynTree's KinDynComputations on the URDF, its base fixed at the root link: the generalized
    gravity forces' joint part, and the centre of mass and its Jacobian converted to the moving links
    (iDynTree's include the root link and the links fixed to it, which do not move)."""

    def __init__(self, urdf: Path, mech: robot.Robot):
        try:
            import idyntree.bindings as idt
        except ImportError as e:  # a test dependency: say how to get it
            raise AssertionError("iDynTree is missing: pip install -e '.[test]' (idyntree)") from e
        self.idt = idt
        self.loader = loader = idt.ModelLoader()  # owns the model: kept alive with it
        assert loader.loadModelFromFile(str(urdf)), f"iDynTree cannot load {urdf}"
        self.model = loader.model()
        self.kd = idt.KinDynComputations()
        assert self.kd.loadRobotModel(self.model)
        assert self.kd.setFloatingBase(mech.links[0])
        self.mech = mech
        dof = self.model.getNrOfDOFs()
        names = [self.model.getJointName(j) for j in range(self.model.getNrOfJoints())
                 if self.model.getJoint(j).getNrOfDOFs() == 1]
        assert len(names) == dof
        self.names = names
        self.mimics = urdf_mimics(urdf)  # mimic expansion by the URDF's own tags
        self.slots = [(nm, None, 1, None) for nm in names]
        self.rb = mech
        b = self.angles(np.zeros(mech.n))
        self.A = np.stack([self.angles(e) - b for e in np.eye(mech.n)], axis=1)
        self.total = self.model.getTotalMass()
        self.root_mass, self.root_moment = self._root_group()

    angles = PinocchioOracle.angles  # every joint's angle from q, by the URDF's <mimic> tags

    def _state(self, q, g=(0.0, 0.0, -9.81)):
        idt = self.idt
        s = idt.VectorDynSize.FromPython(self.angles(np.asarray(q, dtype=float)))
        zero = idt.VectorDynSize.FromPython(np.zeros(len(self.names)))
        assert self.kd.setRobotState(idt.Transform.Identity(), s, idt.Twist.Zero(), zero,
                                     idt.Vector3.FromPython(np.asarray(g, dtype=float)))

    def _root_group(self):
        """Mass and first moment (root frame) of the root link and the links fixed to it."""
        idt, model = self.idt, self.model
        base = model.getLinkIndex(self.mech.links[0])
        group, frontier = {base}, [base]
        while frontier:
            link = frontier.pop()
            for j in range(model.getNrOfJoints()):
                joint = model.getJoint(j)
                if joint.getNrOfDOFs() != 0:
                    continue
                a, b = joint.getFirstAttachedLink(), joint.getSecondAttachedLink()
                for x, y in ((a, b), (b, a)):
                    if x == link and y not in group:
                        group.add(y)
                        frontier.append(y)
        self._state(np.zeros(self.mech.n))
        m, h = 0.0, np.zeros(3)
        for link in group:
            I = model.getLink(link).getInertia()
            T = self.kd.getWorldTransform(link).asHomogeneousTransform().toNumPy()
            c = I.getCenterOfMass().toNumPy()
            m += I.getMass()
            h += I.getMass() * (T[:3, :3] @ c + T[:3, 3])
        return m, h

    def tau(self, q, g) -> np.ndarray:
        self._state(q, g)
        t = self.idt.FreeFloatingGeneralizedTorques(self.model)
        assert self.kd.generalizedGravityForces(t)
        return t.jointTorques().toNumPy() @ self.A

    def com(self, q):
        """(c, J_c) of the moving links."""
        self._state(q)
        c_all = self.kd.getCenterOfMassPosition().toNumPy()
        J = self.idt.MatrixDynSize(3, 6 + len(self.names))
        assert self.kd.getCenterOfMassJacobian(J)
        moving = self.total - self.root_mass
        c = (self.total * c_all - self.root_moment) / moving
        return c, (self.total / moving) * J.toNumPy()[:, 6:] @ self.A

    def U(self, q, g) -> float:
        """−M g·c over the moving links."""
        c, _ = self.com(q)
        return float(-(self.total - self.root_mass) * np.dot(g, c))


def relative_error(got, ref) -> float:
    """max |got − ref| / max(|ref|_∞, 1e-300): one relative error for a whole vector or matrix."""
    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    assert got.shape == ref.shape, (got.shape, ref.shape)
    assert np.all(np.isfinite(got)) and np.all(np.isfinite(ref)), (got, ref)
    scale = max(float(np.max(np.abs(ref))) if ref.size else 0.0, 1e-300)
    return float(np.max(np.abs(got - ref))) / scale if ref.size else 0.0


# ----------------------------------------------------------------------------------------------
# hand-made URDFs, one per inertial case
# ----------------------------------------------------------------------------------------------

def _f(x) -> str:
    return " ".join(repr(float(v)) for v in np.atleast_1d(x))


def _rotation(rpy) -> np.ndarray:
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    Ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    Rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


class _Writer:
    """A URDF written link by link, numbers drawn from one seeded generator."""

    def __init__(self, seed: int):
        self.rng = np.random.default_rng(seed)
        self.parts: list[str] = []

    def tensor(self) -> str:
        """A physical tensor: principal moments that satisfy the triangle inequality, in generic axes."""
        a, b = self.rng.uniform(0.01, 0.05, 2)
        c = self.rng.uniform(abs(a - b) + 0.001, a + b - 0.001)
        R = _rotation(self.rng.uniform(-np.pi, np.pi, 3))
        I = R @ np.diag([a, b, c]) @ R.T
        I = [[float(x) for x in row] for row in I]
        return (f'<inertia ixx="{I[0][0]!r}" ixy="{I[0][1]!r}" ixz="{I[0][2]!r}" iyy="{I[1][1]!r}" '
                f'iyz="{I[1][2]!r}" izz="{I[2][2]!r}"/>')

    def inertial(self, origin: str = "rotated", mass: float | None = None) -> str:
        m = float(self.rng.uniform(0.5, 3.0)) if mass is None else mass
        if origin == "omitted":
            o = ""
        elif origin == "translated":
            o = f'<origin xyz="{_f(self.rng.uniform(-0.1, 0.1, 3))}"/>'
        else:
            o = f'<origin xyz="{_f(self.rng.uniform(-0.1, 0.1, 3))}" rpy="{_f(self.rng.uniform(-3, 3, 3))}"/>'
        tensor = self.tensor() if m > 0 else '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'
        return f'<inertial>{o}<mass value="{m!r}"/>{tensor}</inertial>'

    def link(self, name: str, inertial: str = "") -> None:
        self.parts.append(f'<link name="{name}">{inertial}</link>')

    def joint(self, name: str, kind: str, parent: str, child: str, extra: str = "") -> None:
        o = f'<origin xyz="{_f(self.rng.uniform(-0.3, 0.3, 3))}" rpy="{_f(self.rng.uniform(-3, 3, 3))}"/>'
        axis = "" if kind == "fixed" else f'<axis xyz="{_f(self.rng.normal(size=3))}"/>'
        limit = '<limit lower="-2" upper="2" effort="10" velocity="1"/>' if kind in ("revolute", "prismatic") else ""
        self.parts.append(f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                          f'{o}{axis}{limit}{extra}</joint>')

    def text(self, name: str) -> str:
        return f'<?xml version="1.0"?>\n<robot name="{name}">\n' + "\n".join(self.parts) + "\n</robot>\n"


def hand_made(case: str) -> str:
    """A URDF of generic joints (origins with generic rpy, generic axes) for one inertial case:

    - ``rotated``: every inertial with a rotated origin (xyz and rpy) and a full tensor;
    - ``omitted``: no inertial has an <origin> (the identity);
    - ``fixed_child``: a moving link carries a fixed child with its own rotated inertia, and the
      root a fixed child with mass (on a fixed base it never moves);
    - ``massless``: a link without <inertial> and one of mass 0 between massive ones;
    - ``fixed_chain``: three fixed links in a row, each with mass, between two moving joints (the
      second moving joint's parent is a fixed link);
    - ``kinds``: revolute, continuous and prismatic joints and a mimic joint, root with mass.
    """
    w = _Writer(seed=sum(map(ord, case)))
    if case == "rotated":
        w.link("base")
        for i in range(1, 5):
            w.link(f"l{i}", w.inertial("rotated"))
            w.joint(f"j{i}", "revolute", "base" if i == 1 else f"l{i - 1}", f"l{i}")
    elif case == "omitted":
        w.link("base")
        for i in range(1, 4):
            w.link(f"l{i}", w.inertial("omitted"))
            w.joint(f"j{i}", "revolute", "base" if i == 1 else f"l{i - 1}", f"l{i}")
    elif case == "fixed_child":
        w.link("base", w.inertial("rotated"))
        w.link("plate", w.inertial("rotated"))
        w.joint("base_plate", "fixed", "base", "plate")
        w.link("l1", w.inertial("rotated"))
        w.joint("j1", "revolute", "plate", "l1")
        w.link("l2", w.inertial("translated"))
        w.joint("j2", "revolute", "l1", "l2")
        w.link("tool", w.inertial("rotated"))
        w.joint("l2_tool", "fixed", "l2", "tool")
        w.link("l3", w.inertial("rotated"))
        w.joint("j3", "revolute", "l2", "l3")
    elif case == "massless":
        w.link("base")
        w.link("l1", w.inertial("rotated"))
        w.joint("j1", "revolute", "base", "l1")
        w.link("l2")
        w.joint("j2", "revolute", "l1", "l2")
        w.link("l3", w.inertial("rotated", mass=0.0))
        w.joint("j3", "revolute", "l2", "l3")
        w.link("l4", w.inertial("rotated"))
        w.joint("j4", "revolute", "l3", "l4")
    elif case == "fixed_chain":
        w.link("base")
        w.link("l1", w.inertial("rotated"))
        w.joint("j1", "revolute", "base", "l1")
        for i, parent in enumerate(("l1", "f1", "f2"), start=1):
            w.link(f"f{i}", w.inertial("rotated"))
            w.joint(f"fix{i}", "fixed", parent, f"f{i}")
        w.link("l2", w.inertial("rotated"))
        w.joint("j2", "revolute", "f3", "l2")
        w.link("l3", w.inertial("rotated"))
        w.joint("j3", "revolute", "l2", "l3")
    elif case == "kinds":
        w.link("base", w.inertial("rotated"))
        w.link("l1", w.inertial("rotated"))
        w.joint("j1", "continuous", "base", "l1")
        w.link("l2", w.inertial("rotated"))
        w.joint("j2", "prismatic", "l1", "l2")
        w.link("l3", w.inertial("rotated"))
        w.joint("j3", "revolute", "l2", "l3")
        w.link("l4", w.inertial("rotated"))
        w.joint("j4", "revolute", "l2", "l4", '<mimic joint="j3" multiplier="-0.7" offset="0.2"/>')
    else:
        raise ValueError(case)
    return w.text(case)


HAND_MADE = ("rotated", "omitted", "fixed_child", "massless", "fixed_chain", "kinds")
