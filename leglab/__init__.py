"""leglab: spring-like legs in MuJoCo -- the compliant-tendon Hill muscle of Van Soest & Bobbert and the model
hierarchy of Seyfarth (2000), *Elastically operating legs -- strategies and construction principles*.

Subpackages, along the data flow (parameters -> model -> simulation -> result -> analysis -> outputs):

- :mod:`leglab.util` -- argument checks, atomic files, signal handling, executors (no physics).
- :mod:`leglab.physics` -- the force laws and published parameters: Hill MTC (VSB), contact laws, MTC geometry,
  stimulation, touch-down fibre state, take-off and flight formulas, GRF peak definition.  A new muscle or contact
  law goes here.
- :mod:`leglab.sim` -- the MuJoCo glue: callbacks (Python and native), MJCF loading, recording, the passive-force
  kernels.
- :mod:`leglab.jumpers` -- the MuJoCo models (squat jumper, long jumper, two-mass) on one run base.  A new MuJoCo
  model goes here, its MJCF in ``models/``.
- :mod:`leglab.twins` -- the same models without MuJoCo (scipy chain, numba planar twin): independent checks and
  fast search.
- :mod:`leglab.analytic` -- the thesis's analytic models: spring-mass (ch. II), three-segment (ch. III),
  two-segment (ch. IV).
- :mod:`leglab.optimization` -- stimulation search (Nelder-Mead, CMA-ES) and the long jumper's batch evaluation.
- :mod:`leglab.studies` -- analyses of results and the thesis studies (time step, touch-down, ``reproduce``).
- :mod:`leglab.outputs` -- video, figures, OpenSim/CSV files.
- :mod:`leglab.tasks` -- dm_control domains and Gymnasium ids.  A new task goes here (``.py`` beside ``.xml``).
- :mod:`leglab.cli` -- the ``leglab`` command, one module per subcommand.

``leglab.results`` holds the typed result of each model family.
"""
from leglab.util import jitcache as _jitcache
from leglab.util.meta import package_version as _package_version

_jitcache.install()  # before any kernel is decorated: numba's cache goes to a per-user folder, not site-packages

__version__ = _package_version()

