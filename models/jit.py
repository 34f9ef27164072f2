"""Options for CasADi's JIT compilation, shared by the load routes.

The generated C files and shared objects go to a private temporary directory (removed at
interpreter exit), never to the working directory.
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile

JIT_OPTIONS = {"jit": True, "compiler": "shell", "jit_name": "limstab_jit",
               "jit_cleanup": False,
               "jit_options": {"flags": ["-O3", "-march=native"], "verbose": False,
                               "cleanup": False}}
"""CasADi options of the JIT route (tested with CasADi 3.8 and gcc 12). The generated C file
and the shared object go to a private temporary directory (removed at interpreter exit), not
to the working directory; this module deletes it (CasADi's own clean-up is switched off, as
it would run after the directory is gone)."""
_JIT_DIR: list = []


def _cleanup_jit_dir(d: str) -> None:
    """At exit: remove the JIT directory (the loaded shared objects stay mapped)."""
    shutil.rmtree(d, ignore_errors=True)


def jit_options() -> dict:
    """:data:`JIT_OPTIONS` with the compiler's ``directory`` set to a private temp dir."""
    if not _JIT_DIR:
        d = tempfile.mkdtemp(prefix="limstab_jit_")
        atexit.register(_cleanup_jit_dir, d)
        _JIT_DIR.append(d)
    opts = dict(JIT_OPTIONS)
    opts["jit_options"] = dict(JIT_OPTIONS["jit_options"], directory=_JIT_DIR[0] + os.sep)
    return opts


# -- compiled Functions cached on disk between runs ----------------------------------------------

COMPILE_FLAGS = ("-O3", "-fPIC", "-shared")
"""gcc flags of :func:`compiled` (no ``-march=native``: a cached library may be reused on
another machine sharing the cache directory)."""
_LOADED: dict = {}
_BY_FUNCTION: dict = {}


def cache_dir() -> str:
    """Directory of the compiled-code cache: ``$LIMSTAB_CACHE``, else
    ``$XDG_CACHE_HOME/limstab`` or ``~/.cache/limstab``."""
    d = os.environ.get("LIMSTAB_CACHE")
    if not d:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        d = os.path.join(base, "limstab")
    return d


def compiled(fn, compiler: str = "gcc", opt: str = "-O3"):
    """``fn`` (a casadi.Function) as a compiled shared library, cached on disk between runs.

    The C code is generated (``Function.generate``), hashed with the CasADi version and the
    flags, and compiled once per hash with ``gcc`` at optimization ``opt`` (``-O1`` halves the
    compile time of the large derivative Functions for ~15 % slower code); later runs (and later calls in this
    run) load the library (``casadi.external``) without compiling. The library is written to
    a temporary name and renamed, so a concurrent or interrupted run never sees half a file.
    The compiled Function evaluates only (no derivatives): use it where the integrator needs
    values. Falls back to ``fn`` itself (the virtual machine) if no compiler works.
    """
    import hashlib
    import subprocess

    import casadi as ca

    hit = _BY_FUNCTION.get((id(fn), opt))
    if hit is not None and hit[0] is fn:
        return hit[1]

    with tempfile.TemporaryDirectory(prefix="limstab_gen_") as tmp:
        cwd = os.getcwd()
        try:
            os.chdir(tmp)
            src = fn.generate(f"{fn.name()}.c", {"with_header": False})
        finally:
            os.chdir(cwd)
        code = open(os.path.join(tmp, src)).read()
        flags = (opt, *COMPILE_FLAGS[1:])
        digest = hashlib.sha256((code + ca.__version__ + " ".join(flags)).encode()
                                ).hexdigest()[:24]
        if digest in _LOADED:
            _BY_FUNCTION[(id(fn), opt)] = (fn, _LOADED[digest])
            return _LOADED[digest]
        d = cache_dir()
        lib = os.path.join(d, f"{fn.name()}_{digest}.so")
        if not os.path.exists(lib):
            try:
                os.makedirs(d, exist_ok=True)
                part = f"{lib}.{os.getpid()}.part"
                subprocess.run([compiler, *flags, os.path.join(tmp, src), "-o", part,
                                "-lm"], check=True, capture_output=True)
                os.replace(part, lib)
            except (OSError, subprocess.CalledProcessError):
                return fn
    ext = ca.external(fn.name(), lib)
    _LOADED[digest] = ext
    _BY_FUNCTION[(id(fn), opt)] = (fn, ext)  # keeps fn alive, so its id is not reused
    return ext
