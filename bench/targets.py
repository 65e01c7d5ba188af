"""What the benchmarks hold screwgen to, in one place: each section reads the targets it judges."""

#: Operations after CSE: the floor that SymForce, wrenfold and CasADi reach for the same maps.
TARGETS = {"se3_compose": 63, "se3_inverse": 18, "se3_act": 18, "se3_adjoint": 27,
           "so3_exp": 44, "se3_exp": 88, "se3_log": 81}
#: Peers' logarithms have no θ → π branch, their exps no series below θ = 0.2 (exact derivatives
#: at 0); ours must, so their targets apply to the general branch and the table reports the price
#: of the other branches beside it.
MAIN_BRANCH_TARGETS = {"se3_log", "so3_exp", "se3_exp"}
#: Instructions per call of the double kernel on the standard pool (callgrind, -O2 -march=x86-64-v3).
INSTRUCTION_TARGETS = {"se3_log": 280, "so3_exp": 180, "se3_exp": 225}
#: A frame's pose + J_s + J_b: operations after CSE beside the careful CasADi chain's cse'd count
#: (bench/robot.py), at most; instructions per call beside that chain's C, at most.
ROBOT_OPS_RATIO = 0.8
ROBOT_IR_RATIO = 0.75
#: Pinocchio's instructions per call for the same pose and Jacobians beside ours: at least.
ROBOT_SPEEDUP = 3.0
#: Absolute operation targets for UR5 tool0, Panda panda_hand, Talos gripper_left_base_link:
#: 0.8 × the careful chain written with Rodrigues as I + s W + (1 − c) W², 373 / 487 / 620
#: (which leaves 1 − (1 − c) where c I + s W + (1 − c) a aᵀ folds to c).
ROBOT_OPS = {"UR5": 298, "Panda": 390, "Talos": 496}
#: Gravity torques (section dynamics), per robot: operations after CSE with g an input, without and
#: with a payload; instructions and ns at most this ratio of CasADi's C of the hand-written recursion;
#: at least this many times fewer ns than Pinocchio's computeGeneralizedGravity.
GRAVITY_OPS_TARGETS = {"UR5": 74, "Panda": 158, "Talos left arm": 147}
GRAVITY_PAYLOAD_OPS_TARGETS = {"UR5": 148, "Panda": 191, "Talos left arm": 170}
GRAVITY_CASADI_RATIO = 0.85
GRAVITY_PIN_SPEEDUP = 7.0
#: CPU seconds to generate the gravity family with the kinematics kernels: a 7-DoF arm, a humanoid.
GRAVITY_GENERATION_S = {"arm": 10.0, "humanoid": 60.0}
#: Dynamics kernels (section dynamics), per robot: operations after CSE of the inverse dynamics, the
#: mass matrix and a frame's J̇q̇, at most; every kernel's operations at most this ratio of
#: the hand-written SX's (bench/dynamics_sx.py); instructions and ns at most this ratio of CasADi's C
#: of that SX; at least this many times fewer ns than Pinocchio.
DYNAMICS_OPS_TARGETS = {"ur5": (527, 599, 320), "panda": (951, 1226, 364), "talos_left_arm": (707, 785, 272)}
DYNAMICS_SX_RATIO = 0.9
DYNAMICS_CASADI_RATIO = 0.85
DYNAMICS_PIN_SPEEDUP = 5.0
#: CPU seconds to generate the whole dynamics family (kinematics, gravity, dynamics, payload variants)
#: of a 7-DoF arm, at most.
DYNAMICS_GENERATION_S = 30.0
#: CPU seconds (user + system of the child) of `screwgen robot … --no-build` (bench/scale.py): the
#: 24- and 48-joint generic chains and the tree of 50 branches of 3 joints, at most.
SCALE_CPU_TARGETS = {24: 30.0, 48: 60.0, "tree": 60.0}
#: 48 joints cost at most this many times the CPU seconds of 12 (4× the joints).
SCALE_GROWTH_TARGET = 6.0
