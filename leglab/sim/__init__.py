"""The MuJoCo glue: callbacks installed only while leglab steps (``engine``, ``native``), the kernels they apply
(``passive``), MJCF loading with parameters applied (``mjcf``), recording (``recording``).
"""
