"""Where methods fail, each with an error or a warning: high frequency, long runs, step budgets, the
eps-expansion (B's mobility changes sign) and the first reflection near contact (see failure_map.py)."""

from __future__ import annotations

import numpy as np
import pytest

import elastoswim as es

LENGTH = es.SwimmerConfig(actuation="length", variant="paper")
EXACT = LENGTH.replace(quadrature_points=256)  # "stroke" is the length-actuated model's exact cycle mean


def ode_error(p, config):
    return abs(float(es.mean_velocity(p, "ode", config)) / float(es.mean_velocity(p, "stroke", EXACT)) - 1)


def test_ode_accuracy_does_not_degrade_at_high_frequency():
    """The ODE runs in units of the period, so rtol means the same at every nu (the stroke is 4/nu)."""
    errors = [ode_error(es.SwimmerParams(0.1, 10.0, es.Sinusoid(nu)), LENGTH) for nu in (1.0, 30.0, 1000.0)]
    assert max(errors) < 1e-7 and max(errors) < 3 * min(errors), errors


def test_ode_error_does_not_grow_over_many_cycles():
    p = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    one, many = ode_error(p, LENGTH), ode_error(p, LENGTH.replace(cycles=32))
    assert one < 1e-7 and many < 1e-7 and many < 10 * one, (one, many)
    # and it converges with the tolerance (diffrax#371: loose defaults drift over many periods)
    loose, tight = (ode_error(p, LENGTH.replace(cycles=32, rtol=r, atol=r * 1e-3)) for r in (1e-6, 1e-9))
    assert tight < 1e-3 * loose


def test_exhausted_step_budget_raises():
    p = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    with pytest.raises(es.ModelError, match="step budget, max_steps=200"):
        es.mean_velocity(p, "ode", es.SwimmerConfig(cycles=64, max_steps=200, variant="paper"))


def test_constant_steps_converge_at_their_order():
    """Force actuation (L(t) feeds back); under length actuation the midpoint's rate is a function of t
    alone and Heun is the trapezoidal rule of a periodic function: spectral, not second order."""
    p = es.SwimmerParams(0.1, 6.0, es.Sinusoid(2.0))
    reference = float(
        es.mean_velocity(p, "ode", es.SwimmerConfig(solver="dopri8", rtol=1e-13, atol=1e-16, variant="paper"))
    )
    steps = np.array([64, 128, 256])
    errors = [
        abs(
            float(
                es.mean_velocity(
                    p,
                    "ode",
                    es.SwimmerConfig(solver="heun", step="constant", steps_per_cycle=int(n), variant="paper"),
                )
            )
            / reference
            - 1
        )
        for n in steps
    ]
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert abs(slope + 2) < 0.2, slope  # Heun: second order


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_the_expansion_warns_long_before_bs_mobility_changes_sign(variant):
    """B's mobility 1 + U_2 (eps f)^2 vanishes at eps f = (-1/U_2)^(1/2) (3.5 or 3.2): nonsense the user must
    be told about well before. The warning starts where (eps f)^4 exceeds EXPANSION_WARN, eps f = 0.316."""
    import warnings

    from elastoswim._validate import EXPANSION_WARN

    onset = EXPANSION_WARN ** (1 / 4)
    with warnings.catch_warnings():
        warnings.simplefilter("error", es.ExpansionWarning)
        es.sphere_velocity(1.0, 0.99 * onset, variant=variant)
    with pytest.warns(es.ExpansionWarning, match=r"~1\.0e-02 relative"):
        es.sphere_velocity(1.0, 1.001 * onset, variant=variant)
    flip = (-1 / float(es.constants.VARIANTS[variant].velocity2)) ** 0.5
    assert flip > 10 * onset


def test_far_field_model_warns_where_the_first_reflection_is_off():
    with pytest.warns(es.FirstReflectionWarning, match="exact two-sphere value"):
        es.mean_velocity(
            es.SwimmerParams(0.1, 3.5, es.Sinusoid(20.0)), "closed", config=es.SwimmerConfig(variant="paper")
        )


@pytest.mark.parametrize(
    "solver",
    ["tsit5", "heun", *(pytest.param(s, marks=pytest.mark.slow) for s in ("dopri5", "dopri8"))],  # 10 s each
)
def test_constant_steps_march_the_solvers_own_tableau(solver):
    """The end state of the lean constant-step loop (dynamics._march) equals diffrax's own diffeqsolve
    with ConstantStepSize and the same solver, to round-off."""
    import diffrax
    import jax.numpy as jnp

    from elastoswim import dynamics

    p = es.SwimmerParams(0.1, 6.0, es.Sinusoid(2.0))
    # length actuation (a Newton solve in every stage) once: the loop is the same
    for actuation in ("force", "length") if solver == "tsit5" else ("force",):
        config = es.SwimmerConfig(
            variant="consistent",
            actuation=actuation,
            solver=solver,
            step="constant",
            steps_per_cycle=24,
            cycles=2,
        )
        problem = (
            dynamics._scaled_rhs(p, config),
            jnp.zeros(2),
            lambda state: p.L + state[1] * p.forcing.period,
            config,
        )
        lean = dynamics.final_state(*problem)
        through_diffrax = dynamics._integrate(*problem, diffrax.SaveAt(t1=True))[-1]
        np.testing.assert_allclose(lean, through_diffrax, rtol=1e-12, atol=1e-15)


def test_constant_steps_stop_at_contact():
    """A stroke into contact raises under constant steps as under adaptive ones (checked every step)."""
    p = es.SwimmerParams(0.1, 2.5, es.Sinusoid(1.0))
    with pytest.raises(es.ModelError, match="contact"):
        es.mean_velocity(p, "ode", es.SwimmerConfig(step="constant", steps_per_cycle=32, variant="paper"))
