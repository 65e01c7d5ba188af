"""Robot kernels from real URDFs (example-robot-data: UR5, Panda with its mimic finger, the Talos
humanoid with its mimic grippers) against Pinocchio and finite differences, through every backend:
the compiled loops (C double and float), pure NumPy and CasADi, batched and one configuration."""
from __future__ import annotations

import subprocess

import numpy as np
import pytest

from robot_support import PinocchioOracle, angular_first, backends, generate, random_q, robot_file

from test_c_strict import M4, STRICT, assert_only_libm_and_runtime, run, tool, undefined_symbols

# URDF, frames, tolerance against Pinocchio: UR5's URDF writes π/2 as 1.57079632679 (cos = 4.9e-12),
# which screwgen snaps to exact and Pinocchio does not, so the models differ by about 1e-11 there.
ROBOTS = {
    "ur5": ("ur_description/urdf/ur5_robot.urdf", ["tool0"], 1e-9),
    "panda": ("panda_description/urdf/panda.urdf", ["panda_hand", "panda_rightfinger"], 1e-12),
    "talos": ("talos_data/robots/talos_full_v2.urdf", ["gripper_left_fingertip_3_link"], 1e-9),
}
N = 16


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def case(request, tmp_path_factory):
    rel, frames, tol = ROBOTS[request.param]
    src = robot_file(rel)
    g = generate(src, frames, tmp_path_factory.mktemp(request.param))
    return g, PinocchioOracle(src, g.robot), frames, tol


def test_angular_first_swaps_pinocchio_linear_first_blocks():
    pin = pytest.importorskip("pinocchio")
    m = pin.Motion(np.array([1.0, 2.0, 3.0]), np.array([4.0, 5.0, 6.0]))  # (linear, angular)
    np.testing.assert_array_equal(angular_first(m.vector), [4, 5, 6, 1, 2, 3])
    J = np.arange(12.0).reshape(6, 2)
    np.testing.assert_array_equal(angular_first(J), J[[3, 4, 5, 0, 1, 2]])


def test_pinocchio_oracle_on_a_hand_derived_joint(tmp_path):
    """One revolute joint about z through (1, 0, 0): its space screw axis is (ω, −ω × r) = (0, 0, 1, 0, −1, 0)
    by hand; the oracle (Pinocchio + angular_first) must give exactly that."""
    urdf = tmp_path / "one.urdf"
    urdf.write_text('<robot name="one"><link name="a"/><link name="b"/>'
                    '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
                    '<origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    from screwgen.codegen.robots import urdf as reader

    oracle = PinocchioOracle(urdf, reader.read(urdf))
    _, J_s, J_b = oracle.jacobians(np.zeros(1), "b")
    np.testing.assert_allclose(J_s[:, 0], [0, 0, 1, 0, -1, 0], atol=1e-15)
    np.testing.assert_allclose(J_b[:, 0], [0, 0, 1, 0, 0, 0], atol=1e-15)


def _close(a, b, tol, what):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape, f"{what}: shape {a.shape} != {b.shape}"
    assert np.all(np.isfinite(a)), f"{what}: not finite"
    err = np.max(np.abs(a - b))
    assert err <= tol, f"{what}: max error {err:.3g} > {tol:g}"


def test_jacobians_match_pinocchio_in_every_backend(case):
    g, oracle, frames, tol = case
    Q = random_q(g.robot, N, seed=1)
    for frame in frames:
        want = [oracle.jacobians(q, frame) for q in Q]
        for label, f in backends(g, g.ids[frame] + "_jacobians").items():
            H, J_s, J_b = f(Q)
            for got, k, what in ((H, 0, "H"), (J_s, 1, "J_s"), (J_b, 2, "J_b")):
                _close(np.reshape(got, (N,) + want[0][k].shape), [w[k] for w in want], tol, f"{label} {frame} {what}")
        # one configuration: the fast path, same numbers
        H1, J_s1, J_b1 = getattr(g.np, g.ids[frame] + "_jacobians")(Q[3])
        _close(J_s1, want[3][1], tol, f"single {frame} J_s")
        _close(getattr(g.np, g.ids[frame] + "_pose")(Q[3]), want[3][0], tol, f"single {frame} pose")


def test_fk_gives_every_link_as_pinocchio(case):
    g, oracle, _, tol = case
    Q = random_q(g.robot, 4, seed=2)
    Hs = g.np.fk(Q)
    assert Hs.shape == (4, len(g.np.LINKS), 4, 4) and g.np.NLINKS == len(g.np.LINKS)
    for k in range(4):
        for i, link in enumerate(g.np.LINKS):
            _close(Hs[k, i], oracle.pose(Q[k], link), tol, f"fk {link}")


def test_twists_match_pinocchio_frame_velocity_and_torques_its_power(case):
    g, oracle, frames, tol = case
    pin = oracle.pin
    rng = np.random.default_rng(3)
    Q = random_q(g.robot, 6, seed=3)
    Qd = rng.standard_normal(Q.shape)
    W = rng.standard_normal((6, 6))
    for frame in frames:
        T_s, T_b = getattr(g.np, g.ids[frame] + "_twists")(Q, Qd)
        tau = getattr(g.np, g.ids[frame] + "_torques")(Q, W)
        fid = oracle.frame(frame)
        for k in range(len(Q)):
            qp = oracle.config(Q[k])
            vp = np.zeros(oracle.model.nv)
            vp[[iv for _, _, _, iv in oracle.slots]] = oracle.A @ Qd[k]
            pin.forwardKinematics(oracle.model, oracle.data, qp, vp)
            pin.updateFramePlacements(oracle.model, oracle.data)
            ws = angular_first(pin.getFrameVelocity(oracle.model, oracle.data, fid, pin.ReferenceFrame.WORLD).vector)
            wb = angular_first(pin.getFrameVelocity(oracle.model, oracle.data, fid, pin.ReferenceFrame.LOCAL).vector)
            scale = 1 + np.abs(Qd[k]).sum()
            _close(T_s[k], ws, tol * scale, f"{frame} T_s")
            _close(T_b[k], wb, tol * scale, f"{frame} T_b")
            # τ·q̇ = W_b T_b: the power of the wrench equals that of the joint torques (Prop. 6)
            _close(tau[k] @ Qd[k], W[k] @ wb, tol * scale * (1 + np.abs(W[k]).sum()), f"{frame} power")
            _, _, J_b = oracle.jacobians(Q[k], frame)
            _close(tau[k], J_b.T @ W[k], tol * (1 + np.abs(W[k]).sum()), f"{frame} tau")


def test_jacobian_is_the_derivative_of_the_pose(case):
    """Central differences of the generated pose: (∂H/∂q_k) H⁻¹ = (J_s e_k)~ and H⁻¹ ∂H/∂q_k = (J_b e_k)~."""
    g, _, frames, _ = case
    q = random_q(g.robot, 1, seed=4)[0]
    h = 1e-6
    for frame in frames:
        pose = getattr(g.np, g.ids[frame] + "_pose")
        H, J_s, J_b = getattr(g.np, g.ids[frame] + "_jacobians")(q)
        Hi = np.linalg.inv(H)
        for k in range(g.robot.n):
            e = np.zeros(g.robot.n)
            e[k] = h
            dH = (pose(q + e) - pose(q - e)) / (2 * h)
            for M, J in ((dH @ Hi, J_s), (Hi @ dH, J_b)):
                vee = np.array([M[2, 1], M[0, 2], M[1, 0], M[0, 3], M[1, 3], M[2, 3]])
                _close(vee, J[:, k], 1e-8, f"{frame} d/dq_{k}")


def test_float_kernels_are_within_a_few_float_ulps_of_double(case):
    g, _, frames, _ = case
    Q = random_q(g.robot, N, seed=5)
    eps = np.finfo(np.float32).eps
    # rounding q itself to float moves the result by |J| ulp(q); the rest is the kernel's own rounding
    Q32 = Q.astype(np.float32)
    for frame in frames:
        d = getattr(g.np, g.ids[frame] + "_jacobians")(Q32.astype(np.float64))
        f = getattr(g.np, g.ids[frame] + "_jacobians")(Q32)
        # J_b = Ad_{H⁻¹} J_s subtracts terms of the size of the reach: ulps are of that size
        reach = 1 + np.max(np.linalg.norm(d[0][:, :3, 3], axis=-1))
        for a, b, what in zip(f, d, ("H", "J_s", "J_b")):
            assert a.dtype == np.float32
            err = np.max(np.abs(a - b) / (1 + np.abs(b)))
            assert err <= 8 * eps * reach, f"{frame} {what}: {err / eps:.1f} float eps"


def test_generated_module_publishes_the_orders(case):
    g, oracle, frames, _ = case
    rb = g.robot
    assert g.np.JOINTS == rb.coordinates and g.np.NQ == rb.n
    assert set(g.np.FRAMES) == set(frames)
    names = {oracle.model.names[i] for i in range(1, oracle.model.njoints)}
    assert set(rb.coordinates) | set(rb.mimics) == names  # every movable joint, mimics not in q
    header = (g.out / "c" / f"{rb.name}.h").read_text()
    assert f"#define {rb.name}_NQ {rb.n}\n" in header and f"#define {rb.name}_NLINKS {len(rb.links)}\n" in header
    assert "JOINTS (q order): " + ", ".join(rb.coordinates) in header
    for k in ("JOINTS", "LINKS", "FRAMES", "NQ", "NLINKS"):  # the CasADi module: the same values
        assert getattr(g.ca, k) == getattr(g.np, k), k


@pytest.mark.parametrize("cc", ["gcc", "clang", "arm-none-eabi-gcc"])
def test_robot_c_compiles_strictly(case, cc, tmp_path):
    g = case[0]
    src = g.out / "c" / f"{g.robot.name}.c"
    flags = STRICT + (M4 if cc.startswith("arm") else []) + ["-O1"]  # -O1: the flow analyses, half the time
    obj = tmp_path / "robot.o"
    run([tool(cc), *flags, "-c", src, "-o", obj])
    nm = "arm-none-eabi-nm" if cc.startswith("arm") else "nm"
    assert_only_libm_and_runtime(undefined_symbols(nm, obj), f"{cc} {g.robot.name}")


def test_screwgen_robot_command_line(tmp_path):
    """The command itself: exit 0, the files DESIGN names, and the summary line."""
    import sys
    from pathlib import Path

    exe = Path(sys.executable).with_name("screwgen")
    src = robot_file("ur_description/urdf/ur5_robot.urdf")
    r = subprocess.run([str(exe), "robot", str(src), "--frame", "tool0", "--name", "arm", "--out",
                        str(tmp_path / "arm"), "--no-build"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "robot arm: 6 coordinates" in r.stdout
    for rel in ("c/arm.h", "c/arm.c", "numpy/__init__.py", "casadi/__init__.py"):
        assert (tmp_path / "arm" / rel).is_file(), rel
