"""Options for CasADi's JIT compilation, shared by the load routes.

The generated C files and shared objects go to a private temporary directory (removed at
interpreter exit), never to the working directory.
"""

from __future__ import annotations

import atexit
import contextlib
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


THREADS_ENV = "LIMSTAB_THREADS"
"""Environment variable: the thread count of the mapped evaluations (:func:`cores`). The
local worker processes of the Monte Carlo and the impact study set it to 1: the processes
already fill the cores, and a map on every core in each would oversubscribe them."""


def cores() -> int:
    """The thread count of the mapped evaluations (``Function.map(n, "thread", cores())``):
    ``$LIMSTAB_THREADS`` if set, else the cores this process may run on (its CPU affinity,
    else the machine's count)."""
    v = os.environ.get(THREADS_ENV, "")
    if v.isdigit() and int(v) > 0:
        return int(v)
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1  # pragma: no cover - no affinity on this platform


def bound_call(fn, *fixed):
    """``g(x) -> fn(x, *fixed)[0]`` as a dense NumPy array of the output's shape, evaluated
    through CasADi's copy-free buffer interface (``Function.buffer``): the fixed inputs are
    bound once, and a call costs about a microsecond where ``fn(x, *fixed)`` converts every
    input to a DM (50-100 us). Used by the integrators, which call their right-hand side
    thousands of times with the same parameters. Falls back to the plain call if an input
    is not dense or ``fn`` has no buffer interface. ``g`` returns a new array each call."""
    import numpy as np

    shape = fn.size_out(0)
    if not all(fn.sparsity_in(i).is_dense() for i in range(fn.n_in())) or \
            not hasattr(fn, "buffer"):  # pragma: no cover - CasADi < 3.6
        return lambda x: np.array(fn(x, *fixed)).reshape(shape)
    buf, trigger = fn.buffer()
    x_in = np.zeros(fn.nnz_in(0))
    bound = [np.array(np.asarray(v, float).ravel(order="F")) for v in fixed]
    if [b.size for b in bound] != [fn.nnz_in(i) for i in range(1, fn.n_in())]:
        raise ValueError(f"bound_call: the inputs of {fn.name()} have sizes "
                         f"{[fn.nnz_in(i) for i in range(1, fn.n_in())]}, got "
                         f"{[b.size for b in bound]}")
    out = np.zeros(fn.nnz_out(0))
    buf.set_arg(0, memoryview(x_in))
    for i, b in enumerate(bound, 1):
        buf.set_arg(i, memoryview(b))
    buf.set_res(0, memoryview(out))
    for i in range(1, fn.n_out()):
        buf.set_res(i, memoryview(np.zeros(fn.nnz_out(i))))
    sp = fn.sparsity_out(0)
    rows, cols = (np.asarray(v, int) for v in sp.get_triplet())
    keep = (buf, bound, x_in, out)  # the buffer points into these arrays

    def call(x):
        x_in[:] = np.asarray(x, float).ravel(order="F")
        trigger()
        if sp.is_dense():
            return out.reshape(shape, order="F").copy()
        dense = np.zeros(shape)
        dense[rows, cols] = out
        return dense

    call.keep = keep
    return call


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


class Bundle:
    """Several Functions compiled into one library (:func:`compiled_by_key`), e.g. an NLP's
    objective, constraints and their derivatives: ``name`` (the library's, the key's first
    entry) and ``functions``; the library gives one external per Function, in this order
    and under their own names (:attr:`names`)."""

    def __init__(self, name: str, functions):
        self._name, self.functions = name, tuple(functions)

    def name(self) -> str:
        return self._name

    @property
    def names(self) -> tuple:
        return tuple(f.name() for f in self.functions)


def _generate(fn, tmp: str) -> str:
    """Write the C code of ``fn`` (a Function or a :class:`Bundle`) into the directory
    ``tmp``; return the file's path."""
    import casadi as ca

    cwd = os.getcwd()
    try:
        os.chdir(tmp)
        if isinstance(fn, Bundle):
            cg = ca.CodeGenerator(f"{fn.name()}.c", {"with_header": False})
            for f in fn.functions:
                cg.add(f)
            src = cg.generate()
        else:
            src = fn.generate(f"{fn.name()}.c", {"with_header": False})
    finally:
        os.chdir(cwd)
    return os.path.join(tmp, src)


def _exported(fn):
    """The name(s) to load from ``fn``'s library: its name, or a Bundle's names."""
    return fn.names if isinstance(fn, Bundle) else fn.name()


def _code_library_path(fn, tmp: str, opt: str):
    """``(source, code library)``: ``fn``'s C code generated into ``tmp`` and the path of its
    content-addressed library in the cache (a hash of the code, the CasADi version and the
    flags); ``(None, None)`` if the code is larger than :data:`MAX_CODE_BYTES`. The one
    place of this rule, for the compile now (:func:`_code_library`) and the one in the
    background (:func:`_compile_later`)."""
    import hashlib

    import casadi as ca

    src = _generate(fn, tmp)
    if os.path.getsize(src) > MAX_CODE_BYTES:
        return None, None
    with open(src) as fh:
        code = fh.read()
    digest = hashlib.sha256((code + ca.__version__ + opt + " ".join(COMPILE_FLAGS[1:])
                             ).encode()).hexdigest()[:24]
    return src, os.path.join(cache_dir(), f"{fn.name()}_{digest}.so")


def _compile_to(src: str, lib: str, opt: str, compiler: str) -> bool:
    """Compile ``src`` into the shared library ``lib`` (temporary name, then rename), and
    note it in the cache's ``compile.log``."""
    import subprocess
    import time

    try:
        os.makedirs(os.path.dirname(lib), exist_ok=True)
        part = f"{lib}.{os.getpid()}.part"
        t0 = time.perf_counter()
        subprocess.run([compiler, opt, *COMPILE_FLAGS[1:], src, "-o", part, "-lm"],
                       check=True, capture_output=True)
        os.replace(part, lib)
        with contextlib.suppress(OSError), open(os.path.join(cache_dir(), COMPILE_LOG),
                                                "a") as log:
            log.write(f"{os.path.basename(lib)} {opt} {time.perf_counter() - t0:.1f} s "
                      f"pid {os.getpid()}\n")
        return True
    except (OSError, subprocess.CalledProcessError):
        return False


COMPILE_LOG = "compile.log"
"""One line per library compiled into the cache (name, flags, seconds, process)."""


@contextlib.contextmanager
def _lock(path: str):
    """An exclusive lock on ``path + ".lock"`` (``fcntl.flock``; held until the block
    ends, released by the OS if the process dies): processes that need the same library at
    the same time compile it once, the others wait and load it. No lock where ``fcntl`` is
    missing (then they may both compile; the rename keeps each file whole)."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        yield
        return
    try:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        fh = open(path + ".lock", "a")
    except OSError:  # pragma: no cover - an unwritable cache: compile unlocked
        yield
        return
    with fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _load(name, lib: str):
    """``casadi.external(name, lib)`` (a tuple of them for a tuple of names), or None (and
    the file removed) if the library does not load: a truncated or corrupt cache entry is
    rebuilt, not a crash."""
    import casadi as ca

    try:
        if isinstance(name, tuple):
            return tuple(ca.external(n, lib) for n in name)
        return ca.external(name, lib)
    except RuntimeError:
        with contextlib.suppress(OSError):
            os.remove(lib)
        return None


_TOO_BIG: set = set()


def _code_too_big(fn) -> bool:
    """True if :func:`_code_library` just declined ``fn`` for its size."""
    return id(fn) in _TOO_BIG


def _usable(name: str, lib: str) -> bool:
    """True if ``lib`` exists and loads (a corrupt file is removed: :func:`_load`)."""
    if not os.path.exists(lib):
        return False
    if lib not in _LOADED:
        f = _load(name, lib)
        if f is None:
            return False
        _LOADED[lib] = f
    return True


def _code_library(fn, opt: str, compiler: str) -> str | None:
    """The cached library of ``fn``'s generated C code (compiled if no library has this
    code yet, :func:`_code_library_path`); None if no compiler works or the code is too
    big."""
    with tempfile.TemporaryDirectory(prefix="limstab_gen_") as tmp:
        src, lib = _code_library_path(fn, tmp, opt)
        if lib is None:
            _TOO_BIG.add(id(fn))
            return None
        if not _usable(_exported(fn), lib):
            with _lock(lib):  # compiled once across processes
                if not _usable(_exported(fn), lib) and not _compile_to(src, lib, opt, compiler):
                    return None
    return lib


def compiled(fn, compiler: str = "gcc", opt: str = "-O3"):
    """``fn`` (a casadi.Function) as a compiled shared library, cached on disk between runs.

    The C code is generated (``Function.generate``), hashed with the CasADi version and the
    flags, and compiled once per hash with ``gcc`` at optimization ``opt`` (``-O1`` halves the
    compile time of the large derivative Functions for ~15 % slower code); later runs (and
    later calls in this run) load the library (``casadi.external``) without compiling. The
    library is written to a temporary name and renamed, so a concurrent or interrupted run
    never sees half a file. The compiled Function evaluates only (no derivatives): use it
    where the integrator needs values. Falls back to ``fn`` itself (the virtual machine) if
    no compiler works. :func:`compiled_by_key` also skips building the graph.
    """

    hit = _BY_FUNCTION.get((id(fn), opt, cache_dir()))
    if hit is not None and hit[0] is fn:
        return hit[1]
    lib = _code_library(fn, opt, compiler)
    if lib is None:
        return fn
    if lib not in _LOADED:  # loaded by _usable, unless another process just compiled it
        f = _load(_exported(fn), lib)
        _LOADED[lib] = fn if f is None else f
    _BY_FUNCTION[(id(fn), opt, cache_dir())] = (fn, _LOADED[lib])  # keeps fn alive: its id stays unique
    return _LOADED[lib]


def source_digest() -> str:
    """A hash of the source of the ``models`` package, the CasADi version and the compile
    flags: every Function built by ``models`` is a deterministic function of these and of its
    build key, so a library cached under this digest is the library of that Function."""
    if not _SOURCE:
        import hashlib

        import casadi as ca

        h = hashlib.sha256(ca.__version__.encode() + " ".join(COMPILE_FLAGS).encode())
        root = os.path.dirname(os.path.abspath(__file__))
        for dirpath, dirnames, filenames in sorted(os.walk(root)):
            dirnames.sort()
            for fname in sorted(filenames):
                if fname.endswith(".py"):
                    with open(os.path.join(dirpath, fname), "rb") as fh:
                        h.update(fname.encode() + fh.read())
        _SOURCE.append(h.hexdigest())
    return _SOURCE[0]


_SOURCE: list = []


MAX_CODE_BYTES = 20_000_000
"""Generated C code larger than this stays in CasADi's virtual machine: gcc needed minutes and
5 GB for the 49 MB Jacobian of a finned body's layered loads."""


def compiled_by_key(key: tuple, build, compiler: str = "gcc", opt: str = "-O3",
                    background: bool = False, exports: tuple | None = None):
    """The compiled library of the Function that ``build()`` returns, looked up by ``key``
    without building the graph when the library is cached.

    ``key`` is a tuple of plain values (``repr`` stable across runs) that, with
    :func:`source_digest`, determines the Function: its name first, then e.g. the body
    family, structure, friction model and resolution. On a miss ``build()`` is called and
    its C code generated; a library of the same code (:func:`compiled`'s cache) is reused,
    so an edit of ``models/`` that leaves the generated code unchanged costs a graph build,
    not a compile; new code is compiled. With no working compiler the Function itself
    (virtual machine) is returned.

    ``background``: on a miss, return the Function itself (this run evaluates it in the
    virtual machine) and compile its library in a detached process for the next runs
    (:func:`background_compiles`; used where one run needs a handful of evaluations and
    waiting for gcc would cost more than it saves, e.g. the linear analysis).

    ``exports``: ``build()`` returns a :class:`Bundle` of Functions with these names; the
    result is then a tuple of them (compiled externals, or the Bundle's own Functions).
    """
    out = _compiled_by_key(key, build, compiler, opt, background, exports)
    return out.functions if isinstance(out, Bundle) else out


def _compiled_by_key(key, build, compiler, opt, background, exports):
    """:func:`compiled_by_key`, returning a Bundle itself where it is not compiled."""
    name = str(key[0])
    what = tuple(exports) if exports else name
    lib, too_big = _key_paths(key, opt)
    memo = ("key", lib)  # per cache directory: a process may switch $LIMSTAB_CACHE
    if memo in _LOADED:
        return _LOADED[memo]
    if os.path.exists(too_big):
        _LOADED[memo] = fn = build()
        return fn
    f = cached_by_key(key, opt, exports)
    if f is not None:
        return f
    if lib in _PENDING:  # compiling in the background: the virtual machine meanwhile
        return _PENDING[lib]
    # a miss (new key, the models source changed, or a corrupt entry): build the graph and
    # reuse the library of identical generated code if there is one; compile only new code
    fn = build()
    if fn.name() != name or (exports and _exported(fn) != tuple(exports)):
        raise ValueError(f"compiled_by_key: the Function is named {_exported(fn)!r}, "
                         f"the key says {name!r} ({exports})")
    if background:
        if not background_compiles():  # not remembered: a later call may compile it
            return fn
        _compile_later(fn, lib, opt, compiler, too_big)
        if os.path.exists(lib):  # the same code was compiled under another key: linked
            f = _load(what, lib)
            if f is not None:
                _LOADED[memo] = f
                return f
        _PENDING[lib] = fn  # a later call loads the library once it is there
        return fn
    code_lib = _code_library(fn, opt, compiler)
    if code_lib is None:  # no compiler, or too much code: the virtual machine
        _LOADED[memo] = fn
        if _code_too_big(fn):
            _TOO_BIG.discard(id(fn))
            _mark_too_big(too_big)
        return fn
    try:
        part = f"{lib}.{os.getpid()}.part"
        shutil.copyfile(code_lib, part)
        os.replace(part, lib)
    except OSError:
        lib = code_lib
    f = _load(what, lib)
    _LOADED[memo] = fn if f is None else f
    return _LOADED[memo]


_PENDING: dict = {}
"""Key library path (in its cache directory) -> the Function evaluated in the virtual
machine while that library compiles in the background (or could not be compiled)."""


def _key_paths(key: tuple, opt: str) -> tuple:
    """``(library, too-big marker)`` of a key in the cache (:func:`compiled_by_key`); the
    library's name holds a hash of the key, the models source and ``opt``."""
    import hashlib

    digest = hashlib.sha256((repr(key) + source_digest() + opt).encode()).hexdigest()[:24]
    lib = os.path.join(cache_dir(), f"{key[0]}_k{digest}.so")
    return lib, lib[:-3] + ".vm"


def cached_by_key(key: tuple, opt: str = "-O3", exports: tuple | None = None):
    """The compiled library of ``key`` at ``opt`` if the cache has one that loads, else None
    (nothing is built or compiled); ``exports``: a Bundle's names (:func:`compiled_by_key`)."""
    lib, _ = _key_paths(key, opt)
    memo = ("key", lib)
    if memo in _LOADED:
        return _LOADED[memo]
    if os.path.exists(lib):
        f = _load(tuple(exports) if exports else str(key[0]), lib)
        if f is not None:
            _LOADED[memo] = f
            return f
    return None


def compiled_upgraded(key: tuple, build, now: str = "-O0", later: str = "-O1"):
    """The compiled library of ``key`` at optimization ``later`` if the cache has it; else the
    one at ``now`` (compiled at once if missing: cheaper to compile, slower to run), and the
    ``later`` one is compiled in the background for the next runs (:func:`compiled_by_key`
    with ``background``; :func:`background_compiles`). For the integrators' Functions: the
    large Jacobians called a few dozen times a run (``-O0`` now, ``-O1`` later: gcc 4x
    faster, the code 1.6-5x slower) and the simulation's right-hand side (``-O1`` now,
    ``-O3`` later)."""
    f = cached_by_key(key, later)
    if f is not None:
        return f
    graph = []

    def once():
        if not graph:
            graph.append(build())
        return graph[0]

    f = compiled_by_key(key, once, opt=now)
    if background_compiles():
        compiled_by_key(key, once, opt=later, background=True)
    return f


def _mark_too_big(marker: str) -> None:
    """Write the marker file that keeps a Function with too much code in the virtual
    machine (no generate-and-measure on later runs)."""
    with contextlib.suppress(OSError):
        os.makedirs(cache_dir(), exist_ok=True)
        open(marker, "w").close()


BACKGROUND_ENV = "LIMSTAB_BACKGROUND_COMPILE"
"""Environment variable: ``0`` switches background compiles off (those Functions then stay
in the virtual machine). The test suite sets it, so that a test run does not start a compile
for every random body it analyses; the tests of the background route set it back."""


def background_compiles() -> bool:
    """True unless ``$LIMSTAB_BACKGROUND_COMPILE`` is ``0``."""
    return os.environ.get(BACKGROUND_ENV, "1") != "0"


def _compile_later(fn, lib: str, opt: str, compiler: str, too_big: str) -> bool:
    """Start the compile of ``fn`` into the key library ``lib`` in a detached process, unless
    another process is compiling the same code (its lock is held) or the code is too big
    (then the marker ``too_big`` is written). The process compiles the generated code into
    the content-addressed library (temporary name, rename), copies it to ``lib`` the same
    way and notes it in the cache's log; it inherits the code library's lock, which is
    released when it exits. Returns True if a compile was started."""
    import subprocess
    import sys

    d = cache_dir()
    if shutil.which(compiler) is None:
        return False
    try:
        os.makedirs(d, exist_ok=True)
        with tempfile.TemporaryDirectory(prefix="limstab_gen_") as tmp:
            gen, code_lib = _code_library_path(fn, tmp, opt)
            if code_lib is None:
                _mark_too_big(too_big)
                return False
            if _usable(_exported(fn), code_lib):  # the same code is compiled: link the key
                part = f"{lib}.{os.getpid()}.part"
                shutil.copyfile(code_lib, part)
                os.replace(part, lib)
                return False
            lock = _try_lock(code_lib)
            if lock is None:  # another process compiles it now
                return False
            src = f"{code_lib}.{os.getpid()}.c.part"
            shutil.copyfile(gen, src)
    except OSError:
        return False
    cmd = [sys.executable, "-c", _BACKGROUND_SCRIPT, compiler, opt, " ".join(COMPILE_FLAGS[1:]),
           src, code_lib, lib, d]
    with lock:
        try:
            subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, pass_fds=(lock.fileno(),),
                             start_new_session=True)
        except OSError:  # pragma: no cover - cannot start a process
            with contextlib.suppress(OSError):
                os.remove(src)
            return False
    return True  # the child holds the lock (the same open file) until it exits


BACKGROUND_LOCK = "background.lock"
"""The lock that lets one background compile run at a time per cache (the others wait)."""

_BACKGROUND_SCRIPT = """
import contextlib, fcntl, os, subprocess, sys, time
compiler, opt, flags, src, code_lib, lib, d = sys.argv[1:8]
os.nice(10)
with open(os.path.join(d, "background.lock"), "a") as one_at_a_time:
    fcntl.flock(one_at_a_time, fcntl.LOCK_EX)
    t0 = time.perf_counter()
    part, key_part = f"{code_lib}.{os.getpid()}.part", f"{lib}.{os.getpid()}.part"
    try:
        ok = subprocess.run([compiler, "-x", "c", opt, *flags.split(), src, "-o", part, "-lm"],
                            capture_output=True).returncode == 0
        if ok:
            os.replace(part, code_lib)
            with open(code_lib, "rb") as a, open(key_part, "wb") as b:
                b.write(a.read())
            os.replace(key_part, lib)
            with open(os.path.join(d, "compile.log"), "a") as log:
                log.write(f"{os.path.basename(code_lib)} {opt} "
                          f"{time.perf_counter() - t0:.1f} s background pid {os.getpid()}\\n")
    finally:
        for f in (src, part, key_part):
            with contextlib.suppress(OSError):
                os.remove(f)
"""
"""The detached compile of :func:`_compile_later`, at low priority (``nice 10``) and one at a
time (:data:`BACKGROUND_LOCK`): gcc, then the content-addressed library and its key copy,
each written to a temporary name and renamed, and a line in the log."""


def _try_lock(path: str):
    """The open lock file of ``path`` (``path + ".lock"``) with an exclusive ``flock``
    taken without waiting, or None if another process holds it (or there is no ``fcntl``)."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        return None
    fh = open(path + ".lock", "a")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.close()
        return None
    return fh


def cache_info() -> dict:
    """The compiled-code cache: ``path``, ``libraries`` (count), ``bytes`` (total size of its
    files), ``compiles`` (lines of :data:`COMPILE_LOG`)."""
    d = cache_dir()
    names = os.listdir(d) if os.path.isdir(d) else []
    size = sum(os.path.getsize(os.path.join(d, n)) for n in names
               if os.path.isfile(os.path.join(d, n)))
    compiles = 0
    if COMPILE_LOG in names:
        with open(os.path.join(d, COMPILE_LOG)) as fh:
            compiles = sum(1 for _ in fh)
    return {"path": d, "libraries": sum(n.endswith(".so") for n in names), "bytes": size,
            "compiles": compiles}


CACHE_SUFFIXES = (".so", ".vm", ".lock", ".part", COMPILE_LOG)  # with BACKGROUND_LOCK


def cache_clear() -> int:
    """Remove the cache's files (libraries, markers, locks, the log; nothing else); returns
    how many were removed."""
    d = cache_dir()
    if not os.path.isdir(d):
        return 0
    n = 0
    for name in os.listdir(d):
        if name.endswith(CACHE_SUFFIXES) or ".part" in name:
            with contextlib.suppress(OSError):
                os.remove(os.path.join(d, name))
                n += 1
    return n
