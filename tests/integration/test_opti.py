"""Design scripts through ``ls.Opti`` (issue 25): bodies with decision variables, the
penetrator's criteria as expressions, the default design and a problem of the user's own.

Second routes: the built-in fin NLP (:func:`limstab.design.solve_fins`, itself checked against
a brute scan in test_nlp.py) for the default design; a brute scan of the feasible curve for
the custom problem; the numeric analyses of the solved body for every expression.

Tolerances: the linear criteria inside an optimization use the NLP's quadrature, Delta to
1e-7..2e-6 relative of the default rule (:data:`limstab.models.stability.NLP_RESOLUTION`,
measured there), so a default-rule Delta at an optimum of the NLP rule is within 2e-6
relative of its target; the same quadrature on both sides agrees to round-off (1e-12).
"""

import math

import casadi as ca
import limstab as ls
import numpy as np
import pytest
from limstab.design.nlp import fin_vertex_on_curve
from limstab.models.stability import NLP_RESOLUTION, linear_stability, mapped_margins

CLAY = ls.preset("clay")
V = 600.0
BETA = ls.drag_optimum_angle(V, CLAY)
GAMMA_MAX = math.radians(85.0)


def _fin_variables(opti, x_f=0.5, gamma_deg=80.0):
    return dict(fin_vertex=opti.variable(x_f, lower_bound=0.0, upper_bound=1.0),
                fin_gamma=opti.variable(math.radians(gamma_deg), lower_bound=math.radians(1.0),
                                        upper_bound=GAMMA_MAX))


def test_opti_gives_the_design_jobs_four_fin_optimum():
    """Done when, issue 25: a script on ``import limstab as ls`` alone solves the default
    4-fin design and gets the design job's 4-fin margin (solve_fins, what ``limstab
    design`` runs for each fin count) to 1e-6."""
    spec = ls.DesignSpec(mass=9.0, length=1.0, base_area=0.005)
    job = ls.solve_fins(4, BETA, CLAY, V, spec)
    opti = ls.Opti()
    body = ls.FinnedBody(length=1.0, beta=BETA, fins=4, **_fin_variables(opti))
    opti.subject_to(body.geometry_constraints())
    opti.subject_to(body.base_area == spec.base_area)
    pen = ls.Penetrator.of(body, CLAY, mass=spec.mass)
    opti.maximize(pen.stability(V).margin)
    sol = opti.solve()
    best = sol(pen)
    assert isinstance(best, ls.Penetrator) and not best.symbolic
    assert best.stability(V).margin == pytest.approx(job.margin, rel=1e-6)
    assert best.body.fin_vertex == pytest.approx(job.body.fin_vertex, rel=1e-6)
    assert best.body.fin_gamma == pytest.approx(GAMMA_MAX, abs=1e-10)  # IPOPT's bound, met
    assert best.body.base_area == pytest.approx(spec.base_area, rel=1e-9)
    assert sol.status == "Solve_Succeeded" and sol.iterations > 0


@pytest.mark.slow  # the worst-case objective's expanded margin Function: ~10 s to build
def test_a_built_in_objective_on_opti_is_the_design_jobs():
    """The built-in objectives are functions a script composes (ls.fin_objective): the
    worst-case margin over 300..600 m/s on ls.Opti (variables scaled, their bounds as rows)
    reaches solve_fins's optimum (bounds as IPOPT's simple bounds, compiled or not) to 1e-6:
    the same expressions, two formulations (IPOPT tol 1e-10 on each)."""
    spec = ls.DesignSpec(mass=9.0, length=1.0, base_area=0.005, objective="margin_worst",
                         speed_min=300.0, speed_max=600.0)
    job = ls.solve_fins(4, BETA, CLAY, V, spec)
    opti = ls.Opti()
    body = ls.FinnedBody(length=1.0, beta=BETA, fins=4, **_fin_variables(opti, 0.5, 84.0))
    opti.subject_to(body.geometry_constraints())
    opti.subject_to(body.base_area == spec.base_area)
    obj = ls.fin_objective("margin_worst", body, spec.mass, CLAY, V, spec,
                           new_variable=lambda: opti.variable(0.0))
    opti.subject_to(list(obj.rows))
    opti.minimize(obj.minimize)
    sol = opti.solve()
    assert sol(-obj.minimize) == pytest.approx(job.objective_value, rel=1e-6)
    assert sol(body.fin_vertex) == pytest.approx(job.body.fin_vertex, rel=1e-6)
    assert set(job.active) - {"fin_gamma_max"} <= set(sol.active)  # the same speeds bind
    with pytest.raises(ls.InputError, match="objective = 'deepest'"):
        ls.fin_objective("deepest", body, spec.mass, CLAY, V, spec)


def _deepest(target, speeds=(300.0, 600.0)):
    opti = ls.Opti()
    body = ls.FinnedBody(length=1.0, beta=BETA, fins=4, **_fin_variables(opti, 0.6))
    opti.subject_to(body.geometry_constraints())
    pen = ls.Penetrator.of(body, CLAY, mass=9.0)
    for v in speeds:
        opti.subject_to(ls.Constraint(f"margin_at_{v:g}", pen.stability(v).margin, target,
                                      math.inf, f"Delta at {v:g} m/s >= {target:g}"))
    opti.maximize(pen.depth(V))
    return opti.solve(), pen


def _best_worst_margin(S, speeds, mass=9.0):
    """The largest min over ``speeds`` of Delta (default rule) of 4-fin bodies of base area
    ``S`` on a scan of the feasible curve (gamma 70..85 deg by 0.5 deg: the optimum sits on
    the gamma bound, which the scan holds)."""
    gs = np.radians(np.arange(70.0, 85.0 + 1e-9, 0.5))
    xs = fin_vertex_on_curve(4, BETA, 1.0, np.full(gs.size, S), gs)
    best = -np.inf
    for x, g in zip(xs, gs):
        if not np.isfinite(x):
            continue
        b = ls.FinnedBody(1.0, BETA, 4, float(x), float(g))
        mp = b.mass_properties(mass=mass)
        d, _, _ = mapped_margins(b, CLAY, np.array(speeds), 0.0, mp.x_c, mp.mass, mp.J,
                                 compiled=False)
        best = max(best, float(np.min(d)))
    return best


def test_deepest_body_meets_its_margin_target_and_no_deeper_body_does():
    """Done when, issue 25: a custom problem (maximize depth subject to Delta >= a target at
    two speeds) solves with the target constraint active. Second route: a brute scan of the
    feasible curves shows a base area 0.2 % smaller (a deeper body: H ~ m/S) meets the target
    nowhere, and one 0.2 % larger somewhere."""
    target = 0.03
    sol, pen = _deepest(target)
    best = sol(pen)
    assert "margin_at_300" in sol.active
    d300 = best.stability(300.0).margin
    assert d300 == pytest.approx(target, rel=2e-6)  # the NLP rule's error (module docstring)
    assert best.stability(600.0).margin >= target * (1 - 2e-6)
    S = best.body.base_area
    assert _best_worst_margin(S * 0.998, (300.0, 600.0)) < target
    assert _best_worst_margin(S * 1.002, (300.0, 600.0)) > target
    assert best.depth(V) == pytest.approx(sol(pen.depth(V)), rel=1e-12)


def test_expressions_equal_the_numeric_analyses():
    """Every expression of a symbolic body and penetrator at a point equals the numeric
    route of the body built at that point: geometry, mass properties, the linear criteria
    at the same quadrature (round-off), drag (closed form f S against the patch loads) and
    depth (closed form; the numeric route's choice)."""
    z = ca.MX.sym("z", 2)
    body = ls.FinnedBody(1.0, BETA, 4, z[0], z[1])
    assert body.symbolic
    pen = ls.Penetrator.of(body, CLAY, mass=9.0)
    st = pen.stability(V)
    exprs = [body.base_area, body.volume, body.span, body.ridge_start, pen.mass_properties.x_c,
             pen.mass_properties.J, st.margin, st.static_margin, st.x_cp, st.trace, st.det,
             pen.drag(V), pen.depth(V)]
    f = ca.Function("f", [z], exprs)
    for x_f, g in ((0.5, math.radians(80.0)), (0.2, math.radians(55.0)), (0.8, 1.45)):
        num = ls.FinnedBody(1.0, BETA, 4, x_f, g)
        npen = ls.Penetrator.of(num, CLAY, mass=9.0)
        lin = linear_stability(num, CLAY, npen.mass_properties, V, res=NLP_RESOLUTION,
                               compile_=False)
        got = [float(v) for v in f([x_f, g])]
        want = [num.base_area, num.volume, num.span, num.ridge_start, npen.mass_properties.x_c,
                npen.mass_properties.J, lin.margin, lin.static_margin, lin.x_cp, lin.trace,
                lin.det, npen.drag(V), npen.depth(V)]
        assert got[:11] == pytest.approx(want[:11], rel=1e-12, abs=1e-15)
        # the closed form f(beta, V) S against the default rule's patch loads: its Gauss error
        assert got[11] == pytest.approx(want[11], rel=1e-9)
        assert got[12] == pytest.approx(want[12], rel=1e-12)


def test_two_fins_take_the_worse_plane():
    """N = 2: the worst-plane expressions are the fmin of the fin plane's and its normal's,
    each equal to the numeric analysis in its plane."""
    x = ca.MX.sym("x")
    body = ls.FinnedBody(1.0, BETA, 2, x, math.radians(80.0))
    st = ls.Penetrator.of(body, CLAY, mass=9.0).stability(V)
    assert len(st.planes) == 2 and st.x_cp is None
    f = ca.Function("f", [x], [st.margin, *(p.margin for p in st.planes)])
    num = ls.FinnedBody(1.0, BETA, 2, 0.5, math.radians(80.0))
    mp = num.mass_properties(mass=9.0)
    per = [linear_stability(num, CLAY, mp, V, chi, res=NLP_RESOLUTION, compile_=False).margin
           for chi in (0.0, math.pi / 2)]
    worst, *planes = (float(v) for v in f(0.5))
    assert planes == pytest.approx(per, rel=1e-12)
    assert worst == min(planes)


def test_geometry_constraints_are_the_validity_of_the_body():
    """On a grid of (x_f, gamma) for 3 and 6 fins: where every row holds, the numeric body
    is valid; where the numeric body is rejected, some row fails (the rows are the
    validation's relations with the NLP's margins: x* <= (1 - 1e-3) L, x_f >= 1e-5 L)."""
    z = ca.MX.sym("z", 2)
    for N in (3, 6):
        rows = ls.FinnedBody(1.0, BETA, N, z[0], z[1]).geometry_constraints()
        assert [r.name for r in rows] == ["ridge_before_base", "fin_vertex_min",
                                         "fins_do_not_overlap"]
        g = ca.Function("g", [z], [ca.vertcat(*(r.expr for r in rows))])
        valid = 0
        for x_f in np.linspace(0.0, 0.95, 20):
            for gam in np.radians(np.linspace(2.0, 89.0, 30)):
                vals = np.array(g([x_f, gam])).ravel()
                holds = all(r.lower <= v <= r.upper for r, v in zip(rows, vals))
                try:
                    ls.FinnedBody(1.0, BETA, N, float(x_f), float(gam))
                    ok = True
                except ls.InputError:
                    ok = False
                assert ok or not holds, (N, x_f, gam)
                valid += holds
        assert valid > 50


def test_opti_rejects_bad_variables_and_names_an_infeasible_row():
    opti = ls.Opti()
    with pytest.raises(ls.InputError, match="outside lower_bound"):
        opti.variable(0.1, lower_bound=0.5)
    with pytest.raises(ls.InputError, match="scale"):
        opti.variable(1.0, scale=-1.0)
    with pytest.raises(ls.InputError, match="finite"):
        opti.variable(float("nan"))
    with pytest.raises(ls.InputError, match="outside upper_bound"):
        opti.variable([1.0, 2.0], upper_bound=np.array([3.0, 1.5]))
    x = opti.variable([1.0, 2.0], lower_bound=np.zeros(2))
    assert x.shape == (2, 1)
    opti.subject_to(ls.Constraint("sum_small", (x[0] + x[1]) / 1.0, -math.inf, -1.0,
                                  "x0 + x1 <= -1"))
    opti.minimize(ca.sumsqr(x))
    from limstab.design.nlp import DesignError
    with pytest.raises(DesignError, match="sum_small"):
        opti.solve()


def test_solution_evaluates_containers_and_reports_rows():
    opti = ls.Opti({"ipopt.max_iter": 100})
    x = opti.variable(3.0, lower_bound=0.0, scale=10.0)
    y = opti.variable(-1.0)
    opti.subject_to(ls.Constraint("x_at_least_2", x / 2.0, 1.0, math.inf, "x >= 2"))
    opti.subject_to(ls.Constraint("y_is_x", y - x, 0.0, 0.0, "y = x"))
    opti.minimize(x**2 + y**2)
    sol = opti.solve()
    assert sol(x) == pytest.approx(2.0, rel=1e-9) and sol(y) == pytest.approx(2.0, rel=1e-9)
    got = sol([x, (y, 1.5)])
    assert isinstance(got[1], tuple) and got[1][1] == 1.5
    assert [got[0], got[1][0]] == pytest.approx([2.0, 2.0], rel=1e-9)
    assert sol({"a": x})["a"] == pytest.approx(2.0)
    assert sol.active == ("x_at_least_2",)  # an equality is never reported active
    d = sol.to_dict()
    assert d["status"] == "Solve_Succeeded" and set(d["constraints"]) == {"x_at_least_2",
                                                                          "y_is_x"}
    assert "active: x_at_least_2" in str(sol)
    assert sol.summary()["active"] == ["x_at_least_2"]


def test_maximum_iterations_is_a_solver_error():
    from limstab.design.nlp import SolverError
    opti = ls.Opti({"ipopt.max_iter": 1})
    x = opti.variable(5.0)
    opti.minimize((x - 1.0) ** 4 + ca.exp(x))
    with pytest.raises(SolverError, match="IPOPT failed"):
        opti.solve()


def test_a_symbolic_penetrator_needs_numbers_for_the_motion():
    opti = ls.Opti()
    body = ls.FinnedBody(1.0, BETA, 4, **_fin_variables(opti))
    pen = ls.Penetrator.of(body, CLAY, mass=9.0)
    for call in (lambda: pen.simulate(V), lambda: pen.summary(V), lambda: pen.loads(V),
                 lambda: pen.speed_range(V)):
        with pytest.raises(ls.InputError, match="decision variables"):
            call()
    with pytest.raises(ls.InputError, match="decision variables"):
        body.mesh(16)
    with pytest.raises(ls.InputError, match="x_c, J and J_x"):
        ls.Penetrator.of(body, CLAY, mass=9.0, x_c=0.6)
    with pytest.raises(ls.InputError, match="fin_phase"):
        ls.FinnedBody(1.0, BETA, 4, 0.5, 1.3, fin_phase=opti.variable(0.1))
    with pytest.raises(ls.InputError, match="body.fin_gamma"):
        ls.FinnedBody(1.0, BETA, 4, opti.variable(0.5), 2.0)
    skirt = ls.SkirtCone(1.0, BETA, 0.5, 0.004)  # its drag is an expression (the quadrature)
    with pytest.raises(ls.InputError, match="optimum body"):  # its depth has no closed form
        ls.Penetrator.of(skirt, CLAY, mass=opti.variable(9.0)).depth(V)


def test_a_cone_of_variable_length_and_a_density():
    """A cone whose length is a variable and whose mass follows from a density: the lightest
    steel cone whose depth from 600 m/s in clay is 100 m has the closed form's length
    (H ~ m / S ~ L at fixed shape)."""
    opti = ls.Opti()
    L = opti.variable(1.0, lower_bound=0.05, upper_bound=10.0)
    cone = ls.Cone(length=L, beta=BETA)
    pen = ls.Penetrator.of(cone, CLAY, density=7850.0)
    opti.subject_to(pen.depth(V) >= 100.0)
    opti.minimize(pen.mass)
    sol = opti.solve()
    best = sol(pen)
    unit = ls.Penetrator.of(ls.Cone(1.0, BETA), CLAY, density=7850.0)
    assert best.body.length == pytest.approx(100.0 / unit.depth(V), rel=1e-8)
    assert best.depth(V) == pytest.approx(100.0, rel=1e-8)


def test_a_skirt_cone_of_variable_skirt_start_is_the_comparisons():
    """A skirt cone whose skirt start is a variable: its drag expression is the axial patch
    load of the numeric body (the NLP quadrature is exact on cones and frustums to
    round-off, 1e-12), and the comparison's two objectives (skirt_objective, the function
    the skirt NLP uses) solved on ls.Opti reach solve_skirt's optima to 1e-6 (two
    formulations of the same expressions, IPOPT tol 1e-10)."""
    from limstab.design.comparison import skirt_objective, solve_skirt
    from limstab.models.depth import axial_drag

    S, m = 0.005, 9.0
    best = solve_skirt("best_margin", BETA, CLAY, V, m, 1.0, S)
    least = solve_skirt("least_drag", BETA, CLAY, V, m, 1.0, S, 0.5 * best.margin, best=best)
    for name, ref, target in (("best_margin", best, None),
                              ("least_drag", least, 0.5 * best.margin)):
        opti = ls.Opti()
        x_s = opti.variable(best.body.skirt_start, lower_bound=0.02, upper_bound=0.98)
        body = ls.SkirtCone(1.0, BETA, x_s, S)
        opti.subject_to(body.geometry_constraints())
        obj = skirt_objective(name, body, m, CLAY, V, target)
        opti.subject_to(list(obj.rows))
        opti.minimize(obj.minimize)
        sol = opti.solve()
        assert sol(x_s) == pytest.approx(ref.body.skirt_start, rel=1e-6), name
        pen = ls.Penetrator.of(body, CLAY, mass=m)
        numeric = sol(body)
        assert sol(pen.drag(V)) == pytest.approx(axial_drag(numeric, CLAY, V), rel=1e-12)
    assert "margin_target" in sol.active  # the least drag is bought with the whole margin
    assert [r.name for r in body.geometry_constraints()] == ["skirt_start_inside"]
    with pytest.raises(ls.InputError, match="body.base_area"):
        ls.SkirtCone(1.0, BETA, x_s, 1e-6)  # below the nose cone's base area, numeric
    with pytest.raises(ls.InputError, match="skirt objective = 'lightest'"):
        skirt_objective("lightest", body, m, CLAY, V)
    with pytest.raises(ls.InputError, match="needs the target"):
        skirt_objective("least_drag", body, m, CLAY, V)
