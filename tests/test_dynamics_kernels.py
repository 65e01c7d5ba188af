"""Robot dynamics kernels generated from real URDFs (example-robot-data), through every backend (the
compiled loops in double and float, pure NumPy, CasADi), against Pinocchio: ``rnea``, ``crba``
(its upper triangle filled), ``nonLinearEffects``, ``computeCoriolisMatrix``, ``aba`` (with mimic
joints: the reduced M⁻¹(τ − h)), frame accelerations after ``forwardKinematics(q, v, 0)``, the
payload as a body appended to Pinocchio's model; on random in-limit states and several g. And the
properties the kernels promise: M positive definite, Ṁ − 2C skew with Ṁ from the CasADi backend's
own derivative, the kinetic energy's rate along forward dynamics, the wrench at a frame as
``F_torques`` defines it, a zero payload giving the payload-free values exactly.

Every example-robot-data description that loads (fixed base: a legged robot or humanoid relative to
its root link) is checked once more through the derivations the kernels are generated from, on the
model screwgen builds from the URDF (tests/test_dynamics_algorithms.py checks the algorithms on
Pinocchio's own models).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from robot_support import PinocchioOracle, angular_first, backends, load_module, random_q, robot_file

from screwgen.codegen.output import build
from screwgen.codegen.output import generate as gen
from screwgen.codegen.robots import robot
from screwgen.codegen.robots import dynamics
from screwgen.codegen.robots import kernels as robot_kernels
from screwgen.codegen.robots.target import command, target
from screwgen.derivations import crba, rnea

#: URDF, frames, payload link: a 6-joint arm, a 9-joint arm with a mimic finger, a 7-joint arm with
#: dense inertias and a payload, continuous joints
CASES = {
    "ur5": ("ur_description/urdf/ur5_robot.urdf", ["tool0"], None),
    "panda": ("panda_description/urdf/panda.urdf", ["panda_hand", "panda_rightfinger"], "panda_hand"),
    "talos_arm": ("talos_data/robots/talos_left_arm.urdf", ["gripper_left_fingertip_3_link"], "arm_left_7_link"),
    "kinova": ("kinova_description/robots/kinova.urdf", ["j2s6s200_end_effector"], None),
}
GRAVITIES = (np.array([0.0, 0.0, -9.81]), np.array([9.81, 0.0, 0.0]), np.array([-2.5, 6.1, -7.3]))
RTOL = 1e-12
#: float kernels against the double ones, in float ulps of each output's largest magnitude
FLOAT_ULPS = 64
#: M4 against the host's float kernel, in the same unit (the same float operations on both, sine and
#: cosine screwgen's own: measured bitwise equal; a libm's sinf would differ by an ulp or so)
M4_ULPS = 8
N = 6


class Generated:
    def __init__(self, src: Path, frames, payload, out: Path):
        self.src = src
        self.robot = robot.read(src)
        ks, self.ids = robot_kernels.kernels(self.robot, frames)
        dks = dynamics.kernels(self.robot, self.ids, robot_kernels.joint_vector(self.robot), payload=payload)
        t = target(self.robot, self.ids, command(src, self.robot, self.ids))
        gen.generate(ks + dks, out, t)
        build.build(out)
        self.out = out
        tag = f"dyn_{self.robot.name}_{abs(hash(str(out)))}"
        self.np = load_module(tag + "_np", out / "numpy" / "__init__.py")
        self.ca = load_module(tag + "_ca", out / "casadi" / "__init__.py")
        self.payload = payload


def snapped_copy(urdf: Path, folder: Path) -> Path:
    """The URDF with every rpy angle within 1e-9 of a quarter turn k·π/2 (|k| ≤ 8) written as that
    angle to 17 digits: screwgen takes such angles as exact (UR5's 1.57079632679, cos = 4.9e-12),
    Pinocchio as written, a 1e-12 difference of the models that the kinematics tests bound; given
    this copy, Pinocchio's own reader and lumping build the model screwgen builds."""
    import math
    import re

    def snap(m):
        try:
            [float(x) for x in m.group(2).split()]
        except ValueError:  # not numbers (an unexpanded xacro expression in a comment): as written
            return m.group(0)
        out = []
        for x in m.group(2).split():
            k = round(float(x) / (math.pi / 2))
            out.append(repr(k * math.pi / 2) if abs(k) <= 8 and abs(float(x) - k * math.pi / 2) <= 1e-9 else x)
        return f'{m.group(1)}"{" ".join(out)}"'

    text = re.sub(r'(\brpy\s*=\s*)"([^"]*)"', snap, urdf.read_text())
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / urdf.name
    path.write_text(text)
    return path


class DynamicsOracle(PinocchioOracle):
    """Pinocchio's dynamics in screwgen's coordinates: rates by A (q̇_all = A q̇), torques and
    matrices reduced by Aᵀ (virtual work), on the model Pinocchio reads from the URDF's
    :func:`snapped_copy`."""

    def __init__(self, urdf: Path, rb, payload=None, load=None):
        import tempfile

        with tempfile.TemporaryDirectory(prefix="screwgen-oracle-") as tmp:
            super().__init__(snapped_copy(urdf, Path(tmp)), rb)
        pin = self.pin
        if payload is not None:  # the payload as a body appended to the joint that carries its link
            m_p, c_p, I_p, link = load
            f = self.model.frames[self.frame(link)]
            Y = pin.Inertia(m_p, np.asarray(c_p, float), np.asarray(I_p, float))
            self.model.appendBodyToJoint(f.parentJoint, Y, f.placement)
            self.data = self.model.createData()
        self.Av = np.zeros((self.model.nv, rb.n))
        for (_, _, _, iv), row in zip(self.slots, self.A):
            self.Av[iv] = row

    def _g(self, g):
        self.model.gravity.linear = np.asarray(g, float)

    def rnea(self, q, v, a, g):
        self._g(g)
        return self.Av.T @ self.pin.rnea(self.model, self.data, self.config(q), self.Av @ v, self.Av @ a)

    def bias(self, q, v, g):
        self._g(g)
        return self.Av.T @ self.pin.nonLinearEffects(self.model, self.data, self.config(q), self.Av @ v)

    def mass(self, q):
        M = self.pin.crba(self.model, self.data, self.config(q))
        return self.Av.T @ (np.triu(M) + np.triu(M, 1).T) @ self.Av

    def coriolis(self, q, v):
        return self.Av.T @ self.pin.computeCoriolisMatrix(self.model, self.data, self.config(q), self.Av @ v) @ self.Av

    def forward(self, q, v, tau, g):
        if self.Av.shape[0] == self.Av.shape[1] and np.array_equal(self.Av, np.eye(self.rb.n)):
            self._g(g)
            return self.pin.aba(self.model, self.data, self.config(q), v, tau)
        return np.linalg.solve(self.mass(q), tau - self.bias(q, v, g))

    def bias_acceleration(self, q, v, name):
        pin = self.pin
        fid = self.frame(name)
        pin.forwardKinematics(self.model, self.data, self.config(q), self.Av @ v, np.zeros(self.model.nv))
        pin.updateFramePlacements(self.model, self.data)
        As = angular_first(pin.getFrameAcceleration(self.model, self.data, fid, pin.WORLD).vector)
        Ab = angular_first(pin.getFrameAcceleration(self.model, self.data, fid, pin.LOCAL).vector)
        a = pin.getFrameClassicalAcceleration(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED).linear
        return As, Ab, a


def _close(got, ref, what, rtol=RTOL):
    got, ref = np.asarray(got, float), np.asarray(ref, float)
    assert got.size == ref.size, (what, got.shape, ref.shape)
    got = got.reshape(ref.shape)  # CasADi's vectors are columns
    scale = max(1.0, float(np.max(np.abs(ref))))
    err = float(np.max(np.abs(got - ref))) / scale
    assert np.all(np.isfinite(got)) and err <= rtol, f"{what}: relative error {err:.2e} > {rtol:g}"


_GENERATED: dict = {}


def _generated(label: str, tmp_path_factory):
    if label not in _GENERATED:
        rel, frames, payload = CASES[label]
        src = robot_file(rel)
        g = Generated(src, frames, payload, tmp_path_factory.mktemp(label))
        _GENERATED[label] = (g, DynamicsOracle(src, g.robot), frames)
    return _GENERATED[label]


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request, tmp_path_factory):
    return _generated(request.param, tmp_path_factory)


@pytest.fixture(scope="module", params=sorted(k for k, v in CASES.items() if v[2] is not None))
def payload_case(request, tmp_path_factory):
    return _generated(request.param, tmp_path_factory)


def _states(g: Generated, seed: int):
    rng = np.random.default_rng(seed)
    n = g.robot.n
    Q = random_q(g.robot, N, seed=seed)
    return Q, rng.uniform(-2, 2, (N, n)), rng.uniform(-3, 3, (N, n)), rng.uniform(-5, 5, (N, n))


@pytest.mark.parametrize("gi", range(len(GRAVITIES)))
def test_joint_space_kernels_match_pinocchio(case, gi):
    g, oracle, _ = case
    Q, V, A, T = _states(g, gi)
    G = np.tile(GRAVITIES[gi], (N, 1))
    for label, ways in (("inverse_dynamics", backends(g, "inverse_dynamics")), ("bias_torque", backends(g, "bias_torque")),
                        ("mass_matrix", backends(g, "mass_matrix")), ("coriolis_matrix", backends(g, "coriolis_matrix")),
                        ("forward_dynamics", backends(g, "forward_dynamics"))):
        for way, f in ways.items():
            got = {"inverse_dynamics": lambda: f(Q, V, A, G), "bias_torque": lambda: f(Q, V, G),
                   "mass_matrix": lambda: f(Q), "coriolis_matrix": lambda: f(Q, V),
                   "forward_dynamics": lambda: f(Q, V, T, G)}[label]()
            for i in range(N):
                ref = {"inverse_dynamics": lambda: oracle.rnea(Q[i], V[i], A[i], G[i]),
                       "bias_torque": lambda: oracle.bias(Q[i], V[i], G[i]),
                       "mass_matrix": lambda: oracle.mass(Q[i]), "coriolis_matrix": lambda: oracle.coriolis(Q[i], V[i]),
                       "forward_dynamics": lambda: oracle.forward(Q[i], V[i], T[i], G[i])}[label]()
                _close(got[i], ref, f"{g.robot.name} {label} ({way}, state {i}, g {gi})")


def test_frame_kernels_match_pinocchio(case):
    g, oracle, frames = case
    Q, V, A, T = _states(g, 7)
    Gv = np.tile(GRAVITIES[2], (N, 1))
    W = np.random.default_rng(8).uniform(-3, 3, (N, 6))
    for fname in frames:
        ident = g.ids[fname]
        for way, f in backends(g, f"{ident}_bias_acceleration").items():
            As, Ab, a = f(Q, V)
            for i in range(N):
                rs, rb_, ra = oracle.bias_acceleration(Q[i], V[i], fname)
                _close(As[i], rs, f"{fname} A_s ({way})")
                _close(Ab[i], rb_, f"{fname} A_b ({way})")
                _close(a[i], ra, f"{fname} classical acceleration ({way})")
        # the wrench the robot exerts at F: the inverse dynamics plus J_bᵀ W_b, as F_torques
        got = getattr(g.np, f"{ident}_inverse_dynamics")(Q, V, A, Gv, W)
        ref = g.np.inverse_dynamics(Q, V, A, Gv) + getattr(g.np, f"{ident}_torques")(Q, W)
        _close(got, ref, f"{fname} inverse dynamics with a wrench")


def test_float_kernels_within_ulps_of_double(case):
    g, _, frames = case
    Q, V, A, T = _states(g, 11)
    G = np.tile(GRAVITIES[0], (N, 1))
    eps = float(np.finfo(np.float32).eps)
    names = ["inverse_dynamics", "mass_matrix", "bias_torque", "coriolis_matrix", "forward_dynamics",
             f"{g.ids[frames[0]]}_bias_acceleration"]
    args = {"inverse_dynamics": (Q, V, A, G), "mass_matrix": (Q,), "bias_torque": (Q, V, G),
            "coriolis_matrix": (Q, V), "forward_dynamics": (Q, V, T, G), names[-1]: (Q, V)}
    for name in names:
        f = getattr(g.np, name)
        d = f(*args[name])
        s = f(*[np.asarray(x, np.float32) for x in args[name]])
        for dd, ss in zip(d if isinstance(d, tuple) else (d,), s if isinstance(s, tuple) else (s,)):
            assert ss.dtype == np.float32, name
            for i in range(N):
                scale = max(float(np.max(np.abs(dd[i]))), 1e-30)
                ulps = float(np.max(np.abs(ss[i].astype(float) - dd[i]))) / (eps * scale)
                assert ulps <= FLOAT_ULPS, f"{name} state {i}: float {ulps:.1f} ulps from double"


def test_mass_matrix_is_positive_definite_and_symmetric(case):
    g, _, _ = case
    Q = random_q(g.robot, 32, seed=13)
    for M in g.np.mass_matrix(Q):
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0


def test_mdot_minus_2c_is_skew_with_casadis_own_derivative(case):
    """Ṁ = Σ_k ∂M/∂q_k q̇_k by CasADi's derivative of the generated mass_matrix Function."""
    import casadi as ca

    g, _, _ = case
    n = g.robot.n
    q, v = ca.SX.sym("q", n), ca.SX.sym("v", n)
    M = g.ca.mass_matrix(q)
    Mdot = ca.reshape(ca.jtimes(ca.vec(M), q, v), n, n)
    f = ca.Function("mdot", [q, v], [Mdot])
    Q, V, _, _ = _states(g, 17)
    for i in range(N):
        K = np.array(f(Q[i], V[i])) - 2 * g.np.coriolis_matrix(Q[i], V[i])
        scale = max(1.0, float(np.max(np.abs(K))))
        assert float(np.max(np.abs(K + K.T))) <= 1e-12 * scale


def test_kinetic_energy_rate_along_forward_dynamics(case):
    """d(½ q̇ᵀ M q̇)/dt = q̇ᵀ (τ − τ_g) with q̈ = forward_dynamics(q, q̇, τ, g): the joint torques' power
    less gravity's goes into kinetic energy (Ṁ from CasADi's derivative)."""
    import casadi as ca

    g, _, _ = case
    n = g.robot.n
    q, v = ca.SX.sym("q", n), ca.SX.sym("v", n)
    M = g.ca.mass_matrix(q)
    Mdot = ca.Function("mdot", [q, v], [ca.reshape(ca.jtimes(ca.vec(M), q, v), n, n)])
    Q, V, _, T = _states(g, 19)
    grav = GRAVITIES[2]
    for i in range(N):
        qdd = g.np.forward_dynamics(Q[i], V[i], T[i], grav)
        Mi = g.np.mass_matrix(Q[i])
        rate = V[i] @ Mi @ qdd + 0.5 * V[i] @ np.array(Mdot(Q[i], V[i])) @ V[i]
        tau_g = g.np.bias_torque(Q[i], np.zeros(n), grav)
        power = V[i] @ (T[i] - tau_g)
        assert abs(rate - power) <= 1e-11 * max(1.0, abs(power)), (rate, power)


def test_payload_kernels_match_pinocchio_with_the_body_appended(payload_case):
    g, _, _ = payload_case
    rng = np.random.default_rng(23)
    m_p, c_p = 0.8, rng.uniform(-0.05, 0.05, 3)
    L = rng.uniform(-1, 1, (3, 3))
    I_p = 1e-3 * (L @ L.T + np.eye(3))
    oracle = DynamicsOracle(g.src, g.robot, payload=True, load=(m_p, c_p, I_p, g.payload))
    Q, V, A, T = _states(g, 29)
    G = np.tile(GRAVITIES[1], (N, 1))
    mp, cp, Ip = np.full(N, m_p), np.tile(c_p, (N, 1)), np.tile(I_p, (N, 1, 1))
    got = {"inverse_dynamics": g.np.inverse_dynamics_payload(Q, V, A, G, mp, cp, Ip),
           "mass_matrix": g.np.mass_matrix_payload(Q, mp, cp, Ip),
           "bias_torque": g.np.bias_torque_payload(Q, V, G, mp, cp, Ip),
           "coriolis_matrix": g.np.coriolis_matrix_payload(Q, V, mp, cp, Ip),
           "forward_dynamics": g.np.forward_dynamics_payload(Q, V, T, G, mp, cp, Ip)}
    for i in range(N):
        _close(got["inverse_dynamics"][i], oracle.rnea(Q[i], V[i], A[i], G[i]), "payload rnea")
        _close(got["mass_matrix"][i], oracle.mass(Q[i]), "payload crba")
        _close(got["bias_torque"][i], oracle.bias(Q[i], V[i], G[i]), "payload nonLinearEffects")
        _close(got["coriolis_matrix"][i], oracle.coriolis(Q[i], V[i]), "payload Coriolis")
        _close(got["forward_dynamics"][i], oracle.forward(Q[i], V[i], T[i], G[i]), "payload forward dynamics")
    # no payload: the payload-free kernels, to rounding (the two are differently associated sums)
    z, z3, z33 = np.zeros(N), np.zeros((N, 3)), np.zeros((N, 3, 3))
    _close(g.np.inverse_dynamics_payload(Q, V, A, G, z, cp, z33), g.np.inverse_dynamics(Q, V, A, G), "zero payload", 1e-14)
    _close(g.np.mass_matrix_payload(Q, z, z3, z33), g.np.mass_matrix(Q), "zero payload M", 1e-14)


# -- the float kernels on a Cortex-M4 ---------------------------------------------------------------

def _m4_case(tmp_path_factory):
    return _generated("talos_arm", tmp_path_factory)[0]


def _dynamics_kernels(g):
    names = {"inverse_dynamics", "mass_matrix", "bias_torque", "coriolis_matrix", "forward_dynamics",
             f"{g.ids['gripper_left_fingertip_3_link']}_bias_acceleration"}
    return [k for k in dynamics.kernels(g.robot, g.ids, robot_kernels.joint_vector(g.robot)) if k.name in names]


def test_float_dynamics_call_no_double_function(tmp_path_factory, tmp_path):
    """The float kernels of the arm, compiled for the Cortex-M4F: no soft-double helper, no double libm."""
    import re

    from test_c_strict import M4, MATH_FUNCTIONS, STRICT, run, tool

    g = _m4_case(tmp_path_factory)
    obj = tmp_path / "arm.o"
    run([tool("arm-none-eabi-gcc"), *STRICT, *M4, "-O2", "-c", g.out / "c" / f"{g.robot.name}.c", "-o", obj])
    dis = run([tool("arm-none-eabi-objdump"), "-dr", obj]).stdout
    checked = set()
    for block in re.split(r"\n(?=[0-9a-f]+ <)", dis):
        m = re.match(rf"[0-9a-f]+ <({g.robot.name}_\w+_f)>:", block)
        if not m:
            continue
        checked.add(m.group(1))
        calls = set(re.findall(r"R_ARM_THM_(?:CALL|JUMP\d+)\s+([\w.]+)", block))
        double = sorted(c for c in calls if c.startswith("__aeabi_d") or (c in MATH_FUNCTIONS and not c.endswith("f")))
        assert not double, f"{m.group(1)} calls double-precision {double}"
    assert {f"{g.robot.name}_{k.name}_f" for k in _dynamics_kernels(g)} <= checked


def test_float_dynamics_run_on_the_cortex_m4(tmp_path_factory):
    """The arm's float dynamics kernels on the emulated M4 give the host's float results to a few
    ulps, and the double kernel's to the float kernels' own accuracy."""
    import sys

    root = Path(__file__).resolve().parents[1]
    if str(root) not in sys.path:
        sys.path.insert(0, str(root))
    from bench import cortex_m4

    missing = cortex_m4.missing_tools()
    if missing:
        pytest.fail("missing " + ", ".join(missing))
    g = _m4_case(tmp_path_factory)
    ks = _dynamics_kernels(g)
    r = cortex_m4.build_and_run(g.out, g.robot.name, ks, g.robot.name, sets=16)
    for k in ks:
        for a, got, host, dbl in zip(k.outputs, r.m4[k.name], r.host[k.name], r.host_double[k.name]):
            assert np.isfinite(got).all(), k.name
            u = cortex_m4.scaled_ulps(got, host, host)
            assert u.max() <= M4_ULPS, f"{k.name}.{a.name}: M4 and host float differ by {u.max():.3g} ulps"
            assert cortex_m4.scaled_ulps(got, dbl, dbl).max() <= FLOAT_ULPS, f"{k.name}.{a.name} vs double"


def _depends(low) -> list[list[set]]:
    """Per output, per entry: the input symbols it reads, through the temporaries."""
    reads: dict = {}
    for s, e in low.temps:
        acc = set()
        for x in e.free_symbols:
            acc |= reads.get(x, {x})
        reads[s] = acc
    out = []
    for _, es in low.outputs:
        rows = []
        for e in es:
            acc = set()
            for x in e.free_symbols:
                acc |= reads.get(x, {x})
            rows.append(acc)
        out.append(rows)
    return out


def test_nan_in_any_input_entry_reaches_every_output_that_reads_it(tmp_path_factory):
    """NaN in gives NaN out (NumPy's convention), in the compiled loops and in pure NumPy: for each
    input entry, every output entry whose expression reads it is NaN, and the others are finite."""
    from screwgen.codegen.lowering import lower

    g = _generated("ur5", tmp_path_factory)[0]
    ks = {k.name: k for k in dynamics.kernels(g.robot, g.ids, robot_kernels.joint_vector(g.robot))}
    Q, V, A, T = _states(g, 31)
    values = {"q": Q[0], "q_dot": V[0], "q_ddot": A[0], "tau": T[0], "g": GRAVITIES[2], "W_b": np.arange(6.0) - 2.5}
    for name in ("inverse_dynamics", "mass_matrix", "coriolis_matrix", "forward_dynamics", "tool0_bias_acceleration"):
        low = lower(ks[name])
        deps = _depends(low)
        for way, f in list(backends(g, name).items())[:2]:  # loops, pure NumPy
            for (a, m) in low.inputs:
                for idx, sym in enumerate(m):
                    if not isinstance(sym, sp.Symbol):
                        continue
                    args = [np.array(values[b.name], float)[None].copy() for b, _ in low.inputs]
                    args[[b.name for b, _ in low.inputs].index(a.name)].reshape(-1)[idx] = np.nan
                    res = f(*args)
                    res = res if isinstance(res, tuple) else (res,)
                    for r, rows in zip(res, deps):
                        flat = np.asarray(r).reshape(-1)
                        for e, d in zip(flat, rows):
                            assert np.isnan(e) == (sym in d), f"{name} ({way}): NaN in {a.name}[{idx}]"
