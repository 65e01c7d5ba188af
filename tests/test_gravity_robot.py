"""`screwgen robot --gravity --payload LINK`: the generated gravity kernels in every backend (the C
batch loops in double and float, pure NumPy, CasADi) against Pinocchio to 1e-12 on arms of
example-robot-data and on a hand-made tree, batched; float within a few float ulps of double; NaN in,
NaN out; the published MASS and INERTIALS; the payload's m_p = 0; the C compiles strictly, and its
float kernels use no double arithmetic on a Cortex-M4."""
from __future__ import annotations

import re

import numpy as np
import pytest

import gravity_support as gs
from robot_support import backends, random_q, robot_file

TOL = 1e-12
#: (case, URDF, payload frame): arms of example-robot-data and one hand-made tree
CASES = {
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    "panda": ("panda_description/urdf/panda.urdf", "panda_hand"),
    "talos_left_arm": ("talos_data/robots/talos_left_arm.urdf", "arm_left_7_link"),
    "kinds": (None, "l4"),
}
GRAVITY = np.array([[0.0, 0.0, -9.81], [9.81, 0.0, 0.0], [0.0, 0.0, 9.81], [1.3, -2.1, 4.4]])


@pytest.fixture(scope="module", params=list(CASES))
def case(request, tmp_path_factory):
    rel, payload = CASES[request.param]
    d = tmp_path_factory.mktemp(request.param)
    if rel is None:
        path = d / f"{request.param}.urdf"
        path.write_text(gs.hand_made(request.param))
        snapped = path
    else:
        path = robot_file(rel)
        snapped = gs.snapped_urdf(path, d)
    g = gs.generate(path, [payload], d / "out", payload=payload)
    return g, gs.PinocchioGravity(snapped, g.robot, payload=payload), payload


def _inputs(g, k=6, seed=0):
    rng = np.random.default_rng(seed)
    Q = random_q(g.robot, k, seed)
    G = GRAVITY[rng.integers(len(GRAVITY), size=k)]
    m = rng.uniform(0.1, 3.0, k)
    c = rng.normal(size=(k, 3)) * 0.1
    return Q, G, m, c


def _call(g, name, way, *args):
    """Kernel ``name`` on a batch by one backend, each output shaped as the NumPy module's (CasADi's
    come back as columns)."""
    out = backends(g, name)[way](*args)
    outs = out if isinstance(out, tuple) else (out,)
    k = next(k for k in g.kernels if k.name == name)
    shaped = tuple(np.reshape(o, (len(args[0]),) + a.shape.numpy_shape) for o, a in zip(outs, k.outputs))
    return shaped if len(shaped) > 1 else shaped[0]


@pytest.mark.parametrize("way", ["loops", "pure", "casadi"])
def test_gravity_kernels_match_pinocchio_in_every_backend(case, way):
    g, ref, _ = case
    Q, G, m, c = _inputs(g)
    raw = backends(g, "gravity_torque")[way](Q, G)
    if way != "casadi":
        assert raw.shape == (len(Q), g.robot.n)
    tau = _call(g, "gravity_torque", way, Q, G)
    U = _call(g, "potential_energy", way, Q, G)
    tau_p = _call(g, "gravity_torque_payload", way, Q, G, m, c)
    U_p = _call(g, "potential_energy_payload", way, Q, G, m, c)
    com, J = _call(g, "com", way, Q)
    scale = g.np.MASS * 9.81
    for i, (q, gv) in enumerate(zip(Q, G)):
        assert gs.relative_error(tau[i], ref.tau(q, gv)) < TOL, (way, i)
        assert gs.relative_error(tau_p[i], ref.tau(q, gv, m[i], c[i])) < TOL, (way, i)
        assert abs(U[i] - ref.U(q, gv)) < TOL * scale and abs(U_p[i] - ref.U(q, gv, m[i], c[i])) < TOL * (scale + 30)
        c_ref, J_ref = ref.com(q)
        assert gs.relative_error(com[i], c_ref) < TOL and gs.relative_error(J[i], J_ref) < TOL


def test_published_mass_and_inertials_are_pinocchios(case):
    """MASS is the moving links' (Pinocchio's joints 1..n); INERTIALS, per moving link after lumping,
    are the bodies Pinocchio gives their joints: the same in the NumPy module, the CasADi module and
    the C header."""
    g, ref, _ = case
    assert g.np.MASS == pytest.approx(ref.mass(), rel=1e-14) and g.ca.MASS == g.np.MASS
    assert g.ca.INERTIALS == g.np.INERTIALS
    model = ref.model
    byname = {model.names[i]: model.inertias[i] for i in range(1, model.njoints)}
    joints = [j for j in g.robot.joints[1:] if j.coordinate is not None]
    assert [link for link, *_ in g.np.INERTIALS] == [g.robot.links[j.child] for j in joints]
    for j, (link, mass, com, I) in zip(joints, g.np.INERTIALS):
        r = byname[j.name]
        assert mass == pytest.approx(r.mass, rel=1e-14, abs=1e-300)
        np.testing.assert_allclose(mass * np.array(com), r.mass * r.lever, atol=1e-14)
        np.testing.assert_allclose(np.array(I), r.inertia, atol=1e-14)
    header = (g.out / "c" / f"{g.robot.name}.h").read_text()
    m = re.search(rf"static const double {g.robot.name}_MASS = ([^;]+);", header)
    assert m and float(m.group(1)) == g.np.MASS
    assert re.search(rf"static const float {g.robot.name}_MASS_F = [0-9.e+-]+F;", header)
    for link, *_ in g.np.INERTIALS:
        assert f" *   {link}: " in header


def test_float_kernels_are_within_a_few_float_ulps_of_double(case):
    """The float C kernels (the loops on float32 input) against the double kernels on the same
    float inputs: rounding q itself moves τ by |∂τ/∂q| ulp(q), the rest is the kernel's own rounding."""
    g, _, _ = case
    Q, G, m, c = _inputs(g, 16, seed=3)
    Q32, G32 = Q.astype(np.float32), G.astype(np.float32)
    eps = np.finfo(np.float32).eps
    for name, args in (("gravity_torque", (Q32, G32)),
                       ("gravity_torque_payload", (Q32, G32, m.astype(np.float32), c.astype(np.float32)))):
        f = getattr(g.np, name)
        single, double = f(*args), f(*(a.astype(np.float64) for a in args))
        assert single.dtype == np.float32
        scale = g.np.MASS * 9.81 * 2.0  # the largest torque's scale: M |g| × reach (< 2 m)
        err = np.max(np.abs(single - double)) / scale
        assert err <= 16 * eps, f"{name}: {err / eps:.1f} float eps"


def test_payload_zero_is_the_payload_free_kernel(case):
    """m_p = 0 (any c_p): the payload kernels give the payload-free torques and energy, to the last
    bit or within rounding of the same sums taken in another order."""
    g, _, _ = case
    Q, G, _, c = _inputs(g, 8, seed=5)
    zero = np.zeros(len(Q))
    for way in ("loops", "casadi"):
        a = _call(g, "gravity_torque_payload", way, Q, G, zero, c)
        b = _call(g, "gravity_torque", way, Q, G)
        assert np.max(np.abs(a - b)) <= 4 * np.finfo(float).eps * g.np.MASS * 9.81
        Ua = _call(g, "potential_energy_payload", way, Q, G, zero, c)
        Ub = _call(g, "potential_energy", way, Q, G)
        assert np.max(np.abs(Ua - Ub)) <= 4 * np.finfo(float).eps * g.np.MASS * 9.81


@pytest.mark.parametrize("way", ["loops", "pure", "casadi"])
def test_nan_in_reaches_every_torque_that_depends_on_it(case, way):
    """A NaN in any entry of q, g, m_p or c_p is NaN in every torque that moves when that entry moves
    (found by moving it, as tests/test_nan.py does); g, m_p and c_p move some torque. (Panda's finger
    coordinate moves none: its two fingers' weights move opposite ways, their sum stays put.)"""
    g, _, _ = case
    Q, G, m, c = _inputs(g, 1, seed=7)
    args = [Q, G, m, c]
    base = _call(g, "gravity_torque_payload", way, *args)
    assert np.isfinite(base).all()
    for k, arr in enumerate(args):
        for idx in np.ndindex(arr.shape[1:]):
            moved = [x.copy() for x in args]
            moved[k][(0,) + idx] += 1e-3
            depends = _call(g, "gravity_torque_payload", way, *moved) != base
            if k > 0:
                assert depends.any(), (k, idx)
            bad = [x.copy() for x in args]
            bad[k][(0,) + idx] = np.nan
            out = _call(g, "gravity_torque_payload", way, *bad)
            assert np.isnan(out[depends]).all(), (way, k, idx)


def test_generated_c_compiles_strictly(case, tmp_path):
    """-std=c99 -Wall -Wextra -pedantic -Werror -Wconversion -Wdouble-promotion, gcc and clang."""
    import shutil
    import subprocess

    g, _, _ = case
    src = g.out / "c" / f"{g.robot.name}.c"
    flags = ["-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", "-Wconversion", "-Wdouble-promotion", "-O2"]
    for cc in ("gcc", "clang"):
        assert shutil.which(cc), f"{cc} missing: apt-get install {cc}"
        r = subprocess.run([cc, *flags, "-c", str(src), "-o", str(tmp_path / f"{cc}.o")], capture_output=True,
                           text=True)
        assert r.returncode == 0, r.stderr


def test_float_gravity_kernels_use_no_double_on_a_cortex_m4(case, tmp_path):
    """arm-none-eabi-gcc for the M4's single-precision FPU: the float gravity kernels call no soft-double
    helper (__aeabi_d*) and no double libm function (their relocations, per function)."""
    import shutil
    import subprocess

    g, _, _ = case
    for tool in ("arm-none-eabi-gcc", "arm-none-eabi-objdump"):
        assert shutil.which(tool), f"{tool} missing: apt-get install gcc-arm-none-eabi binutils-arm-none-eabi"
    src, obj = g.out / "c" / f"{g.robot.name}.c", tmp_path / "arm.o"
    subprocess.run(["arm-none-eabi-gcc", "-std=c99", "-O2", "-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
                    "-mfpu=fpv4-sp-d16", "-ffunction-sections", "-c", str(src), "-o", str(obj)], check=True)
    dis = subprocess.run(["arm-none-eabi-objdump", "-dr", str(obj)], capture_output=True, text=True, check=True).stdout
    names = {f"{g.robot.name}_{k}_f" for k in ("gravity_torque", "potential_energy", "com", "gravity_torque_payload",
                                                "potential_energy_payload")}
    seen = set()
    libm_double = {"sin", "cos", "sincos", "sqrt", "atan2", "acos", "asin", "tan", "exp", "log", "pow", "fabs"}
    for block in re.split(r"\n(?=[0-9a-f]+ <)", dis):
        m = re.match(r"[0-9a-f]+ <(\w+)>:", block)
        if not m or m.group(1) not in names:
            continue
        seen.add(m.group(1))
        calls = set(re.findall(r"R_ARM_THM_(?:CALL|JUMP\d+)\s+([\w.]+)", block))
        double = sorted(c for c in calls if c.startswith("__aeabi_d") or c in libm_double)
        assert not double, f"{m.group(1)} calls double-precision {double}"
    assert seen == names
