"""limstab.models.util: infrastructure the physics uses, no physics: the compile cache,
atomic files, lazy exports, plain data.

- :mod:`~limstab.models.util.jit`: the JIT options and the on-disk cache of compiled code.
- :mod:`~limstab.models.util.files`: atomic output files.
- :mod:`~limstab.models.util.exports`: package exports imported on first use.
- :mod:`~limstab.models.util.serialize`: results as plain, JSON-ready data.
"""
