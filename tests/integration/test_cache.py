"""The compiled-code cache is safe to share (models/util/jit.py; issue 13, scope 5).

* Two processes that need the same library at the same time compile it once (a file lock);
  both get the right values. The cache's compile log counts the compiles.
* A truncated library (an interrupted copy, a full disk) is detected when it does not load,
  removed and rebuilt: not a crash.
* ``limstab cache info`` shows the location and size; ``limstab cache clear`` empties it.
* The background route (``compiled_by_key(..., background=True)``, the linear analysis and
  the loads of the analyses): a miss returns the virtual machine's Function at once and one
  detached process compiles the library, however many processes missed together; the next
  process loads it; the compiled numbers are the virtual machine's; switched off by
  ``LIMSTAB_BACKGROUND_COMPILE=0`` (the test suite's default, tests/conftest.py).
* Two processes that miss the same key at once give one library and the same numbers
  (issue 27; its trust, checksum and prune rules: tests/unit/test_cache_trust.py).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

pytestmark = pytest.mark.slow

SCRIPT = """
import os, sys, time
import casadi as ca
from limstab.models.util import jit
x = ca.SX.sym("x", 40)
e = x
for k in range(60):  # enough code that the two compiles would overlap (about a second)
    e = ca.sin(e) * ca.cos(e + k) + x
f = ca.Function("shared_t", [x], [ca.sum1(e)])
go = sys.argv[1]
while not os.path.exists(go):
    time.sleep(0.01)
g = jit.compiled(f, opt="-O1")
print(float(g(ca.DM.ones(40))) == float(f(ca.DM.ones(40))))
"""


def _env(cache):
    return {**os.environ, "LIMSTAB_CACHE": str(cache)}


def _compiles(cache):
    log = cache / "compile.log"
    return log.read_text().splitlines() if log.exists() else []


def _race(script: str, cache, go) -> list:
    """Two processes of ``script``, released together by the file ``go``: their stdout."""
    procs = [subprocess.Popen([sys.executable, "-c", script, str(go)], env=_env(cache),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    time.sleep(1.0)  # both imported and waiting
    go.write_text("")
    outs = [p.communicate(timeout=300) for p in procs]
    assert all(p.returncode == 0 for p in procs), [o[1][-500:] for o in outs]
    return [o[0] for o in outs]


def test_two_processes_compile_a_library_once(tmp_path):
    cache, go = tmp_path / "cache", tmp_path / "go"
    outs = _race(SCRIPT, cache, go)
    assert all(o.split()[0] == "True" for o in outs)
    lines = _compiles(cache)
    assert len(lines) == 1 and lines[0].startswith("shared_t_"), lines
    assert not [n for n in os.listdir(cache) if ".part" in n]  # nothing half-written


BY_KEY = """
import os, sys, time
import casadi as ca
from limstab.models.util import jit
x = ca.SX.sym("x", 40)

def build():
    e = x
    for k in range(60):  # about a second of gcc: the two compiles would overlap
        e = ca.sin(e) * ca.cos(e + k) + x
    return ca.Function("same_key_t", [x], [ca.sum1(e)])

go = sys.argv[1]
while not os.path.exists(go):
    time.sleep(0.01)
g = jit.compiled_by_key(("same_key_t", 1), build, opt="-O1")
print(g.class_name(), repr(float(g(ca.DM.ones(40)))))
"""


def test_two_processes_compiling_the_same_key_give_one_library(tmp_path):
    """Issue 27: two processes that miss the same key at once compile it once; both load
    the one library (its sidecar matches it) and give the same number."""
    from limstab.models.util import jit

    cache, go = tmp_path / "cache", tmp_path / "go"
    (a, b) = [o.split() for o in _race(BY_KEY, cache, go)]
    assert a[0] == b[0] == "External" and a[1] == b[1], (a, b)
    assert len(_compiles(cache)) == 1, _compiles(cache)
    libs = sorted(p for p in cache.iterdir() if p.suffix == ".so")
    assert len(libs) == 2 and libs[1].name.startswith("same_key_t_k"), libs  # code, key
    assert all(jit.library_problem(str(p)) is None for p in libs)
    assert not [n for n in os.listdir(cache) if ".part" in n]


def test_a_truncated_library_is_rebuilt(tmp_path):
    cache, go = tmp_path / "cache", tmp_path / "go"
    go.write_text("")

    def run():
        return subprocess.run([sys.executable, "-c", SCRIPT, str(go)], env=_env(cache),
                              capture_output=True, text=True, timeout=300)

    assert run().stdout.split()[0] == "True"
    (lib,) = [p for p in cache.iterdir() if p.suffix == ".so"]
    with open(lib, "r+b") as fh:
        fh.truncate(100)
    r = run()
    assert r.returncode == 0 and r.stdout.split()[0] == "True", r.stderr[-500:]
    assert len(_compiles(cache)) == 2 and lib.stat().st_size > 100


def test_cache_info_and_clear(tmp_path):
    cache = tmp_path / "cache"
    cache.mkdir()
    (cache / "a_k123.so").write_bytes(b"x" * 1000)
    (cache / "b_k456.vm").write_text("")
    (cache / "compile.log").write_text("a_k123.so -O1 1.0 s pid 1\n")
    (cache / "keep.txt").write_text("not ours")

    def cli(*args):
        r = subprocess.run([sys.executable, "-m", "limstab.design.cli", "cache", *args],
                           env=_env(cache), capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        return r.stdout

    info = json.loads(cli("info", "--json"))
    assert info["path"] == str(cache) and info["libraries"] == 1 and info["compiles"] == 1
    assert info["bytes"] >= 1000
    assert str(cache) in cli("info") and "1 libraries" in cli("info")
    out = json.loads(cli("clear", "--json"))
    assert out["removed"] == 3 and out["libraries"] == 0
    assert sorted(os.listdir(cache)) == ["keep.txt"]



def test_the_process_memory_of_libraries_is_per_cache_directory(tmp_path, monkeypatch):
    """A process that switches ``$LIMSTAB_CACHE`` (a test run, a script with several caches)
    finds in the new cache only what is there: the memo of loaded keys and Functions is
    keyed by the cache's library path, not by the key alone (a CI run failed on that: a
    library loaded under an earlier test's cache hid the compile this test waited for)."""
    import casadi as ca
    from limstab.models.util import jit

    x = ca.SX.sym("x", 3)
    f = ca.Function("memo_t", [x], [ca.sum1(ca.sin(x) * x)])
    key = ("memo_t", 1)
    a, b = tmp_path / "a", tmp_path / "b"
    monkeypatch.setenv("LIMSTAB_CACHE", str(a))
    assert jit.compiled_by_key(key, lambda: f, opt="-O0").class_name() == "External"
    assert jit.cached_by_key(key, "-O0") is not None
    assert jit.compiled(f, opt="-O0").class_name() == "External"
    monkeypatch.setenv("LIMSTAB_CACHE", str(b))
    assert jit.cached_by_key(key, "-O0") is None  # cache b is empty
    g = jit.compiled_by_key(key, lambda: f, opt="-O0")
    assert g.class_name() == "External" and len(_compiles(b)) == 1  # compiled into b
    assert jit.compiled(f, opt="-O0").class_name() == "External"
    assert len(_compiles(b)) == 1  # the same code: b's library, not compiled again
    assert float(g(ca.DM([1, 2, 3]))) == float(f(ca.DM([1, 2, 3])))


BUILD = """
import os, sys, time
import casadi as ca
from limstab.models.util import jit
x = ca.SX.sym("x", 40)

def build():
    e = x
    for k in range(60):
        e = ca.sin(e) * ca.cos(e + k) + x
    return ca.Function(NAME, [x], [ca.sum1(e)])
"""
"""A script's head: ``build()`` makes the Function named NAME (a second of gcc)."""

BACKGROUND = BUILD.replace("NAME", '"background_t"') + """
go = sys.argv[1]
while not os.path.exists(go):
    time.sleep(0.01)
g = jit.compiled_by_key(("background_t", 1), build, opt="-O1", background=True)
print(g.class_name(), float(g(ca.DM.ones(40))) == float(build()(ca.DM.ones(40))))
"""


def _background(cache, go, on="1"):
    return subprocess.Popen([sys.executable, "-c", BACKGROUND, str(go)],
                            env={**_env(cache), "LIMSTAB_BACKGROUND_COMPILE": on},
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for(predicate, timeout=300.0):
    t0 = time.monotonic()
    while not predicate():
        if time.monotonic() - t0 > timeout:
            return False
        time.sleep(0.2)
    return True


def test_a_background_compile_serves_the_next_process(tmp_path):
    cache, go = tmp_path / "cache", tmp_path / "go"
    procs = [_background(cache, go) for _ in range(2)]
    time.sleep(1.0)
    go.write_text("")
    outs = [p.communicate(timeout=300) for p in procs]
    assert all(p.returncode == 0 for p in procs), [o[1][-500:] for o in outs]
    # both missed: the virtual machine's Function, with the right value, at once
    assert [o[0].split() for o in outs] == [["SXFunction", "True"]] * 2
    assert _wait_for(lambda: _compiles(cache)), "the background compile did not finish"
    assert _wait_for(lambda: not [n for n in os.listdir(cache) if ".part" in n])
    lines = _compiles(cache)
    assert len(lines) == 1 and "background" in lines[0], lines  # one compile for the two
    nxt = _background(cache, go)
    out, err = nxt.communicate(timeout=300)
    assert out.split() == ["External", "True"], err[-500:]
    assert len(_compiles(cache)) == 1


def test_no_background_compile_when_switched_off(tmp_path):
    cache, go = tmp_path / "cache", tmp_path / "go"
    go.write_text("")
    p = _background(cache, go, on="0")
    out, err = p.communicate(timeout=300)
    assert out.split() == ["SXFunction", "True"], err[-500:]
    time.sleep(2.0)
    assert not cache.exists() or not [n for n in os.listdir(cache) if n.endswith(".so")]


def test_the_compiled_analysis_gives_the_virtual_machines_numbers(tmp_path, monkeypatch):
    """Loads and linear system of a cone (small code: a quick compile), compiled against the
    virtual machine: the same expression graph evaluated in the same order, so they agree to
    a few ulps; 1e-12 of the largest component leaves room for the cancellation in the
    Jacobian's sums."""
    from limstab.models import Cone, preset
    from limstab.models.loads import DEFAULT_RESOLUTION, patch_loads, planar_state
    from limstab.models.stability import linear_stability
    from limstab.models.util import jit
    from limstab.models.util.jit import compile_key

    cache = tmp_path / "cache"
    monkeypatch.setenv("LIMSTAB_CACHE", str(cache))
    monkeypatch.setenv("LIMSTAB_BACKGROUND_COMPILE", "1")
    clay = preset("clay")
    cone = Cone(1.0, 0.03)
    mp = cone.mass_properties(density=7850.0)
    U, O = planar_state(600.0, 0.03, 2.0)
    vm = np.concatenate(patch_loads(cone, clay, mp.x_c, U, O, compiled=False))
    monkeypatch.setenv("LIMSTAB_BACKGROUND_COMPILE", "0")  # as an earlier test in this process
    np.testing.assert_array_equal(np.concatenate(patch_loads(cone, clay, mp.x_c, U, O)), vm)
    monkeypatch.setenv("LIMSTAB_BACKGROUND_COMPILE", "1")
    first = np.concatenate(patch_loads(cone, clay, mp.x_c, U, O))  # starts the compile
    np.testing.assert_array_equal(first, vm)  # this run: the virtual machine itself
    lin_vm = linear_stability(cone, clay, mp, 600.0, compile_=False)
    lin_c = linear_stability(cone, clay, mp, 600.0, compile_=True)  # compiled now
    assert _wait_for(lambda: any(n.startswith("cone_loads_mixed") for n in _compiles(cache)))
    assert _wait_for(lambda: not [n for n in os.listdir(cache) if ".part" in n])
    second = np.concatenate(patch_loads(cone, clay, mp.x_c, U, O))  # the library now
    key = compile_key("cone_loads_mixed", cone, "mixed", DEFAULT_RESOLUTION) + (True,)
    assert jit.compiled_by_key(key, None, opt="-O1", background=True).class_name() == "External"
    np.testing.assert_allclose(second, vm, rtol=0, atol=1e-12 * np.abs(vm).max())
    for a, b in ((lin_c.A, lin_vm.A), (np.array([lin_c.d0, lin_c.Y_a, lin_c.Y_q, lin_c.M_a,
                                                 lin_c.M_q]),
                                       np.array([lin_vm.d0, lin_vm.Y_a, lin_vm.Y_q,
                                                 lin_vm.M_a, lin_vm.M_q]))):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max())
    names = " ".join(_compiles(cache))
    assert "linear_system" in names and "cone_loads_mixed" in names


UPGRADE = BUILD.replace("NAME", '"upgrade_t"') + """
f = jit.compiled_upgraded(("upgrade_t", 1), build)
print(f.class_name(), f is jit.cached_by_key(("upgrade_t", 1), "-O1"),
      float(f(ca.DM.ones(40))) == float(build()(ca.DM.ones(40))))
"""


def test_a_library_compiled_now_is_upgraded_in_the_background(tmp_path):
    """compiled_upgraded: -O0 at once, -O1 in the background; the next process runs -O1."""
    cache = tmp_path / "cache"
    env = {**_env(cache), "LIMSTAB_BACKGROUND_COMPILE": "1"}

    def run():
        r = subprocess.run([sys.executable, "-c", UPGRADE], env=env, capture_output=True,
                           text=True, timeout=300)
        assert r.returncode == 0, r.stderr[-500:]
        return r.stdout.split()

    assert run() == ["External", "False", "True"]  # the -O0 library
    assert _wait_for(lambda: len(_compiles(cache)) == 2)
    assert _wait_for(lambda: not [n for n in os.listdir(cache) if ".part" in n])
    first, second = _compiles(cache)
    assert " -O0 " in first and " -O1 " in second and "background" in second
    assert run() == ["External", "True", "True"]  # the -O1 library
    assert len(_compiles(cache)) == 2


CONCURRENT_CASE = """
[medium]
preset = "clay"
[body]
criterion = "drag"
[motion]
velocity = 600.0
[design]
mass = 9.0
length = 1.0
base_area = 0.0050
fins = [4]
"""


def test_two_concurrent_designs_on_a_clean_cache(tmp_path):
    """Two ``limstab design`` runs started together on an empty cache (one fin count, to keep
    it short): both exit 0 with their reports and the same design, and the compile log names
    every library once: where both need a library at the same time, one compiles it and the
    other waits for it. Background compiles are off here (each would add up to a minute of
    gcc to wait for); that they start once for several processes is tested above
    (test_a_background_compile_serves_the_next_process)."""
    cache = tmp_path / "cache"
    case = tmp_path / "design.toml"
    case.write_text(CONCURRENT_CASE)
    env = {**_env(cache), "LIMSTAB_BACKGROUND_COMPILE": "0"}
    procs = [subprocess.Popen([sys.executable, "-m", "limstab.design.cli", "design", str(case),
                               "--json", "--quiet", "--report", str(tmp_path / f"r{i}.pdf")],
                              env=env, cwd=tmp_path, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for i in range(2)]
    outs = [p.communicate(timeout=1800) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [o[1][-800:] for o in outs]
    designs = [json.loads(o[0])["best"] for o in outs]
    assert designs[0] == designs[1]
    assert all((tmp_path / f"r{i}.pdf").stat().st_size > 10_000 for i in range(2))
    names = [line.split()[0] for line in _compiles(cache)]
    assert len(names) == len(set(names)), names
    assert any(n.startswith("planar_rhs") for n in names), names  # the simulations' libraries
    assert not [n for n in os.listdir(cache) if ".part" in n]
