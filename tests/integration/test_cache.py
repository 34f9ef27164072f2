"""The compiled-code cache is safe to share (models/jit.py; issue 13, scope 5).

* Two processes that need the same library at the same time compile it once (a file lock);
  both get the right values. The cache's compile log counts the compiles.
* A truncated library (an interrupted copy, a full disk) is detected when it does not load,
  removed and rebuilt: not a crash.
* ``limstab cache info`` shows the location and size; ``limstab cache clear`` empties it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.slow

SCRIPT = """
import os, sys, time
import casadi as ca
from limstab.models import jit
x = ca.SX.sym("x", 40)
e = x
for k in range(60):  # enough code that the two compiles would overlap (about a second)
    e = ca.sin(e) * ca.cos(e + k) + x
f = ca.Function("shared_t", [x], [ca.sum1(e)])
go = sys.argv[1]
while not os.path.exists(go):
    time.sleep(0.01)
g = jit.compiled(f, opt="-O1")
print(float(g(ca.DM.ones(40))) == float(f(ca.DM.ones(40))), g.name() != f.name() or
      isinstance(g, ca.Function))
"""


def _env(cache):
    return {**os.environ, "LIMSTAB_CACHE": str(cache)}


def _compiles(cache):
    log = cache / "compile.log"
    return log.read_text().splitlines() if log.exists() else []


def test_two_processes_compile_a_library_once(tmp_path):
    cache, go = tmp_path / "cache", tmp_path / "go"
    procs = [subprocess.Popen([sys.executable, "-c", SCRIPT, str(go)], env=_env(cache),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    time.sleep(1.0)  # both imported and waiting
    go.write_text("")
    outs = [p.communicate(timeout=300) for p in procs]
    assert all(p.returncode == 0 for p in procs), [o[1][-500:] for o in outs]
    assert all(o[0].split()[0] == "True" for o in outs)
    lines = _compiles(cache)
    assert len(lines) == 1 and lines[0].startswith("shared_t_"), lines
    assert not [n for n in os.listdir(cache) if ".part" in n]  # nothing half-written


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
