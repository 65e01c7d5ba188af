"""Shared by the robot tests: generate a robot once, load its NumPy and CasADi modules by path, and
the Pinocchio oracle (with the one conversion from its linear-first convention)."""
from __future__ import annotations

import importlib.util
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from screwgen.codegen.output import build
from screwgen.codegen.output import generate as gen
from screwgen.codegen.robots import robot
from screwgen.codegen.robots import kernels as robot_kernels
from screwgen.codegen.support import samples

ROBOTS = Path(sys.prefix) / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / \
    "site-packages" / "cmeel.prefix" / "share" / "example-robot-data" / "robots"


def robot_file(rel: str) -> Path:
    """A URDF shipped in the example-robot-data wheel (a test dependency)."""
    p = ROBOTS / rel
    assert p.is_file(), f"{p} missing: pip install example-robot-data (the test extra)"
    return p


def load_module(name: str, init: Path):
    """The generated module ``init`` (an ``__init__.py``) imported by path under ``name``."""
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
    target: object = None  # the generate Target


def generate(source: Path, frames: list[str], out: Path, name: str | None = None, **flags) -> Generated:
    """``screwgen robot`` on ``source``: ``flags`` as :func:`robot.load` takes them (cs=, gravity=, ...)."""
    ks, target, rb = robot.load(source, frames, name, **flags)
    gen.generate(ks, out, target)
    build.build(out)
    ids = dict(target.constants)["FRAMES"]
    tag = f"robot_{rb.name}_{abs(hash(str(out)))}"
    return Generated(rb, ids, out, load_module(tag + "_np", out / "numpy" / "__init__.py"),
                     load_module(tag + "_ca", out / "casadi" / "__init__.py"), ks, target)


def header_arrays(header: str, prefix: str) -> dict[str, tuple[float, ...]]:
    """The header's ``static const double PREFIX_X[n] = {...};`` arrays, read back as floats
    (HUGE_VAL as inf), each checked against its float twin ``PREFIX_X_F`` (the same values rounded
    to float)."""
    def values(text):
        text = text.replace("(-HUGE_VALF)", "-inf").replace("HUGE_VALF", "inf")
        text = text.replace("(-HUGE_VAL)", "-inf").replace("HUGE_VAL", "inf")
        return tuple(float(x.strip().rstrip("F")) for x in text.split(","))

    doubles = {k: (int(n), values(v)) for k, n, v in
               re.findall(rf"^static const double {prefix}_(\w+)\[(\d+)\] = \{{(.*?)\}};$", header, re.M | re.S)}
    floats = {k: (int(n), values(v)) for k, n, v in
              re.findall(rf"^static const float {prefix}_(\w+)_F\[(\d+)\] = \{{(.*?)\}};$", header, re.M | re.S)}
    assert set(doubles) == set(floats), (doubles, floats)
    for k, (n, d) in doubles.items():
        assert len(d) == n and floats[k][0] == n, k
        np.testing.assert_array_equal(np.float32(d), np.float32(floats[k][1]), err_msg=k)
    return {k: d for k, (_, d) in doubles.items()}


def assert_constants_agree(g: Generated, expected: dict) -> None:
    """The NumPy module, the CasADi module and the C header publish exactly the constants
    ``expected`` (name -> value, written by the test from the description), with those values:
    every one as a module attribute (a tuple of floats as a read-only NumPy array, a CasADi DM
    column), the integers as ``#define NAME_X``, the tuples of floats as static const arrays in
    double and float."""
    header = (g.out / "c" / f"{g.robot.name}.h").read_text()
    defines = {k: int(v) for k, v in re.findall(rf"^#define {g.robot.name}_(\w+) (-?\d+)$", header, re.M)}
    assert defines == {k: v for k, v in expected.items() if isinstance(v, int)}, defines
    floats = {k: v for k, v in expected.items() if isinstance(v, tuple) and v and isinstance(v[0], float)}
    assert header_arrays(header, g.robot.name) == floats
    import casadi as ca

    for label, mod in (("numpy", g.np), ("casadi", g.ca)):
        published = {k for k in vars(mod) if k.isupper() and not k.startswith("_")}
        assert published == set(expected), (label, published ^ set(expected))
        for k, v in expected.items():
            got = getattr(mod, k)
            if k in floats and label == "numpy":
                assert type(got) is np.ndarray and got.dtype == np.float64 and not got.flags.writeable, k
                np.testing.assert_array_equal(got, v, err_msg=k)
            elif k in floats:
                assert type(got) is ca.DM and got.shape == (len(v), 1), k
                np.testing.assert_array_equal(np.array(got).ravel(), v, err_msg=k)
            else:
                assert type(got) is type(v) and got == v, (label, k, got, v)
    # documented where a reader of the module looks: its docstring names them, and the q order
    for mod in (g.np, g.ca):
        assert "JOINTS (q order): " + ", ".join(expected["JOINTS"]) in mod.__doc__
    assert "Module constants" in g.ca.__doc__ and ", ".join(expected) in g.ca.__doc__
    # not kernels: the CasADi module's kernel list and load() leave them out
    assert not set(expected) & set(g.ca.__all__)
    import pytest

    with pytest.raises(ValueError, match="no kernel named 'JOINTS'"):
        g.ca.load("JOINTS")


GENERATED_FILES = (".c", ".h", ".py")


def banner_command(out: Path) -> str:
    """The command that every generated file's first line says regenerates it (one command, the
    same in every file); the chapter's `make` is not it."""
    commands = set()
    for path in sorted(out.rglob("*")):
        if path.suffix in GENERATED_FILES and "build" not in path.parts:
            first = path.read_text().splitlines()[0]
            assert first.lstrip('/*" ').startswith("Generated by screwgen from "), (path, first)
            assert "make" not in first, (path, first)
            m = re.search(r"regenerate with `(screwgen robot [^`]+ --out DIR)`, DIR the folder", first)
            assert m, (path, first)
            commands.add(m.group(1))
    assert len(commands) == 1, commands
    return commands.pop()


def assert_banner_regenerates(out: Path, source_dir: Path, fresh: Path, monkeypatch) -> str:
    """Run the banner's command in the description's folder into ``fresh``: the same files, byte
    for byte, as in ``out``. Returns the command."""
    from screwgen.codegen import cli

    cmd = banner_command(out)
    args = [str(fresh) if a == "DIR" else a for a in cmd.split()[1:]]
    monkeypatch.chdir(source_dir)
    assert cli.main(args + ["--no-build"]) == 0
    made = {p.relative_to(fresh): p.read_bytes() for p in fresh.rglob("*") if p.is_file()}
    assert any(rel.suffix == ".h" for rel in made) and any(rel.name == "__init__.py" for rel in made)
    assert made == {rel: (out / rel).read_bytes() for rel in made}
    return cmd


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
    """n configurations uniform within each coordinate's range: the sampler's, for the kernels' q type."""
    return samples.joint_vectors(robot_kernels.joint_vector(rb), n, np.random.default_rng(seed))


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
