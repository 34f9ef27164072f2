"""The compiled-code cache loads only what the user can trust (models/util/jit.py; issue 27).

* Trust (the ssh rule): a library is loaded only if it and its directory (and the
  directories above) are owned by the user or root and writable by no one else; a sticky
  directory such as /tmp is trusted, its files are checked one by one. A cache that fails it
  is not used: the process compiles into the user's private cache and says so in one line.
  A planted library whose constructor writes a marker proves nothing is loaded from it.
* Integrity: every library has a SHA-256 sidecar; a library whose bytes changed, or with no
  sidecar, is removed and recompiled.
* Bounded: libraries of other source versions are pruned, least recently used first, when
  the cache passes its cap ($LIMSTAB_CACHE_MAX), never the current version's nor a locked
  one; ``limstab cache prune`` removes them all.

The compiles are of x -> sin(x) at -O0 (a fraction of a second each).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time

import pytest
from limstab.models.util import jit

ME = os.getuid()
OTHER = 12345 if ME != 12345 else 12346

SCRIPT = """
import casadi as ca
from limstab.models.util import jit
x = ca.SX.sym("x")
f = ca.Function("trust_t", [x], [ca.sin(x)])
g = jit.compiled_by_key(("trust_t", 1), lambda: f, opt="-O0")
print(g.class_name(), float(g(0.5)) == float(f(0.5)))
"""
"""A process that wants the compiled library of x -> sin(x) (by key, at -O0)."""

PLANTED_C = r"""
#include <stdio.h>
#include <stdlib.h>
__attribute__((constructor)) static void planted(void) {
    const char *p = getenv("LIMSTAB_TEST_MARKER");
    FILE *f = p ? fopen(p, "a") : NULL;
    if (f) { fputs("loaded\n", f); fclose(f); }
}
"""
"""A library that, once loaded, writes the file $LIMSTAB_TEST_MARKER."""


def _fake_stat(uid: int, mode: int):
    return os.stat_result((mode, 0, 0, 1, uid, 0, 0, 0, 0, 0))


@pytest.mark.parametrize("uid, mode, directory, why", [
    (ME, 0o100600, False, None),
    (0, 0o100755, False, None),
    (ME, 0o040700, True, None),
    (0, 0o041777, True, None),  # /tmp: sticky
    (OTHER, 0o100600, False, f"is owned by uid {OTHER}"),
    (OTHER, 0o040700, True, f"is owned by uid {OTHER}"),
    (ME, 0o100666, False, "is writable by others"),
    (ME, 0o100620, False, "is writable by its group"),
    (ME, 0o040777, True, "is writable by others"),
    (ME, 0o040770, True, "is writable by its group"),
    (ME, 0o101777, False, "is writable by others"),  # sticky counts for directories only
    (ME, 0o040700, False, "is not a regular file"),
    (ME, 0o100700, True, "is not a directory"),
])
def test_the_trust_rule(uid, mode, directory, why):
    assert jit.stat_problem(_fake_stat(uid, mode), directory) == why


def test_a_directory_above_the_cache_counts(tmp_path):
    (tmp_path / "open").mkdir()
    (tmp_path / "sticky").mkdir()
    os.chmod(tmp_path / "open", 0o777)
    os.chmod(tmp_path / "sticky", 0o1777)
    assert jit.dir_problem(str(tmp_path / "open" / "cache" / "x")) == \
        f"is inside {tmp_path / 'open'}, which is writable by others"
    assert jit.dir_problem(str(tmp_path / "sticky" / "cache")) is None
    (tmp_path / "link").symlink_to(tmp_path / "open")
    assert "writable by others" in jit.dir_problem(str(tmp_path / "link"))


def _env(tmp_path, cache=None, **more):
    env = {k: v for k, v in os.environ.items() if not k.startswith("LIMSTAB_CACHE")}
    env.update(XDG_CACHE_HOME=str(tmp_path / "xdg"), LIMSTAB_TEST_MARKER=str(tmp_path / "marker"),
               **more)
    if cache is not None:
        env["LIMSTAB_CACHE"] = str(cache)
    return env


def _run(env):
    r = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr[-800:]
    return r


def _plant(names, d, planted_lib, owner=None):
    """The planted library under each name in ``d``, with a sidecar that matches it (only
    the trust rule can refuse it)."""
    d.mkdir(exist_ok=True)
    os.chmod(d, 0o700)  # not the umask's: the control must pass the rule
    for name in names:
        part = str(d / name) + ".part"
        shutil.copyfile(planted_lib, part)
        jit._publish(part, str(d / name))
        if owner is not None:
            os.chown(d / name, owner, -1)
            os.chown(str(d / name) + jit.SIDECAR, owner, -1)


@pytest.fixture(scope="module")
def planted(tmp_path_factory):
    """``(names, planted library)``: the file names a private cache holds for SCRIPT, and a
    library whose constructor writes the marker."""
    tmp = tmp_path_factory.mktemp("fill")
    _run(_env(tmp))
    names = sorted(n for n in os.listdir(tmp / "xdg" / "limstab") if n.endswith(".so"))
    assert len(names) == 2, names  # the key's library and the generated code's
    lib = tmp / "planted.so"
    (tmp / "planted.c").write_text(PLANTED_C)
    subprocess.run(["gcc", "-shared", "-fPIC", str(tmp / "planted.c"), "-o", str(lib)],
                   check=True)
    return names, lib


def test_a_planted_library_in_a_trusted_cache_would_run(tmp_path, planted):
    """The control: the planted library with a matching sidecar in a directory that passes
    the rule is loaded (its constructor runs; it then fails to give the Function, is removed
    and recompiled). So the tests below, where the marker stays absent, can fail."""
    names, lib = planted
    _plant(names, tmp_path / "mine", lib)
    r = _run(_env(tmp_path, tmp_path / "mine"))
    assert r.stdout.split() == ["External", "True"]
    assert (tmp_path / "marker").exists() and r.stderr == ""


@pytest.mark.parametrize("mode, why", [(0o777, "is writable by others"),
                                       (0o770, "is writable by its group")])
def test_a_planted_library_in_a_shared_directory_is_not_loaded(tmp_path, planted, mode, why):
    names, lib = planted
    shared = tmp_path / "shared"
    _plant(names, shared, lib)
    os.chmod(shared, mode)
    r = _run(_env(tmp_path, shared))
    assert r.stdout.split() == ["External", "True"]
    assert not (tmp_path / "marker").exists()
    private = tmp_path / "xdg" / "limstab"
    assert r.stderr.splitlines() == [f"limstab: warning: cache {shared} {why}; using {private}"]
    assert sorted(n for n in os.listdir(private) if n.endswith(".so")) == names
    assert os.stat(private).st_mode & 0o777 == 0o700
    assert sorted(os.listdir(shared)) == sorted(names + [n + jit.SIDECAR for n in names])


def test_a_library_of_another_user_is_not_loaded(tmp_path, planted):
    """In a sticky world-writable directory (the rule trusts it), a library owned by another
    user is refused (and recompiled over: the directory is the user's). Creating a file of
    another user needs root; otherwise the rule itself is checked on a fake stat result."""
    if ME != 0:
        assert jit.stat_problem(_fake_stat(OTHER, 0o100700), False) == f"is owned by uid {OTHER}"
        return
    names, lib = planted
    sticky = tmp_path / "sticky"
    _plant(names, sticky, lib, owner=OTHER)
    os.chmod(sticky, 0o1777)
    r = _run(_env(tmp_path, sticky))
    assert r.stdout.split() == ["External", "True"] and r.stderr == ""
    assert not (tmp_path / "marker").exists()
    assert all(os.stat(sticky / n).st_uid == ME and jit.library_problem(str(sticky / n)) is None
               for n in names)


def test_a_symbolic_link_to_a_library_is_not_loaded(tmp_path, planted):
    """Each library a symbolic link (to the planted library, whose sidecars match) in a
    trusted directory: refused, since its owner could re-point it between the check and the
    load; the marker stays absent and real libraries are compiled in its place. A link to a
    library that passes every other check is refused by name."""
    names, lib = planted
    d = tmp_path / "links"
    _plant(names, tmp_path / "real", lib)
    d.mkdir(mode=0o700)
    for n in names:
        os.symlink(tmp_path / "real" / n, d / n)
        shutil.copyfile(tmp_path / "real" / (n + jit.SIDECAR), d / (n + jit.SIDECAR))
    assert jit.library_problem(str(d / names[0])) == "is a symbolic link"
    r = _run(_env(tmp_path, d))
    assert r.stdout.split() == ["External", "True"] and r.stderr == ""
    assert not (tmp_path / "marker").exists()
    assert not any(os.path.islink(d / n) for n in names)


def test_the_cache_path_is_resolved_once(fresh, tmp_path, monkeypatch):
    """``LIMSTAB_CACHE`` through a symbolic link in a world-writable directory: the process
    uses the link's target (checked, with the directories above it), never the link, which
    whoever can write there could re-point later."""
    target, shared = tmp_path / "target", tmp_path / "shared"
    target.mkdir(mode=0o700)
    shared.mkdir()
    os.chmod(shared, 0o777)
    os.symlink(target, shared / "cache")
    monkeypatch.setenv("LIMSTAB_CACHE", str(shared / "cache"))
    assert jit.cache_dir() == os.path.realpath(target)


def test_a_cache_that_cannot_be_created_is_refused_with_the_reason(fresh, tmp_path,
                                                                   monkeypatch, capsys):
    """Under a regular file: not a cache; the private one, with one warning naming why."""
    (tmp_path / "file").write_text("")
    monkeypatch.setenv("LIMSTAB_CACHE", str(tmp_path / "file" / "cache"))
    used = jit.cache_dir()
    assert used == os.path.realpath(tmp_path / "xdg" / "limstab")
    err = capsys.readouterr().err
    head = f"limstab: warning: cache {tmp_path / 'file' / 'cache'} cannot be "
    assert err.startswith(head) and err.count("\n") == 1
    assert err[len(head):].startswith(("created (", "examined (Not a directory)"))


def test_the_warned_variable_only_silences_the_warning(fresh, tmp_path, monkeypatch, capsys):
    """A worker started by a process that warned inherits LIMSTAB_CACHE_WARNED: the refused
    cache stays refused, only the line is not printed again."""
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chmod(shared, 0o777)
    monkeypatch.setenv("LIMSTAB_CACHE", str(shared))
    monkeypatch.setenv(jit.WARNED_ENV, str(shared))
    assert jit.cache_dir() == os.path.realpath(tmp_path / "xdg" / "limstab")
    assert capsys.readouterr().err == ""


@pytest.fixture
def fresh(tmp_path, monkeypatch):
    """A process state with an empty cache at tmp_path/cache (no memo of loaded
    libraries)."""
    monkeypatch.setenv("LIMSTAB_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.delenv("LIMSTAB_CACHE_MAX", raising=False)
    for memo in ("_LOADED", "_BY_FUNCTION", "_RESOLVED"):
        monkeypatch.setattr(jit, memo, {})
    return tmp_path / "cache"


def _forget(monkeypatch):
    for memo in ("_LOADED", "_BY_FUNCTION"):
        monkeypatch.setattr(jit, memo, {})


def _compiles(cache):
    log = cache / jit.COMPILE_LOG
    return log.read_text().splitlines() if log.exists() else []


def test_a_library_whose_bytes_change_is_recompiled(fresh, monkeypatch):
    import casadi as ca

    x = ca.SX.sym("x")
    f = ca.Function("bytes_t", [x], [ca.sin(x)])
    assert jit.compiled(f, opt="-O0").class_name() == "External"
    (lib,) = [p for p in fresh.iterdir() if p.suffix == ".so"]
    assert os.stat(fresh).st_mode & 0o777 == 0o700
    assert lib.stat().st_mode & 0o777 == 0o700
    assert os.stat(str(lib) + jit.SIDECAR).st_mode & 0o777 == 0o600
    record = json.loads(open(str(lib) + jit.SIDECAR).read())
    assert record["name"] == lib.name and record["source"] == jit.source_digest()
    with open(lib, "ab") as fh:  # still a library that loads: only the checksum tells
        fh.write(b"\0" * 64)
    shutil.copyfile(lib, fresh.parent / "tampered.so")
    assert ca.external("bytes_t", str(fresh.parent / "tampered.so")).class_name() == "External"
    assert jit.library_problem(str(lib)) == "does not match its checksum"
    _forget(monkeypatch)
    g = jit.compiled(f, opt="-O0")
    assert float(g(0.5)) == float(f(0.5)) and len(_compiles(fresh)) == 2
    assert jit.library_problem(str(lib)) is None
    os.remove(str(lib) + jit.SIDECAR)  # no sidecar: not trusted either
    assert jit.library_problem(str(lib)) == "has no sidecar"
    _forget(monkeypatch)
    jit.compiled(f, opt="-O0")
    assert len(_compiles(fresh)) == 3 and jit.library_problem(str(lib)) is None


def _fake_lib(d, name, source, size=1000, age=0.0):
    """A library file of ``size`` bytes with its sidecar naming ``source``, used ``age``
    seconds ago."""
    d.mkdir(exist_ok=True)
    part = d / (name + ".part")
    part.write_bytes(os.urandom(size))
    jit._publish(str(part), str(d / name), source)
    t = time.time() - age
    os.utime(d / name, (t, t))
    return d / name


def test_the_prune_keeps_the_current_version_and_frees_the_rest(fresh):
    now = jit.source_digest()
    current = _fake_lib(fresh, "a_kcurrent.so", now, age=9000)
    old = [_fake_lib(fresh, f"b_kold{i}.so", "an-old-source", age=1000 * i) for i in range(3)]
    bare = _fake_lib(fresh, "c_knosidecar.so", now)
    os.remove(str(bare) + jit.SIDECAR)
    locked = _fake_lib(fresh, "d_klocked.so", "an-old-source", age=5000)
    stale, fresh_part = fresh / "e.so.1.ab.part", fresh / "f.so.2.cd.part"
    stale.write_bytes(b"x" * 10)
    fresh_part.write_bytes(b"x" * 10)
    os.utime(stale, (time.time() - 7200,) * 2)
    holder = subprocess.Popen([sys.executable, "-c", "import fcntl, sys\n"
                               f"f = open({str(locked) + '.lock'!r}, 'a')\n"
                               "fcntl.flock(f, fcntl.LOCK_EX)\nprint('held', flush=True)\n"
                               "sys.stdin.read()"],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    def size(path):
        side = str(path) + jit.SIDECAR
        return path.stat().st_size + (os.path.getsize(side) if os.path.exists(side) else 0)

    sizes = {p.name: size(p) for p in (*old, bare)}
    try:
        assert holder.stdout.readline() == "held\n"
        # over the cap by a little: the least recently used files of other versions go (the
        # stale part, then the oldest library not locked), until it is under
        total = sum(p.stat().st_size for p in fresh.iterdir())
        jit._bound(str(fresh), cap=total - 100)
        assert [p.exists() for p in old] == [True, True, False] and not stale.exists()
        assert locked.exists()
        out = jit.cache_prune()  # limstab cache prune: all the other versions'
    finally:
        holder.communicate("")
    assert sorted(out["removed"]) == sorted([old[0].name, old[1].name, bare.name])
    assert current.exists() and locked.exists() and fresh_part.exists()
    assert not [p for p in old if os.path.exists(str(p) + jit.SIDECAR)]
    assert out["freed"] == sizes[old[0].name] + sizes[old[1].name] + sizes[bare.name]
    assert out["bytes"] == sum(p.stat().st_size for p in fresh.iterdir())
    assert jit.cache_prune()["removed"] == [locked.name]  # no longer locked
    assert not os.path.exists(str(locked) + ".lock")


def test_a_compile_past_the_cap_prunes_the_old_versions(fresh, monkeypatch):
    import casadi as ca

    old = _fake_lib(fresh, "old_kx.so", "an-old-source", size=5000)
    monkeypatch.setenv("LIMSTAB_CACHE_MAX", "4K")
    x = ca.SX.sym("x")
    jit.compiled(ca.Function("cap_t", [x], [ca.sin(x)]), opt="-O0")
    assert not old.exists()
    assert [p.name for p in fresh.iterdir() if p.suffix == ".so"][0].startswith("cap_t_")


@pytest.mark.parametrize("value, size", [("", 1 << 30), ("0", 0), ("1024", 1024),
                                         ("500M", 500 << 20), ("2G", 2 << 30),
                                         ("1.5g", 3 << 29), ("64KiB", 64 << 10)])
def test_the_cap(monkeypatch, value, size):
    monkeypatch.setenv("LIMSTAB_CACHE_MAX", value)
    assert jit.cache_max() == size


def test_the_cache_command(fresh, monkeypatch, capsys):
    from limstab.design import cli

    old = _fake_lib(fresh, "old_kx.so", "an-old-source")
    assert cli.main(["cache", "prune", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pruned"] == [old.name] and out["freed"] > 1000 and not old.exists()
    monkeypatch.setenv("LIMSTAB_CACHE_MAX", "lots")
    assert cli.main(["cache", "info"]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [err.strip()] and "LIMSTAB_CACHE_MAX = 'lots'" in err
    assert "500M" in err and "Traceback" not in err
    monkeypatch.delenv("LIMSTAB_CACHE_MAX")
    os.chmod(fresh, 0o777)
    assert cli.main(["cache", "info", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["trusted"] is False and info["reason"] == "is writable by others"
    assert info["configured"] == str(fresh) and info["path"] == jit.private_cache_dir()
    assert cli.main(["cache", "info"]) == 0
    assert f"not trusted, not used: {fresh} is writable by others" in capsys.readouterr().out
