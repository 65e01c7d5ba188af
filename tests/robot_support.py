"""Shared by the robot tests: generate a robot once, load its NumPy and CasADi modules by path, and
the Pinocchio oracle (with the one conversion from its linear-first convention)."""
from __future__ import annotations

import importlib.util
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from screwgen.codegen import build, robot
from screwgen.codegen import generate as gen

ROBOTS = Path(sys.prefix) / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / \
    "site-packages" / "cmeel.prefix" / "share" / "example-robot-data" / "robots"


def robot_file(rel: str) -> Path:
    """A URDF shipped in the example-robot-data wheel (a test dependency)."""
    p = ROBOTS / rel
    assert p.is_file(), f"{p} missing: pip install example-robot-data (the test extra)"
    return p


def _load(name: str, init: Path):
    spec = importlib.util.spec_from_file_location(name, init, submodule_search_locations=[str(init.parent)])
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


@dataclass
class Generated:
    robot: robot.Robot
    ids: dict
    out: Path
    np: object  # the generated NumPy module
    ca: object  # the generated CasADi module
    kernels: list


def generate(source: Path, frames: list[str], out: Path, name: str | None = None) -> Generated:
    ks, target, rb = robot.load(source, frames, name)
    gen.generate(ks, out, target)
    build.build_loops(out)
    ids = dict(target.constants)["FRAMES"]
    tag = f"robot_{rb.name}_{abs(hash(str(out)))}"
    return Generated(rb, ids, out, _load(tag + "_np", out / "numpy" / "__init__.py"),
                     _load(tag + "_ca", out / "casadi" / "__init__.py"), ks)


def backends(g: Generated, name: str) -> dict:
    """Kernel ``name`` on a batch through the compiled loops, pure NumPy, and CasADi (row by row):
    label -> callable returning an array or a tuple of arrays, as the NumPy module does."""
    f = getattr(g.np, name)

    def pure(*a):
        with g.np.use_compiled_loops(False):
            return f(*a)

    fc = getattr(g.ca, name)

    def casadi(*args):
        rows = [fc(*row) for row in zip(*args)]
        rows = [r if isinstance(r, tuple) else (r,) for r in rows]
        out = tuple(np.stack([np.array(r[i]) for r in rows]) for i in range(len(rows[0])))
        return out if len(out) > 1 else out[0]

    return {"loops": f, "pure": pure, "casadi": casadi}


def random_q(rb: robot.Robot, n: int, seed: int = 0) -> np.ndarray:
    """n configurations uniform within each coordinate's limits."""
    rng = np.random.default_rng(seed)
    lo = np.array([a for a, _ in rb.limits])
    hi = np.array([b for _, b in rb.limits])
    return lo + (hi - lo) * rng.random((n, rb.n))


# ----------------------------------------------------------------------------------------------
# Pinocchio
# ----------------------------------------------------------------------------------------------

def angular_first(J: np.ndarray) -> np.ndarray:
    """Pinocchio's motion vectors and Jacobian rows are (v, ω); screwgen's (ω, v)."""
    J = np.asarray(J)
    return np.concatenate([J[3:6], J[0:3]], axis=0)


def urdf_mimics(urdf: Path) -> dict[str, tuple[str, float, float]]:
    """joint -> (mimicked joint, multiplier, offset), read with the standard library: the oracle's
    own reading of <mimic>, independent of screwgen's reader (fixed joints' mimics do not apply)."""
    import xml.etree.ElementTree as ET

    out = {}
    for j in ET.parse(urdf).getroot().iter("joint"):
        m = j.find("mimic")
        if m is not None and j.get("type") != "fixed":
            out[j.get("name")] = (m.get("joint"), float(m.get("multiplier", 1)), float(m.get("offset", 0)))
    return out


class PinocchioOracle:
    """Poses and Jacobians from Pinocchio for q (screwgen's coordinates, in the order JOINTS), with
    the mimic joints expanded by the oracle itself from the URDF's <mimic> tags."""

    def __init__(self, urdf: Path, rb: robot.Robot):
        import pinocchio as pin

        self.pin = pin
        self.model = pin.buildModelFromUrdf(str(urdf))
        self.data = self.model.createData()
        self.rb = rb
        self.mimics = urdf_mimics(urdf)
        names = [self.model.names[i] for i in range(1, self.model.njoints)]
        self.slots = []  # each Pinocchio joint: (name, idx_q, nq, idx_v)
        for i, nm in enumerate(names, start=1):
            j = self.model.joints[i]
            self.slots.append((nm, j.idx_q, j.nq, j.idx_v))
        assert self.model.nv == len(names)
        # θ = A q + b over Pinocchio's joints, from the oracle's own expansion (it is affine)
        b = self.angles(np.zeros(rb.n))
        self.A = np.stack([self.angles(e) - b for e in np.eye(rb.n)], axis=1)
        self.b = b

    def angles(self, q: np.ndarray) -> np.ndarray:
        """Every Pinocchio joint's angle: its coordinate, or multiplier × (its target's angle) + offset."""
        coords = dict(zip(self.rb.coordinates, q))

        def angle(nm, depth=0):
            assert depth < 50, "mimic cycle"
            if nm in self.mimics:
                target, m, o = self.mimics[nm]
                return m * angle(target, depth + 1) + o
            return coords[nm]

        return np.array([angle(nm) for nm, _, _, _ in self.slots])

    def config(self, q: np.ndarray) -> np.ndarray:
        qp = np.zeros(self.model.nq)
        for (_, iq, nq, _), t in zip(self.slots, self.angles(q)):
            if nq == 2:  # continuous: (cos θ, sin θ)
                qp[iq:iq + 2] = np.cos(t), np.sin(t)
            else:
                qp[iq] = t
        return qp

    def frame(self, name: str) -> int:
        fid = self.model.getFrameId(name, self.pin.FrameType.BODY)
        assert fid < self.model.nframes, f"Pinocchio has no body frame {name}"
        return fid

    def _per_coordinate(self, J_pin: np.ndarray) -> np.ndarray:
        """Pinocchio's columns are per movable joint (v index); ours per independent coordinate."""
        J_pin = np.reshape(J_pin, (6, -1))  # a one-column Jacobian comes back as a vector
        cols = np.stack([J_pin[:, iv] for _, _, _, iv in self.slots], axis=1)
        return cols @ self.A

    def pose(self, q: np.ndarray, name: str) -> np.ndarray:
        pin = self.pin
        pin.framesForwardKinematics(self.model, self.data, self.config(q))
        return self.data.oMf[self.frame(name)].homogeneous.copy()

    def jacobians(self, q: np.ndarray, name: str):
        pin = self.pin
        qp = self.config(q)
        fid = self.frame(name)
        pin.computeJointJacobians(self.model, self.data, qp)
        pin.updateFramePlacements(self.model, self.data)
        J_b = pin.getFrameJacobian(self.model, self.data, fid, pin.ReferenceFrame.LOCAL)
        J_s = pin.getFrameJacobian(self.model, self.data, fid, pin.ReferenceFrame.WORLD)
        H = self.data.oMf[fid].homogeneous.copy()
        return H, self._per_coordinate(angular_first(J_s)), self._per_coordinate(angular_first(J_b))
