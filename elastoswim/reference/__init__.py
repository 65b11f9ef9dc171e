"""Full-order finite-element reference for the elastic two-sphere swimmer (scikit-fem + gmsh).

Axisymmetric, quasi-static (``dynamic``: linearised and time-dependent, B alone stepped in time and the pair in
the frequency domain, judges the finite-frequency model): Stokes flow (Taylor-Hood P2/P1) outside rigid sphere A and incompressible
neo-Hookean sphere B (mixed u/q Taylor-Hood, total Lagrangian, exact Newton tangent), coupled through
the consistent nodal forces on B's deformed surface and a fixed point on B's shape. Package units
(``docs/physics.md``); the formulation, its discretisation, accuracy and cost: ``docs/reference.md``.
Needs the ``reference`` extra (scikit-fem, gmsh, scipy); imports no JAX.
"""

from ._checks import ConvergenceError as ConvergenceError
from .cycle import EvenPart as EvenPart
from .cycle import MeanVelocity as MeanVelocity
from .cycle import MeanVelocityTable as MeanVelocityTable
from .cycle import OddFit as OddFit
from .cycle import even_part as even_part
from .cycle import fit_odd_part as fit_odd_part
from .cycle import mean_velocity as mean_velocity
from .cycle import mean_velocity_table as mean_velocity_table
from .dynamic import DynamicPair as DynamicPair
from .dynamic import DynamicSphere as DynamicSphere
from .dynamic import frequency_response as frequency_response
from .dynamic import step_response as step_response
from .pair import PairModel as PairModel
from .pair import PairSolution as PairSolution
from .pair import Residuals as Residuals
from .pair import default_r_out as default_r_out
from .pair import solve_pair as solve_pair
from .pair import solve_single as solve_single
