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

Front door: :func:`load` gives the run object of a MuJoCo model (``leglab.load("longjump").run()``);
``leglab.tasks.load(domain, task)`` the dm_control environments (:data:`leglab.tasks.ALL_TASKS`), and
``import leglab.tasks.gym`` registers the Gymnasium ids ``leglab/LongJump-v0`` and ``leglab/SquatJump-v0``.
The analytic models are ``leglab.analytic.springmass.simulate``, ``threeseg.simulate`` and ``twoseg.simulate``.
"""
from leglab.util import jitcache as _jitcache
from leglab.util.meta import package_version as _package_version

_jitcache.install()  # before any kernel is decorated: numba's cache goes to a per-user folder, not site-packages

__version__ = _package_version()


#: the MuJoCo models :func:`load` builds
MODELS = ("longjump", "squatjump")


def load(name: str, **options: object):
    """The run object of a leglab MuJoCo model: ``reset()``, ``run()`` -> a typed result.

    Args:
        name: ``"longjump"`` (thesis ch. V; default stimulation: the stored global optimum) or ``"squatjump"`` (Van
            Soest & Bobbert; default inputs: the Casius reference).
        **options: ``onsets`` and fields of the model's definition (long jump:
            :class:`~leglab.physics.longjumper.LongJumper`'s ``wobbling``, ``touchdown``, ``heel``, ``flight``,
            ``timestep`` ...; squat jump: :class:`~leglab.jumpers.squatjump.SquatJumper`'s ``variant``, ``stim0``,
            ``lce0``, ``t_end``, ``timestep`` ...).

    Returns:
        A :class:`leglab.jumpers.longjump.LongJumpRun` or :class:`leglab.jumpers.squatjump.SquatJumpRun`.

    Raises:
        ValueError: an unknown name (the error lists :data:`MODELS`) or option, or a bad value.
    """
    import dataclasses
    if name not in MODELS:
        raise ValueError(f"leglab.load: name = {name!r} is unknown; expected one of {list(MODELS)}")
    from leglab.jumpers import longjump, squatjump
    definition = longjump.LongJumper if name == "longjump" else squatjump.SquatJumper
    options = dict(options)
    onsets = options.pop("onsets", None)
    valid = sorted({f.name for f in dataclasses.fields(definition)} | {"onsets"})
    unknown = sorted(set(options) - set(valid))
    if unknown:
        raise ValueError(f"leglab.load({name!r}): option {unknown[0]!r} is unknown; expected some of {valid}")
    if name == "longjump":
        jumper = longjump.LongJumper(**options)
        onsets = longjump.stored_optimum(jumper.wobbling) if onsets is None else onsets
        return longjump.LongJumpRun(jumper, longjump.check_longjump_onsets(onsets))
    jumper, ref_onsets = squatjump.reference("casius2013", **options)
    return squatjump.SquatJumpRun(jumper, ref_onsets if onsets is None else onsets)
