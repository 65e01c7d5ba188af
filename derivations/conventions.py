"""The chapter's conventions, written down once.

Frames and names
    ``H_i_j`` is H_i^j: it maps coordinates in Ψi to Ψj, ``P^j = H_i^j P^i``; likewise ``R_i_j``.
    ``T_i_kj`` is the twist T_i^{k,j} of the body with frame Ψi relative to Ψj, expressed in Ψk;
    ``W_i_k`` is the wrench W_i^k on the body with frame Ψi, expressed in Ψk. A time derivative is
    ``..._dot``; a derivative of y with respect to x is ``y_D_x``.
Homogeneous matrices
    ``H = [[R, p], [0, 1]]`` (eq. 4.4). se(3) in matrix form is ``[[ω̃, v], [0, 0]]`` (eq. 4.6).
Twists and wrenches
    Twist vector ``T = (ω, v)``, angular first (Prop. 5). Wrench ``W = (τ, F)`` (Prop. 6), a row
    vector, stored as 6 numbers. Power ``P = W T``.
Adjoint
    ``Ad_H = [[R, 0], [p̃ R, R]]`` (eq. 4.8, corrected: the text prints p̃_j^k R_i^k); a wrench changes
    frame with the transposed Adjoint (eq. 4.10).
Storage
    Row-major everywhere: C arrays and NumPy trailing axes. H is 16 numbers, R 9, Ad 36.
Kernel argument names
    A kernel that holds for any frames drops the indices: ``H``, ``R``, ``p``, ``T``, ``W``; it keeps
    them where the kernel fixes a relation between frames (``H_i_j``, ``W_j`` → ``W_i``, ``p`` →
    ``p_j``). A Jacobian of a kernel's one result is ``J_x`` for the input x it is taken with respect
    to (the ``y_D_x`` of the convention above, y being the result). :data:`ARGUMENT_NAMES` lists
    every name the chapter's kernels use and what it is; a test keeps it complete.
"""
TWIST_ORDER = ("omega", "v")
WRENCH_ORDER = ("tau", "F")
STORAGE_ORDER = "row-major"

#: Every argument and output name of the chapter's kernels, and what it stands for.
ARGUMENT_NAMES = {
    "H": "an SE(3) element H_i^j for any frames (a pose, or the result of compose/from_rp/exp)",
    "H_a": "the left factor of a product H_a H_b (H_k^j)",
    "H_b": "the right factor of a product H_a H_b (H_i^k)",
    "H1": "the left factor of H1 H2, whose Jacobians are taken",
    "H2": "the right factor of H1 H2, whose Jacobians are taken",
    "H_i_j": "H_i^j: maps coordinates in Ψi to Ψj",
    "H_inv": "H⁻¹ = H_j^i for H = H_i^j",
    "H_dot": "Ḣ, the time rate of the argument H",
    "R": "a rotation R_i^j for any frames",
    "R_dot": "Ṙ, the time rate of the argument R",
    "R_i_j": "R_i^j: rotates coordinates in Ψi to Ψj",
    "axes_i": "the unit axes x̂, ŷ, ẑ of Ψi as rows, in a common frame",
    "axes_j": "the unit axes x̂, ŷ, ẑ of Ψj as rows, in the same common frame",
    "p": "a point (or the origin o_i^j of Ψi in Ψj, for se3_from_rp), 3 coordinates",
    "p_j": "the point p mapped into Ψj: p^j = H_i^j p^i",
    "w": "an angular vector ω: an angular velocity or a rotation vector (radians)",
    "W": "w̃, the skew matrix of ω (so3_hat, so3_vee); a wrench W = (τ, F) (power)",
    "W_j": "the wrench W^j, expressed in Ψj",
    "W_i": "the wrench W^i, expressed in Ψi",
    "T": "a twist T = (ω, v)",
    "T_hat": "T̃ = [[ω̃, v], [0, 0]], a twist in matrix form",
    "T_k": "the twist T expressed in the frame Ψk that H maps to: Ad_H T",
    "Ad": "the Adjoint Ad_H (6x6)",
    "ad": "the small adjoint ad_T (6x6)",
    "P": "power P = W T",
    "point": "the point of an axis closest to the origin",
    "direction": "the unit direction of an axis",
    "pitch": "the pitch λ of a screw or wrench axis",
    "J": "a Jacobian of exp (left or right, by the kernel's name)",
    "J_inv": "the inverse of a Jacobian of exp",
    "J_H": "the right Jacobian of the result with respect to H",
    "J_H1": "the right Jacobian of H1 H2 with respect to H1",
    "J_H2": "the right Jacobian of H1 H2 with respect to H2",
    "J_p": "the Jacobian of the result with respect to p",
}
