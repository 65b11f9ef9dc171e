"""Two elastic spheres (``derivation/two_elastic.py``): the first-reflection tables of a pair of neo-Hookean
spheres, each with its own eps, reduce to today's consistent model with one sphere rigid, obey the
exchange and mirror symmetries, and give the mean velocity ``Ubar(eps_A, eps_B, L)`` of its docstring.

The tables are exact rational arithmetic (a few seconds); the sympy derivation of the P2 Faxen law runs in
every run (~15 s), that of the deformation law is slow (~40 s more).
"""

from fractions import Fraction

import pytest
from derivations import load

from elastoswim import SwimmerConfig
from elastoswim import couplings as cp
from elastoswim.constants import AMBIENT_SHAPE2, REFLECTED_SHAPE2, SWIM_A3, SWIM_C1

te = load("two_elastic")
RIGID, ELASTIC = te.RIGID, te.NEO_HOOKEAN
PAIRS = [
    te.Pair(a, b, orientation=s, completed=completed)
    for a in (RIGID, ELASTIC)
    for b in (RIGID, ELASTIC)
    for s in (1, -1)
    for completed in (False, True)
]


def at_eps_a_zero(table):
    """``{(n, a, b, m): c}`` with ``n`` the power of eps_B: the terms without eps_A."""
    return {(n, a, b, m): c for (n_a, n, a, b, m), c in table.items() if n_a == 0}


def split_self(table):
    """``(self, couplings)``: the terms without L (the isolated sphere) and the rest."""
    return {k: c for k, c in table.items() if k[-1] == 0}, {k: c for k, c in table.items() if k[-1] != 0}


@pytest.mark.parametrize("s", [1, -1])
def test_a_rigid_a_is_todays_consistent_model_term_by_term(s):
    """eps_A = 0 (and a rigid A) gives ``velocity_monomials``, ``rate_monomials``, ``pair_monomials`` and
    ``self_monomials`` of variant "consistent" exactly, in both orientations."""
    config = SwimmerConfig(variant="consistent", orientation=s)
    for a in (RIGID, ELASTIC):
        (u_a, u_b), (r_a, r_b) = te.velocity_tables(te.Pair(a, ELASTIC, orientation=s))
        u_a, u_b, r_a, r_b = (at_eps_a_zero(t) for t in (u_a, u_b, r_a, r_b))
        assert (cp.opposite_forces(u_a), cp.opposite_forces(u_b)) == cp.velocity_monomials(config)
        assert (cp.opposite_forces(r_a), cp.opposite_forces(r_b)) == cp.rate_monomials(config)
        # A (rigid receiver) from B, B (elastic receiver) from A; the pair tables are (receiver, source).
        forces, rates = cp.pair_monomials(config, "rigid", "elastic", -s)
        assert (split_self(u_a)[1], split_self(r_a)[1]) == (forces, rates)
        forces, rates = cp.pair_monomials(config, "elastic", "rigid", s)
        assert (cp._swap(split_self(u_b)[1]), cp._swap(split_self(r_b)[1])) == (forces, rates)
        assert (cp._swap(split_self(u_b)[0]), cp._swap(split_self(r_b)[0])) == cp.self_monomials(
            config, "elastic"
        )


@pytest.mark.parametrize(
    "pair", PAIRS, ids=lambda p: f"{p.a.name}-{p.b.name}-s{p.orientation}{'-completed' * p.completed}"
)
def test_exchange_and_mirror_symmetry(pair):
    """Swapping the spheres and mirroring the scene maps U_A to U_B, ``U_B(eA, eB, fA, fB) =
    -U_A(eB, eA, -fB, -fA)``; swapping without the mirror reverses the orientation; the mirror alone
    (``s -> -s``, ``f -> -f``) reverses every velocity."""
    (u_a, u_b), (r_a, r_b) = te.velocity_tables(pair)
    (x_a, x_b), (q_a, q_b) = te.velocity_tables(te.exchanged(pair))
    assert (te.mirror_exchange(x_a), te.mirror_exchange(q_a)) == (u_b, r_b)
    assert (te.mirror_exchange(x_b), te.mirror_exchange(q_b)) == (u_a, r_a)
    swapped = te.velocity_tables(te.replace(te.exchanged(pair), orientation=-pair.orientation))
    unlabel = lambda t: {(nB, nA, b, a, m): c for (nA, nB, a, b, m), c in t.items()}  # noqa: E731
    assert (unlabel(swapped[0][0]), unlabel(swapped[1][0])) == (u_b, r_b)
    (m_a, m_b), (p_a, p_b) = te.velocity_tables(te.replace(pair, orientation=-pair.orientation))
    flip = lambda t: {k: (-1) ** (k[2] + k[3] + 1) * c for k, c in t.items()}  # noqa: E731
    assert (flip(m_a), flip(m_b), flip(p_a), flip(p_b)) == (u_a, u_b, r_a, r_b)


def test_identical_spheres_never_move_their_midpoint():
    """At eps_A = eps_B and f_A = -f_B the midpoint velocity vanishes at every instant, term by term (each
    power of eps, f and L), with and without the completions; for one rigid sphere it does not."""
    for completed in (False, True):
        (u_a, u_b), _ = te.velocity_tables(te.Pair(ELASTIC, ELASTIC, completed=completed))
        total = {}
        for table in (te.swimmer(u_a), te.swimmer(u_b)):
            for (n_a, n_b, k, m), c in table.items():
                total[(n_a + n_b, k, m)] = total.get((n_a + n_b, k, m), 0) + c
        assert not {key: c for key, c in total.items() if c}
    assert te.mean_velocity(te.Pair(RIGID, ELASTIC))


@pytest.mark.parametrize("s", [1, -1])
def test_the_rigid_limit_is_the_rigid_pairs_first_reflection(s):
    """eps_A = eps_B = 0: ``U_X = f_X + f_Y (3/(2L) - 1/L^3)`` (Rotne-Prager), as ``pair_monomials`` of two
    rigid spheres; two rigid records give nothing else."""
    rotne_prager = {(0, 0, 0, 1, -1): Fraction(3, 2), (0, 0, 0, 1, -3): Fraction(-1)}
    config = SwimmerConfig(variant="consistent", orientation=s)
    forces, rates = cp.pair_monomials(config, "rigid", "rigid", 1)
    assert ({(0, *k): c for k, c in forces.items()}, rates) == (rotne_prager, {})
    for pair in (te.Pair(ELASTIC, ELASTIC, orientation=s), te.Pair(RIGID, RIGID, orientation=s)):
        (u_a, u_b), _ = te.velocity_tables(pair)
        assert {k: c for k, c in u_a.items() if k[:2] == (0, 0)} == {(0, 0, 1, 0, 0): 1, **rotne_prager}
        assert te.mirror_exchange(u_a) == u_b
    (u_a, _), rates = te.velocity_tables(te.Pair(RIGID, RIGID, orientation=s))
    assert set(u_a) == {(0, 0, 1, 0, 0), *rotne_prager} and rates == ({}, {})


def test_the_deformation_law_gives_the_stored_shapes():
    """``delta_2 = eps [(5/2) d_z v_z + (15/76) d_z Lap v_z]`` in A's rigid flow is ``AMBIENT_SHAPE2`` exactly
    (and nothing beyond 1/L^4); A's reflection of B's own flow gives ``REFLECTED_SHAPE2``."""
    for s in (1, -1):
        pair = te.Pair(RIGID, ELASTIC, orientation=s)
        expected = {(0, 1, 1, 0, m): s * c for m, c in AMBIENT_SHAPE2.items()}
        assert te.deformation_by_rigid(pair, 1) == expected
        assert te.reflected_shape(pair, 1) == {(0, 1, 0, 1, m): s * c for m, c in REFLECTED_SHAPE2.items()}
        assert te.shapes(pair) == (
            {},
            {**expected, **{(0, 1, 0, 1, m): s * c for m, c in REFLECTED_SHAPE2.items()}},
        )


def test_ubar_law():
    """For f = sin(nu t), s = +1: ``Ubar = (eB - eA) c1/2 + (3/8) a_3 (eB^3 - eA^3)/L^2 + (333/1216) eA eB
    (eB - eA)/L^4 + ...``: the one-elastic parts are today's ``SWIM_C1`` (through 1/L^6) and ``SWIM_A3``,
    antisymmetric in the exchange; no cross term at O(eps^2) (odd in f) or slower than 1/L^4."""
    ubar = te.mean_velocity(te.Pair(ELASTIC, ELASTIC))
    assert {key: ubar.get(key) for key in te.ubar_law()} == te.ubar_law()
    for (n_a, n_b, m), c in ubar.items():
        assert ubar.get((n_b, n_a, m)) == -c
    for m, c in SWIM_C1.items():
        assert ubar.get((0, 1, m), 0) == c / 2
    assert ubar[(0, 3, -2)] == Fraction(3, 8) * SWIM_A3
    cross = {key: c for key, c in ubar.items() if key[0] and key[1]}
    assert cross[(1, 2, -4)] == Fraction(333, 1216) and max(m for _, _, m in cross) == -4
    assert not {key for key in cross if key[0] + key[1] == 2}
    assert not {key for key in ubar if key[2] > -2}  # nothing at L^0: the sinusoid has no <f^3>


def test_one_elastic_limit_is_todays_swimmer():
    """A rigid: ``Ubar = c1 eps/2 + (3/8) c3 eps^3`` with today's ``swimming_coefficients`` at every power of
    L, and for any forcing ``(37/760) eps^2 <f^3>`` from B's self drift (docs/physics.md section 2.3)."""
    config = SwimmerConfig(variant="consistent")
    ubar = te.mean_velocity(te.Pair(RIGID, ELASTIC))
    c1, c3 = (cp.swimming_coefficients(config, n) for n in (1, 3))
    expected = {(0, 1, m): c / 2 for m, c in c1.items()} | {
        (0, 3, m): Fraction(3, 8) * c for m, c in c3.items()
    }
    assert ubar == {k: c for k, c in expected.items() if c}
    odd = te.mean_velocity(te.Pair(RIGID, ELASTIC), {k: Fraction(k == 3) for k in range(7)})
    assert odd[(0, 2, 0)] == Fraction(37, 760)


def test_the_quartic_faxen_term_keeps_reciprocity():
    """With the quartic term of the P2 Faxen law, B's velocity in A's flow through its own shape equals A's in
    B's order-2 field (``M_AB = M_BA``), the midpoint has no ``eps^2 <f^3> / L^5`` and c1 ends at 1/L^6
    (without it: 111/76, -333/760 and leftovers at 1/L^7, 1/L^9, 1/L^10). B's sliding in A's curvature is the
    reciprocal partner of its squirmer at A; the breathing is 75/8 / L^4 (``completed``)."""
    plain, completed = (te.Pair(RIGID, ELASTIC, completed=c) for c in (False, True))
    (u_a, u_b), _ = te.velocity_tables(plain)
    assert u_a[(0, 2, 0, 3, -5)] == u_b[(0, 2, 1, 2, -5)] == Fraction(222, 95)
    odd = te.mean_velocity(plain, {k: Fraction(1) for k in range(7)})
    assert (0, 2, -5) not in odd
    c1 = {m: c for (n_a, n_b, m), c in te.mean_velocity(plain).items() if (n_a, n_b) == (0, 1)}
    assert c1 == {m: c / 2 for m, c in SWIM_C1.items() if c}
    _, (r_a, r_b) = te.velocity_tables(completed)
    assert r_a[(0, 1, 0, 1, -3)] == r_b[(0, 1, 1, 0, -3)] == Fraction(1, 3)
    assert r_a[(0, 1, 1, 0, -4)] == Fraction(75, 8)


def test_the_p2_faxen_law_is_derived():
    """Domain perturbation of ``r = 1 + delta P2`` in the three flows with l = 1 or 3 content gives
    ``(-1/6, 1/2, 1/20)`` on ``(Lap v_z, d_zz v_z, d_zz Lap v_z)``, the stored law's constants."""
    assert te.compare_laws(derive_elastic=False) == []


@pytest.mark.slow  # ~40 s of sympy: make test-all
def test_the_deformation_law_is_derived():
    """The elastic sphere in the pure strain, Lamb's cubic and Lamb's quadratic flow: ``5/2``, ``15/76`` and
    the sliding displacement ``-1/6 Lap v_z``."""
    assert te.compare_laws(derive_elastic=True) == []
