"""Closed-form asymptotic fields of one elastic sphere driven by a force density f e_z."""

from .fluid import fluid_pressure as fluid_pressure
from .fluid import fluid_pressure_term as fluid_pressure_term
from .fluid import fluid_velocity as fluid_velocity
from .fluid import fluid_velocity_term as fluid_velocity_term
from .shape import surface_radius as surface_radius
from .shape import surface_shape_term as surface_shape_term
from .solid import solid_displacement as solid_displacement
from .solid import solid_displacement_term as solid_displacement_term
from .solid import solid_pressure as solid_pressure
from .solid import solid_pressure_term as solid_pressure_term
