"""Every exact coefficient of the model, in one place, as ``fractions.Fraction``.

Equation references: "paper" is Nasouri, Khot & Elfring, *An elastic two-sphere swimmer in Stokes flow*
(section 2 is the single sphere, section 3 the swimmer); "docs/physics.md section n" is the project's
account of our own checks of the paper, each with the test that proves it.

Fields are exact ``Poly`` objects in ``R = r`` and ``C = cos(theta)``; a vector field is the pair ``(u_r, u_theta / sin(theta))``. Orders are powers of eps; the fluid field of order n scales as
``f^(n+1)``, the solid field and the shape of order n as ``f^n``.

Two named coefficient sets select the model variant:

* ``PAPER`` - the paper exactly as printed (its numbers reproduce);
* ``CONSISTENT`` - the corrected values of docs/physics.md section 1.2 (finite-strain balance with the first
  Piola stress). Entries the consistent model has no use for are ``None``.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction as Fr

from ._poly import COS2, C, Poly, R, legendre_poly

P1, P2, P3 = (legendre_poly(n) for n in (1, 2, 3))

# --------------------------------------------------------------------------------------------
# Fluid fields, per unit force density f (lab frame, sphere centred at the origin).
# --------------------------------------------------------------------------------------------

# Order 0: rigid sphere translating with velocity f e_z (paper, section 2 "Zeroth order").
RIGID_VR = Fr(1, 2) * (3 / R - 1 / R**3) * C
RIGID_VTH = -Fr(1, 4) * (3 / R + 1 / R**3)  # v_theta / sin(theta)
RIGID_P = Fr(3, 2) * C / R**2


@dataclass(frozen=True)
class ShapeMode:
    """Stokes flow forced by a unit surface mode ``r = 1 + P_l(C)`` on the rigid-sphere flow.

    At order n the no-slip condition is ``v^(n) + s^(n) dv^(0)/dr = U^(n) e_z`` on r = 1 (domain
    perturbation, paper section 2), with ``dv^(0)/dr = (3/2) f sin(theta) e_theta`` there. For
    ``s^(n) = a_l P_l`` the response is ``a_l f`` times this field; the translation ``U`` is fixed by
    the absence of a Stokeslet (the force is prescribed: docs/physics.md section 1.2). Derived by
    ``derivation/shape_modes.py`` (Stokes stream function); checked by autodiff in the tests.
    """

    degree: int
    velocity_r: Poly
    velocity_theta: Poly  # v_theta / sin(theta)
    pressure: Poly
    translation: Fr  # U per unit amplitude: only P0 and P2 change the drag (docs/physics.md section 1.2)


SHAPE_MODES = {
    1: ShapeMode(
        1,
        Fr(3, 4) * (3 * C**2 - 1) * (R**2 - 1) / R**4,
        -Fr(3, 2) * C / R**4,
        Fr(3, 2) * (3 * C**2 - 1) / R**3,
        Fr(0),
    ),
    2: ShapeMode(
        2,
        Fr(1, 10) * C * (45 * C**2 * R**2 - 45 * C**2 - 25 * R**2 + 27) / R**5,
        Fr(1, 40) * (45 * C**2 * R**2 - 135 * C**2 - 5 * R**2 + 27) / R**5,
        Fr(9, 4) * C * (5 * C**2 - 3) / R**4,
        Fr(1, 5),
    ),
    3: ShapeMode(
        3,
        -Fr(3, 56) * (R**2 - 1) * (-175 * C**4 + 18 * C**2 * R**2 + 150 * C**2 - 6 * R**2 - 15) / R**6,
        Fr(3, 28) * C * (35 * C**2 * R**2 - 70 * C**2 - 9 * R**2 + 30) / R**6,
        -Fr(3, 28) * (-245 * C**4 + 18 * C**2 * R**2 + 210 * C**2 - 6 * R**2 - 21) / R**5,
        Fr(0),
    ),
}

# --------------------------------------------------------------------------------------------
# Solid fields of the paper, exactly as printed (paper section 2), in material coordinates.
# The paper says "reported in terms of spatial variables"; its own equations (material
# divergence of the Cauchy stress) hold for them read as material fields (docs/physics.md section 1.2).
# --------------------------------------------------------------------------------------------

SOLID_PAPER = {
    # order: (u_r, u_theta / sin(theta), p_s), each per f^order
    1: (
        Fr(1, 2) * (1 - R**2) * C,  # u_r^(1)
        Fr(1, 2) * (-1 + 2 * R**2),  # u_theta^(1)
        -Fr(1, 2) * R * C,  # p_s^(1)
    ),
    2: (
        -Fr(1, 304) * R * (23 + 27 * R**2 + (69 + 5 * R**2) * COS2),  # u_r^(2)
        Fr(1, 304) * R * (69 + 97 * R**2) * 2 * C,  # u_theta^(2), sin(2 theta) = 2 sin C
        Fr(1, 152) * (190 - 199 * R**2 - 27 * R**2 * COS2),  # p_s^(2)
    ),
    3: (
        (7 * R**2 * (310 * R**2 - 2091) * COS2 - 5816 * R**4 + 9645 * R**2 - 30240) * C / 25536,  # eq. (ur3)
        (7 * R**2 * (434 * R**2 + 697) * COS2 + 5284 * R**4 + 381 * R**2 + 10080) / 8512,  # eq. (ut3)
        -R * (322 * R**2 * COS2 + 3766 * R**2 - 2991) * C / 1596,  # eq. (p3)
    ),
}

# Body force density in the solid's scaling: F^dr/V = (9/2) eps f (docs/physics.md section 1.1; the printed
# "+ f(t)" in the O(eps) balance stands for this scaled density).
BODY_FORCE = Fr(9, 2)

# --------------------------------------------------------------------------------------------
# Coefficient sets.
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Coefficients:
    """The coefficients that distinguish one model variant from another.

    Shapes are ``s^(n) = shape[n](C) f^n``; ``U = f (1 + velocity2 f^2 eps^2 + O(eps^4))``.
    """

    name: str
    shape: dict  # {order: Poly in C}
    velocity2: Fr  # U_2
    aspect2: Fr  # aspect ratio 1 - aspect2 f^2 eps^2
    faxen_b2: Fr | None  # the paper's F_B = 1 + (1/6 + faxen_b2 eps^2 f_B^2) Lap
    mean_velocity: Fr | None  # swimmer Ubar / (eps^3 / L^2), sinusoidal forcing
    solid: dict  # {order: (u_r, u_theta/sin, p_s)} for the orders available


PAPER = Coefficients(
    name="paper",
    shape={
        2: -Fr(31, 304) * (1 + 3 * COS2),  # paper: s^(2) = -(31 f^2/304)(1 + 3 cos 2 theta)
        3: -Fr(2777, 1824) * C**3,  # paper: s^(3) = -(2777 f^3/1824) cos^3 theta
    },
    velocity2=-Fr(31, 380),  # paper: U_2 = -31/380 (multiplies f^3; docs/physics.md section 1.1)
    aspect2=Fr(93, 152),  # paper: aspect ratio 1 - (93/152) f^2 eps^2
    faxen_b2=Fr(
        31, 228
    ),  # paper: F_B = 1 + (1/6 + 31/228 eps^2) Lap (f_B^2 added: docs/physics.md section 1.4)
    mean_velocity=Fr(24993, 136192),  # paper: Ubar = 24993/136192 eps^3/L^2
    solid=SOLID_PAPER,
)

CONSISTENT = Coefficients(
    name="consistent",
    shape={
        # Derived by derivation/elastic_sphere.py, as docs/physics.md section 1.2 gives: s^(2) = -(37/76) f^2 P2.
        2: -Fr(37, 76) * P2,
        # Derived; docs/physics.md section 1.3: the P3 coefficient -1213/50160 is gauge invariant, and in the
        # centroid gauge (B's centroid at the origin) the shape has no P1 part.
        3: -Fr(1213, 50160) * P3,
    },
    velocity2=-Fr(37, 380),  # derived; docs/physics.md section 1.2: U = f [1 - (37/380) f^2 eps^2]
    aspect2=Fr(111, 152),  # docs/physics.md section 1.2: aspect ratio 1 - (111/152) f^2 eps^2
    faxen_b2=None,
    mean_velocity=None,
    # Generated by `python derivation/elastic_sphere.py --emit` (Piola balance, Nanson traction at the
    # deformed point, centroid gauge); `make derive` and tests/test_derivation.py check them. O(eps) is
    # linear elasticity, identical in both variants. Material coordinates, (u_r, u_theta/sin, p_s) per f^n.
    solid={
        1: SOLID_PAPER[1],
        2: (
            Fr(11, 38) * R - Fr(33, 38) * R * C**2 - Fr(13, 76) * R**3 + Fr(5, 19) * R**3 * C**2,  # u_r
            Fr(33, 38) * R * C + Fr(11, 76) * R**3 * C,  # u_theta/sin
            Fr(1, 2) + Fr(1, 19) * R**2 - Fr(3, 19) * R**2 * C**2,  # p_s
        ),
        3: (
            Fr(21, 380) * C
            + Fr(20315, 46816) * R**2 * C
            - Fr(3431, 6688) * R**2 * C**3
            - Fr(2683, 11704) * R**4 * C
            + Fr(287, 1254) * R**4 * C**3,  # u_r
            -Fr(21, 380)
            + Fr(3715, 46816) * R**2
            + Fr(3431, 6688) * R**2 * C**2
            - Fr(31, 616) * R**4
            + Fr(131, 836) * R**4 * C**2,  # u_theta/sin
            -Fr(99, 532) * R * C - Fr(65, 418) * R**3 * C - Fr(515, 5016) * R**3 * C**3,  # p_s
        ),
    },
)

VARIANTS = {c.name: c for c in (PAPER, CONSISTENT)}

# --------------------------------------------------------------------------------------------
# The complete first-reflection coupling of variant "consistent" (derivation/interactions.py).
# --------------------------------------------------------------------------------------------

# B's O(eps) shape in the flow of rigid sphere A (unit force, a distance L behind or ahead of B):
# ``r = 1 + delta_2 P2 + ...`` with ``delta_2 = eps f_A sum_m c_m L^m`` (force-free part; the P3, P4
# parts start at L^-3, L^-4 and are neglected). docs/physics.md section 2.2: -(15/4)/L^2 + (105/19)/L^4.
AMBIENT_SHAPE2 = {-2: -Fr(15, 4), -4: Fr(105, 19)}
# The O(eps) P2 shape of the elastic sphere in any ambient Stokes flow regular at its centre, exactly:
# ``delta_2 = eps [STRAIN_SHAPE2 dv_z/dz + CUBIC_SHAPE2 d(Lap v_z)/dz]`` at its centre (the l = 2 content of a
# regular axisymmetric flow is the pure strain and Lamb's cubic flow of the pressure r^2 P2 only; derived by
# derivation/two_elastic.py, ``deformation_law``). In pure strain the traction 5 E n gives the homogeneous
# response u = (5 eps/2) E x (docs/physics.md section 2.2); in A's rigid flow the two give AMBIENT_SHAPE2.
STRAIN_SHAPE2 = Fr(5, 2)
CUBIC_SHAPE2 = Fr(15, 76)
# The elastic sphere's O(eps) surface sliding in an ambient flow's curvature: ``u_theta/sin = CURVATURE_SLIDING
# eps Lap v_z`` on r = 1, uniform, with no radial shape (derivation/two_elastic.py, ``deformation_law``).
CURVATURE_SLIDING = -Fr(1, 6)
# A force-free rigid sphere held in the pure strain E: ``r^2 v_r -> STRESSLET_SPHERE E (3 C^2 - 1)`` (the
# far field of the disturbance ``-(5/2) x (x . E x)/r^5`` of a unit sphere in a pure strain; the rigid part of
# the law of STRAINED_STRESSLET_P2 below).
STRESSLET_SPHERE = -Fr(5, 4)
# A force-free body ``r = 1 + a P_n`` in the pure strain ``E_zz (-x/2, -y/2, z)`` translates at
# ``G_n a E_zz`` (docs/physics.md section 2.2: G_1 = 1, G_3 = -3/7); reciprocal to the stresslet of the mode.
STRAIN_TRANSLATION = {1: Fr(1), 2: Fr(0), 3: -Fr(3, 7)}
# The sliding surface (docs/physics.md section 2.4): with u^(1) = (f/2) sin(theta) e_theta on r = 1, B's surface
# slips at ``B1 sin(theta) e_theta``, ``B1 = eps (df/dt)/2``: a squirmer, translating at (2/3) B1 with
# the potential-dipole far field (v_r, v_theta/sin) = B1 (2 C/(3 r^3), 1/(3 r^3)).
SQUIRMER_VR = Fr(2, 3) * C / R**3
SQUIRMER_VTH = Fr(1, 3) / R**3
SQUIRMER_TRANSLATION = Fr(2, 3)
# B's shape at finite frequency (derivation/dynamic_response.py; docs/physics.md section 2.7): an O(eps) shape
# mode of the incompressible elastic sphere in the viscous fluid relaxes as ``tau da/dt + a = a_qs``,
# ``tau = kappa mu/G = kappa eps`` (units R0/U_ch). The homogeneous P2 mode ``u = D x`` that A's strain drives
# is an eigenmode of both the solid's and the fluid's surface maps: ``2 G D + 3 mu dD/dt = 5 mu E``.
RELAXATION_P2 = Fr(3, 2)
# The sliding surface (l = 1, force prescribed, centroid gauge): ``U + (2/3) eps dU/dt = f + eps df/dt``, whose
# first term in eps d/dt is the quasi-static sliding term ``U = f + eps (df/dt)/3``.
RELAXATION_SLIDING = Fr(2, 3)

# --------------------------------------------------------------------------------------------
# Facts about the printed paper that the tests document (docs/physics.md section 1).
# --------------------------------------------------------------------------------------------

# Far field of v^(3): r^2 v_r^(3) -> -STRESSLET3 f^4 (3 C^2 - 1) (docs/physics.md section 1.1).
STRESSLET3_PAPER = Fr(8331, 17024)
# The paper's gauge: u^(3)(0) = -(45/38) f^3 e_z (docs/physics.md section 1.3).
CENTRE_DISPLACEMENT3_PAPER = -Fr(45, 38)
# s^(3) of the paper's own fields with the material-to-spatial angle shift kept (docs/physics.md section 1.2).
SHAPE3_PAPER_FIELDS_WITH_ANGLE_SHIFT = -C * (1661 * C**2 + 1116) / 1824
# The correct Piola balance with the paper's fields leaves (15/4) f^2 (x, y, 0) at O(eps^2).
PIOLA_RESIDUAL2_PAPER = Fr(15, 4)
# Faxen law of r = 1 + delta P2 to O(delta) (docs/physics.md section 1.4):
# U = v + (1/6)(1 - delta) Lap v + (delta/2) d_zz v + (delta/20) d_zz Lap v. The last (quartic) term acts on
# flows of degree >= 4 only; it is the O(delta) part of the prolate spheroid's Faxen law (semi-axes 1 + delta,
# 1 - delta/2; Kim & Karrila 1991, Microhydrodynamics, ch. 3), derived by domain perturbation in
# derivation/two_elastic.py (``shape_faxen_law``).
FAXEN_SPHERE = Fr(1, 6)
FAXEN_P2_LAPLACIAN = -Fr(1, 6)
FAXEN_P2_AXIAL = Fr(1, 2)
FAXEN_P2_QUARTIC = Fr(1, 20)

# --------------------------------------------------------------------------------------------
# The completed swimming speed at fixed L (derivation/strain_coupling.py; docs/physics.md section 2.5).
# The consistent swimmer's ``reflection`` coupling uses REFLECTED_SHAPE2 and STRAINED_STRESSLET_P2, its
# ``strain`` coupling STRAIN_RESPONSE3; SWIM_C1 and SWIM_A3 are what they add up to (tests/test_completion.py
# checks the velocity tables against them, and them against the full solution). With U_even(f) = f M_odd(eps f),
# M_odd(s) = c1(L) s + c3(L) s^3 + ..., orientation s = +1, f_A = f = -f_B. B is quasi-static, a rigid
# body of its current shape at each instant, so the pair's mobility matrix is symmetric and
# U_A + U_B = f (M_AA - M_BB) = f (1 - mu_B[shape]) + O(f/L^4): below L^-4 every swimming term is B's
# mobility changed through its shape, and B's stresslet at A cancels its strain translation for every
# frozen shape (Lorentz reciprocity; Happel & Brenner 1965).
# --------------------------------------------------------------------------------------------

# Mobility of ``r = 1 + delta P2`` (spatial, about the centre) under a fixed force:
# ``U = f (1 + delta/5 + MOBILITY_P2_SQUARED delta^2)``; domain perturbation at second order, and the
# exact axial drag of a spheroid (Oberbeck 1876). With the volume kept (a_0 = -delta^2/5): -6/35.
MOBILITY_P2_SQUARED = -Fr(13, 35)
# B's O(eps) P2 shape from its own flow reflected by A (A's stresslet in B's strain):
# ``delta_2 += s eps f_B sum_m c_m L^m`` (the first reflection, AMBIENT_SHAPE2, has no L^-5 or L^-6 term).
REFLECTED_SHAPE2 = {-5: Fr(75, 4)}
# A force-free rigid ``r = 1 + a P2`` held in the pure strain E: ``r^2 v_r -> (-5/4 + K a) E (3 C^2 - 1)``.
STRAINED_STRESSLET_P2 = -Fr(15, 28)
# c1(L) = sum c_m L^m: ``-d_2(L)/10`` (B's mobility f_B delta_2/5, delta_2 = s eps f d_2 with AMBIENT_SHAPE2
# and REFLECTED_SHAPE2), plus at L^-6 ``-(45/8) STRAINED_STRESSLET_P2`` (A's self mobility through B's
# stresslet in A's strain, changed by B's P2 shape); error O(L^-7). No L^-3 term.
SWIM_C1 = {-2: Fr(3, 8), -3: Fr(0), -4: -Fr(21, 38), -5: Fr(15, 8), -6: Fr(675, 224)}
# B alone in the pure strain E about its centroid: ``U_B = f_B (1 - (37/380)(eps f_B)^2) + E [eps f_B/2
# + STRAIN_RESPONSE3 (eps f_B)^3 + O(eps^4)]`` (no (eps f_B)^2 term).
STRAIN_RESPONSE3 = Fr(192019, 277970)
# Its shape about the centroid, ``r = 1 + sum a_l P_l``: E-parts eps E (5/2) P2, eps^2 f_B E (3/8) P3, and at
# eps^3 f_B^2 E the prestressed response {l: a_l} below (B's own P2 shape -(37/76) (eps f_B)^2 stiffens or
# softens its response to the strain); a_0 = -(2/5)(-37/76)(5/2) keeps the volume.
STRAINED_SHAPE3 = {0: Fr(37, 76), 2: Fr(53195, 40432), 4: -Fr(975, 532)}
# a_3 = lim L^2 c3(L) (c3 = a_3/L^2 + O(L^-4)): (3/4) x [STRAIN_RESPONSE3 - G_3 a_3], G_3 a_3 = (-3/7)(-1213/50160)
# the frozen P3 shape's strain translation, which B's own O(eps^3) stresslet at A cancels; equally
# (3/4) [a_2/5 - a_0 + 2 MOBILITY_P2_SQUARED (-37/76)(5/2)] with STRAINED_SHAPE3 (B's mobility change):
# 31917/161728 (P2 response) - 111/304 (volume) + 1443/2128 (cross term of the delta^2 mobility).
SWIM_A3 = Fr(82533, 161728)
