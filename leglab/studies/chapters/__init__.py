"""The sections of ``leglab reproduce``, one module per chapter: each runs its studies, draws its figures and builds
its claims (:mod:`leglab.studies.scoring`).  Claim families are plain functions of model results so that a test can
feed them a deliberately wrong input."""
