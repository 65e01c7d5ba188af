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
"""
TWIST_ORDER = ("omega", "v")
WRENCH_ORDER = ("tau", "F")
STORAGE_ORDER = "row-major"
