"""Tests of models.mesh: topology, exactness of the surface, volume moments, sections, STL.

theory sections 1 and 4. Reference bodies: L = 1 m, beta = 10 deg.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from limstab.models.bodies import Cone, FinnedBody, SkirtCone
from limstab.models.bodies.base import inertia_from_moments
from limstab.models.bodies.finned import fin_area
from limstab.models.medium import InputError
from limstab.models.mesh import TriMesh, body_mesh, mesh_layout, read_stl

L = 1.0
BETA = math.radians(10.0)
T = math.tan(BETA)


def _bodies():
    deg = math.radians
    return {
        "cone": Cone(L, BETA),
        "skirt": SkirtCone(L, BETA, 0.6, 1.6 * math.pi * (L * T) ** 2),
        "fin4": FinnedBody(L, BETA, 4, 0.5, deg(70.0)),
        "fin4_phase": FinnedBody(L, BETA, 4, 0.5, deg(70.0), 0.3),
        "fin2": FinnedBody(L, BETA, 2, 0.3, deg(60.0)),
        "fin6": FinnedBody(L, BETA, 6, 0.3, deg(60.0), -0.2),
        "pyramid4": FinnedBody(L, BETA, 4, 0.0, math.pi / 4),
        "pyramid3": FinnedBody(L, BETA, 3, 0.0, math.pi / 3, 0.1),
        "ribbed3": FinnedBody(L, BETA, 3, 0.0, deg(40.0)),
        "touching4": FinnedBody(L, BETA, 4, 1 - math.cos(math.pi / 6), math.pi / 4 + math.pi / 6),
        "fin0": FinnedBody(L, BETA, 0, 0.4, deg(60.0)),
    }


BODIES = _bodies()


def _edges(mesh: TriMesh) -> set:
    f = mesh.faces
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    return {(int(a), int(b)) for a, b in np.sort(e, axis=1)}


# ---------------------------------------------------------------------------------------------
# topology and orientation
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", list(BODIES))
@pytest.mark.parametrize("n", [16, 37])
def test_watertight_outward(name, n):
    body = BODIES[name]
    m = body_mesh(body, n)
    assert m.is_watertight()
    A = m.areas
    assert A.min() > 1e-8 * A.mean()  # no degenerate triangles left
    assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-14)
    assert m.volume > 0
    # closed polyhedron: sum A nu = 0 and sum c x nu A = 0 exactly (to round-off)
    scale = A.sum()
    assert np.abs((A[:, None] * m.normals).sum(axis=0)).max() < 1e-13 * scale
    mom = np.cross(m.centroids, m.normals) * A[:, None]
    assert np.abs(mom.sum(axis=0)).max() < 1e-13 * scale * L
    # every face points away from the axis or along +x at the base: outward for these
    # star-shaped sections (the radial direction of the centroid has a non-negative part)
    c, nu = m.centroids, m.normals
    base = np.isclose(c[:, 0], L, rtol=0, atol=1e-14)
    assert np.all(nu[base, 0] > 1 - 1e-12)
    radial = c[~base, 1] * nu[~base, 1] + c[~base, 2] * nu[~base, 2]
    assert np.all(radial > 0)


def test_watertight_detects_defects():
    m = body_mesh(BODIES["cone"], 8)
    assert not TriMesh(m.vertices, m.faces[1:]).is_watertight()
    flipped = m.faces.copy()
    flipped[0] = flipped[0, ::-1]
    assert not TriMesh(m.vertices, flipped).is_watertight()


@pytest.mark.parametrize("name", ["cone", "skirt", "fin4", "fin4_phase", "fin2", "fin6",
                                  "ribbed3"])
@pytest.mark.parametrize("n", [16, 32])
def test_triangle_count_formula(name, n):
    """The counts documented in the module docstring of models.mesh."""
    body = BODIES[name]
    lay = mesh_layout(body, n)
    M = lay["M"]
    count = 2 * M * (lay["m_axial"] + lay["m_base"] - 1)
    if lay["kind"] == "finned":
        N = body.fins
        if lay["xstar_index"] > 0:
            count -= 4 * N * lay["n_f"]
        count -= 2 * N * (lay["n_a"] + 1) * lay["m_base_fin"]
    assert body_mesh(body, n).n_faces == count
    if lay["kind"] != "finned":
        assert M == n


def test_resolution_doubling_doubles_counts():
    for body in BODIES.values():
        a, b = mesh_layout(body, 32), mesh_layout(body, 64)
        for key in ("M", "m_axial", "m_base", "n_f", "n_a"):
            if key in a:
                assert b[key] == 2 * a[key], key


def test_bad_input():
    with pytest.raises(InputError, match="resolution"):
        body_mesh(BODIES["cone"], 2)
    with pytest.raises(InputError, match="resolution"):
        body_mesh(BODIES["cone"], 8.0)

    class Other:
        kind = "sphere"

    with pytest.raises(InputError, match="sphere"):
        body_mesh(Other(), 8)


# ---------------------------------------------------------------------------------------------
# vertices on the surface, kink lines as edges
# ---------------------------------------------------------------------------------------------

def _fin_planes(body: FinnedBody):
    """(point, unit normal) of the 2N fin-face planes (tangent to the inner cone)."""
    out = []
    sb, cb = math.sin(body.beta), math.cos(body.beta)
    for k in range(body.fins):
        pk = body.fin_phase + 2 * math.pi * k / body.fins
        for side in (+1, -1):
            psi = pk + side * body.fin_gamma
            out.append((np.array([body.fin_vertex, 0.0, 0.0]),
                        np.array([-sb, cb * math.cos(psi), cb * math.sin(psi)])))
    return out


@pytest.mark.parametrize("name", ["fin4_phase", "fin2", "fin6", "pyramid3", "ribbed3",
                                  "touching4"])
def test_finned_vertices_on_surface_and_kinks_are_edges(name):
    body = BODIES[name]
    m = body_mesh(body, 32)
    v = m.vertices
    x, r = v[:, 0], np.hypot(v[:, 1], v[:, 2])
    on_base = x == L
    on_cone = np.abs(r - x * T) < 1e-13
    planes = _fin_planes(body)
    dist = np.array([np.abs((v - p) @ nu) for p, nu in planes])  # (2N, nv)
    on_plane = dist < 1e-13
    assert np.all(on_base | on_cone | on_plane.any(axis=0))
    # the station x* is a station of the mesh
    xstar = body.fin_vertex / (1 - math.cos(body.fin_gamma))
    assert np.any(x == xstar) or xstar == 0.0
    # ridges and OC/fin-plane intersection curves: chains of mesh edges
    E = _edges(m)
    phi = np.arctan2(v[:, 2], v[:, 1])
    for k in range(body.fins):
        pk = body.fin_phase + 2 * math.pi * k / body.fins
        near = np.abs(np.angle(np.exp(1j * (phi - pk)))) <= body.fin_gamma + 1e-9  # fin k side
        ridge = np.flatnonzero(on_plane[2 * k] & on_plane[2 * k + 1] & (x >= xstar))
        junction = np.flatnonzero(on_plane[2 * k] & on_cone & near & (x >= xstar) & (x > 0))
        for chain in (ridge, junction):
            chain = chain[np.argsort(x[chain])]
            assert len(chain) >= 3
            for a, b in zip(chain[:-1], chain[1:], strict=True):
                assert (min(a, b), max(a, b)) in E
    # the base rim and the OC circle in the base plane are edges
    rim = np.flatnonzero(on_base & on_cone & (x == L))
    rim = rim[np.argsort(phi[rim])]
    n_edge = sum((min(a, b), max(a, b)) in E for a, b in zip(rim, np.roll(rim, -1), strict=True))
    assert n_edge == len(rim)


@pytest.mark.parametrize("name", ["cone", "skirt"])
def test_revolution_vertices_on_surface(name):
    body = BODIES[name]
    m = body_mesh(body, 24)
    v = m.vertices
    x, r = v[:, 0], np.hypot(v[:, 1], v[:, 2])
    if name == "cone":
        exact = x * T
    else:
        xs, Rb = body.skirt_start, body.span
        exact = np.where(x <= xs, x * T, xs * T + (Rb - xs * T) * (x - xs) / (L - xs))
        assert np.any(x == xs)  # the skirt junction is a station
    assert np.all((x == L) | (np.abs(r - exact) < 1e-13))


# ---------------------------------------------------------------------------------------------
# volume moments
# ---------------------------------------------------------------------------------------------

def _rel_errors(body, n):
    vm, ex = body_mesh(body, n).volume_moments(), body.volume_moments()
    e = [abs(a - b) / abs(b) for a, b in zip(vm.astuple()[:5], ex.astuple()[:5], strict=True)]
    e.append(abs(vm.Syz - ex.Syz) / abs(ex.Syy))
    return np.array(e)


@pytest.mark.parametrize("name", ["cone", "skirt", "fin4_phase", "fin2", "fin6", "ribbed3"])
def test_volume_moments_second_order(name):
    """Vertices on the curved surface: the volume moments converge at order 2."""
    body = BODIES[name]
    e = [_rel_errors(body, n) for n in (32, 64, 128)]
    for a, b in zip(e[:-1], e[1:], strict=True):
        order = np.log2(a[:5] / b[:5])
        assert np.all((order > 1.9) & (order < 2.1)), order
    assert e[-1][:5].max() < 5e-3
    assert e[-1][5] < 5e-3


@pytest.mark.parametrize("name", ["pyramid4", "pyramid3"])
def test_pyramid_mesh_is_exact(name):
    """The pyramid is a polyhedron: the mesh is the body and its moments are exact."""
    body = BODIES[name]
    for n in (16, 37):
        assert _rel_errors(body, n).max() < 1e-12


def test_cone_mesh_is_the_inscribed_pyramid():
    """Uniform azimuths at every station make the cone mesh the pyramid over the regular
    n-gon of circumradius R: its moments in closed form, to round-off."""
    R = L * T
    for n in (16, 37, 64):
        vm = body_mesh(BODIES["cone"], n).volume_moments()
        d = 2 * math.pi / n
        A = n * R**2 * math.sin(d) / 2
        Jp = n * R**4 * math.sin(d) * (2 + math.cos(d)) / 12  # polar moment of the n-gon
        exact = (A * L / 3, A * L**2 / 4, A * L**3 / 5, Jp * L / 10, Jp * L / 10, 0.0)
        got = vm.astuple()
        for g, e, s in zip(got, exact, (1, 1, 1, 1, 1, Jp * L), strict=True):
            assert abs(g - e) <= 1e-13 * max(abs(e), s)


def test_cone_closed_forms():
    """Cone: V = pi R^2 L/3, x_c = 3L/4, J = 3/80 m (4R^2 + L^2), J_x = 3/10 m R^2
    (theory section 4), by the symbolic moments and by the mesh (second order)."""
    body = BODIES["cone"]
    mass, R = 10.0, L * T
    mp = body.mass_properties(mass=mass)
    J, Jx = 3 / 80 * mass * (4 * R**2 + L**2), 3 / 10 * mass * R**2
    assert mp.volume == pytest.approx(math.pi * R**2 * L / 3, rel=1e-14)
    assert mp.x_c == pytest.approx(3 * L / 4, rel=1e-14)
    assert mp.J == pytest.approx(J, rel=1e-13)
    assert mp.J_x == pytest.approx(Jx, rel=1e-13)
    errs = []
    for n in (32, 64, 128):
        vm = body_mesh(body, n).volume_moments()
        xc = vm.Sx / vm.V
        Ixx, _, Izz, _ = inertia_from_moments(vm, mass / vm.V, xc)
        assert xc == pytest.approx(3 * L / 4, rel=1e-13)  # exact for the pyramid too
        errs.append([abs(vm.V / mp.volume - 1), abs(Izz / J - 1), abs(Ixx / Jx - 1)])
    errs = np.array(errs)
    d = 2 * math.pi / 128
    assert errs[-1, 0] < 1.01 * d**2 / 6  # V_mesh / V = sin(d)/d
    order = np.log2(errs[:-1] / errs[1:])
    assert np.all((order > 1.95) & (order < 2.05)), order


# ---------------------------------------------------------------------------------------------
# cross-sections
# ---------------------------------------------------------------------------------------------

def _chord_deficit(rho, delta, count):
    """Area between ``count`` circle arcs of angle delta and their chords."""
    return count * rho**2 / 2 * (delta - math.sin(delta))


@pytest.mark.parametrize("name", ["fin4_phase", "fin2", "fin6", "ribbed3", "pyramid4"])
def test_fin_section_area_at_stations(name):
    """At a mesh station the section is the contour polygon: the fin faces are exact and each
    of the N n_a cone arcs (angle delta = (2 pi/N - 2 d)/n_a) is a chord, short of the circle
    by rho^2 (delta - sin delta)/2 = O(delta^3). With that deficit added, the mesh section
    equals N A_fin + pi rho^2 to round-off."""
    body = BODIES[name]
    for n in (16, 48):
        m, lay = body_mesh(body, n), mesh_layout(body, n)
        G, N, n_a = lay["geometry"], body.fins, lay["n_a"]
        xs = lay["stations"]
        i0 = lay["xstar_index"]
        for x in (xs[i0 + 1], xs[(i0 + len(xs)) // 2], L):
            rho = x * T
            delta = max(2 * math.pi / N - 2 * G.d(x), 0.0) / n_a
            exact = N * float(fin_area(x, BETA, body.fin_vertex, body.fin_gamma)) \
                + math.pi * rho**2
            got = m.section_area(x) + _chord_deficit(rho, delta, N * n_a)
            assert got == pytest.approx(exact, rel=1e-12)
    assert m.section_area(L) == pytest.approx(
        body.base_area - _chord_deficit(L * T, delta, N * n_a), rel=1e-12)


def test_fin_section_area_between_stations_second_order():
    """Between stations the section cuts chords of the curved kink lines and of the skewed
    cone quads: an O(h^2) error, measured order 2."""
    body = BODIES["fin4_phase"]
    xm = 0.83
    exact = 4 * float(fin_area(xm, BETA, body.fin_vertex, body.fin_gamma)) + math.pi * (xm * T)**2
    e = [abs(body_mesh(body, n).section_area(xm) - exact) / exact for n in (32, 64, 128)]
    order = np.log2(np.array(e[:-1]) / np.array(e[1:]))
    assert np.all((order > 1.7) & (order < 2.3)), order
    assert e[-1] < 2e-3


def test_section_area_cone_and_outside():
    m = body_mesh(BODIES["cone"], 40)
    d = 2 * math.pi / 40
    for x in (0.25, 0.5, L):
        assert m.section_area(x) == pytest.approx(40 * (x * T)**2 * math.sin(d) / 2, rel=1e-12)
    assert m.section_area(-0.1) == 0.0
    assert m.section_area(1.1) == 0.0


# ---------------------------------------------------------------------------------------------
# STL
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("ascii_", [False, True])
def test_stl_round_trip(tmp_path, ascii_):
    m = body_mesh(BODIES["fin4_phase"], 16)
    path = tmp_path / "body.stl"
    path.write_bytes(b"old")  # replaced atomically
    m.write_stl(path, ascii=ascii_)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["body.stl"]  # no temp file left
    normals, tri = read_stl(path)
    assert len(normals) == m.n_faces == len(tri)
    tol = 1e-6 if not ascii_ else 1e-8
    assert np.allclose(normals, m.normals, atol=tol)
    assert np.allclose(tri, m.vertices[m.faces], atol=tol)
    if not ascii_:
        assert path.stat().st_size == 84 + 50 * m.n_faces
