"""elastoswim: a differentiable reduced-order model of an elastic two-sphere swimmer in Stokes flow.

Closed-form asymptotic fields of one neo-Hookean sphere driven by a body force (Nasouri, Khot &
Elfring), in two variants: ``"paper"`` (as published, printed slips mended) and ``"consistent"``
(the corrections of our own checks). Everything is float64 JAX, and works under jit/vmap/grad.
"""

from . import constants as constants
from . import materials as materials
from . import rigid_pair as rigid_pair
from ._validate import DriftWarning as DriftWarning
from ._validate import ExpansionWarning as ExpansionWarning
from ._validate import FirstReflectionWarning as FirstReflectionWarning
from ._validate import Float64Required as Float64Required
from ._validate import FrequencyWarning as FrequencyWarning
from ._validate import ModelError as ModelError
from ._validate import ModelWarning as ModelWarning
from ._validate import ResolutionWarning as ResolutionWarning
from .choose import MethodChoice as MethodChoice
from .choose import choose_for_grid as choose_for_grid
from .choose import choose_method as choose_method
from .couplings import sphere_velocities as sphere_velocities
from .cycle import MeanRates as MeanRates
from .cycle import mean_rates as mean_rates
from .cycle import mean_velocity as mean_velocity
from .cycle import mean_velocity_grad as mean_velocity_grad
from .design import Constraints as Constraints
from .design import DesignResult as DesignResult
from .design import optimise_forcing as optimise_forcing
from .design import stroke_at_power as stroke_at_power
from .dynamics import Trajectory as Trajectory
from .dynamics import simulate as simulate
from .faxen import faxen as faxen
from .faxen import faxen_deformed as faxen_deformed
from .faxen import faxen_paper_elastic as faxen_paper_elastic
from .faxen import faxen_rigid as faxen_rigid
from .faxen import laplacian as laplacian
from .fields import fluid_pressure as fluid_pressure
from .fields import fluid_pressure_term as fluid_pressure_term
from .fields import fluid_velocity as fluid_velocity
from .fields import fluid_velocity_term as fluid_velocity_term
from .fields import solid_displacement as solid_displacement
from .fields import solid_displacement_term as solid_displacement_term
from .fields import solid_pressure as solid_pressure
from .fields import solid_pressure_term as solid_pressure_term
from .fields import surface_radius as surface_radius
from .fields import surface_shape_term as surface_shape_term
from .forcing import AbstractForcing as AbstractForcing
from .forcing import Fourier as Fourier
from .forcing import Negated as Negated
from .forcing import Periodic as Periodic
from .forcing import Sinusoid as Sinusoid
from .materials import Material as Material
from .materials import NeoHookean as NeoHookean
from .materials import Rigid as Rigid
from .methods import METHODS as METHODS
from .params import SWIMMER_VARIANTS as SWIMMER_VARIANTS
from .params import SwimmerConfig as SwimmerConfig
from .params import SwimmerParams as SwimmerParams
from .scene import LINK_KINDS as LINK_KINDS
from .scene import Scene as Scene
from .scene import SceneMeans as SceneMeans
from .scene import SceneParams as SceneParams
from .scene import SceneTrajectory as SceneTrajectory
from .scene import Spring as Spring
from .scene import arm_stroke as arm_stroke
from .scene import as_swimmer as as_swimmer
from .scene import scene_mean_velocity as scene_mean_velocity
from .scene import scene_means as scene_means
from .scene import scene_methods as scene_methods
from .scene import simulate_scene as simulate_scene
from .sphere import aspect_ratio as aspect_ratio
from .sphere import sphere_velocity as sphere_velocity
from .sweep import grid_params as grid_params
from .sweep import sweep as sweep
from .sweep import sweep_mean_velocity as sweep_mean_velocity

__version__ = "0.1.0"
VARIANTS = tuple(constants.VARIANTS)  # of the fields; the swimmer has SWIMMER_VARIANTS

__all__ = [
    "LINK_KINDS",
    "METHODS",
    "SWIMMER_VARIANTS",
    "VARIANTS",
    "AbstractForcing",
    "Constraints",
    "DesignResult",
    "DriftWarning",
    "ExpansionWarning",
    "FirstReflectionWarning",
    "Float64Required",
    "Fourier",
    "FrequencyWarning",
    "Material",
    "MeanRates",
    "MethodChoice",
    "ModelError",
    "ModelWarning",
    "Negated",
    "NeoHookean",
    "Periodic",
    "ResolutionWarning",
    "Rigid",
    "Scene",
    "SceneMeans",
    "SceneParams",
    "SceneTrajectory",
    "Sinusoid",
    "Spring",
    "SwimmerConfig",
    "SwimmerParams",
    "Trajectory",
    "__version__",
    "arm_stroke",
    "as_swimmer",
    "aspect_ratio",
    "choose_for_grid",
    "choose_method",
    "constants",
    "faxen",
    "faxen_deformed",
    "faxen_paper_elastic",
    "faxen_rigid",
    "fluid_pressure",
    "fluid_pressure_term",
    "fluid_velocity",
    "fluid_velocity_term",
    "grid_params",
    "laplacian",
    "materials",
    "mean_rates",
    "mean_velocity",
    "mean_velocity_grad",
    "optimise_forcing",
    "rigid_pair",
    "scene_mean_velocity",
    "scene_means",
    "scene_methods",
    "simulate",
    "simulate_scene",
    "solid_displacement",
    "solid_displacement_term",
    "solid_pressure",
    "solid_pressure_term",
    "sphere_velocities",
    "sphere_velocity",
    "stroke_at_power",
    "surface_radius",
    "surface_shape_term",
    "sweep",
    "sweep_mean_velocity",
]
