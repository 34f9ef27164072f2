"""The inputs and results page: the case file's inputs, the designed body's numbers, the
studies in words, the notes and how to read the margin.
"""

from __future__ import annotations

import math

import numpy as np

from .. import layout as lay
from ..layout import Column
from ..numbers import fmt, num
from ..rows import Row
from .common import NOT_COMPUTED, critical_mass_text, study_reason


def inputs_page(doc):
    res = doc.res
    c, sp, m = res.case, res.case.spec, res.case.medium
    b = res.rows[Row.FINNED]
    fig = doc.page("inputs")
    y = lay.TOP
    y -= lay.heading(fig, y, "Inputs (the case file; SI units, angles in degrees)")
    fric = m.friction + (f", k = {m.k:g}" if m.uses("k") else "") \
        + (f", \u03c4_s = {m.tau_s:g} Pa" if m.uses("tau_s") else "") \
        + (f", \u03c4_0 = {m.tau0:g} Pa" if m.uses("tau0") else "") \
        + (f", A2 = {m.A2:g} kg/m\u00b3, C2 = {m.C2:g} Pa" if m.uses("A2") else "")
    S_cone = math.pi * (sp.length * math.tan(c.beta)) ** 2
    cons = [f"\u03b3 \u2264 {math.degrees(sp.gamma_max):g}\u00b0"]
    if sp.span_max:
        cons.append(f"span \u2264 {sp.span_max:g} m")
    if sp.density_min:
        cons.append(f"density \u2265 {sp.density_min:g} kg/m\u00b3")
    if sp.density_max:
        cons.append(f"density \u2264 {sp.density_max:g} kg/m\u00b3")
    rows = [
        ["medium", "", m.name, "", "local interaction model, \u03c3_n = A1 (U\u00b7\u03bd)\u00b2 + C1"],
        ["  density coefficient", "A1", f"{m.A1:g}", "kg/m\u00b3", ""],
        ["  strength coefficient", "C1", f"{m.C1:g}", "Pa", ""],
        ["  friction", "", m.friction, "", fric[len(m.friction) + 2:]],
        ["design speed", "V", f"{c.velocity:g}", "m/s", ""],
        ["nose half-angle", "\u03b2", f"{math.degrees(c.beta):.4f}", "deg", c.beta_source],
        ["mass", "m", f"{sp.mass:g}", "kg", ""],
        ["length", "L", f"{sp.length:g}", "m", ""],
        ["base area", "S", f"{sp.base_area:g}", "m\u00b2",
         f"optimum cone of this length: {S_cone:.5g} m\u00b2"],
        ["fin counts", "N", ", ".join(map(str, sp.fins)), "", ""],
        ["objective", "", sp.objective, "",
         f"target \u0394 \u2265 {sp.margin_target:g}" if sp.margin_target is not None else ""],
        ["constraints", "", "", "", ", ".join(cons)],
        ["perturbation", "\u03b1\u2080", f"{math.degrees(c.simulation.alpha0):g}", "deg",
         "initial angle of attack of the simulations"],
    ]
    cols = [Column("quantity", 0.19, "left"), Column("symbol", 0.06, "center"),
            Column("value", 0.19, "right"), Column("unit", 0.07, "left"),
            Column("source / note", 0.35, "left")]
    y -= lay.table(fig, y, cols, rows) + 0.02

    y -= lay.heading(fig, y, "Result")
    rows = [
        ["best fin count", "N", f"{res.best.fins}", "",
         f"IPOPT: {res.best.status}, {res.best.iterations} iterations"],
        ["fin vertex", "x_f", num(b.get("fin_vertex"), ".5f"), "m", ""],
        ["fin half-angle", "\u03b3", num(b.get("fin_gamma_deg"), ".4f"), "deg", ""],
        ["span", "", num(b.get("span"), ".5f"), "m", ""],
        ["active constraints", "", "", "",
         ", ".join(res.best.active) or "none (interior optimum)"],
        ["margin of stability", "\u0394", num(b.get("margin"), "+.5f"), "", ""],
        ["static margin", "h", num(b.get("static_margin"), "+.5f"), "", ""],
        ["critical mass", "m_cr", critical_mass_text(b).split(" (")[0],
         "kg" if b.get("critical_mass") is not None else "",
         critical_mass_text(b).partition(" (")[2].rstrip(")")],
        ["density", "\u03c1", num(b.get("density"), "sig5"), "kg/m\u00b3", "homogeneous body"],
        ["drag at V", "D", num(b.get("drag"), "sig5"), "N", "at the design speed, \u03b1 = 0"],
        ["rectilinear depth", "H", num(b.get("depth"), "sig5", "none"), "m", ""],
    ]
    if b.get("error"):
        rows.append(("analysis", f"{NOT_COMPUTED}: {b['error']}"))
    y -= lay.table(fig, y, cols, rows) + 0.02

    st = res.studies
    y -= lay.heading(fig, y, f"Studies (page {doc.number('studies')})")
    items = []
    if not st:
        items.append(f"the studies: {NOT_COMPUTED} {study_reason(res, None)}")
    else:
        if st["mass"] is not None:
            items.append("critical mass: " + "; ".join(
                f"{sw.name} {fmt(sw.critical_mass, 4)}" + (" kg" if sw.critical_mass else "")
                for sw in st["mass"]))
        else:
            items.append(f"Delta against mass: {NOT_COMPUTED} "
                         f"{study_reason(res, 'Delta against mass')}")
        mm = st["map"]
        if mm is not None:
            items.append(f"(m, S) map, m in [{mm.masses[0]:.3g}, {mm.masses[-1]:.3g}] kg, S in "
                         f"[{mm.areas[0]:.3g}, {mm.areas[-1]:.3g}] m\u00b2: Delta* > 0 at "
                         f"{100 * mm.positive_fraction:.0f} % of the points with an optimum "
                         f"finned body; least Delta* {np.nanmin(mm.margin):+.4f}")
        else:
            items.append(f"(m, S) map: {NOT_COMPUTED} {study_reason(res, '(m, S) map')}")
    y -= lay.bullets(fig, y, items) + 0.012

    y -= lay.heading(fig, y, "Notes")
    y -= lay.bullets(fig, y, list(res.notes) or ["none"]) + 0.012
    y -= lay.heading(fig, y, "How to read")
    lay.paragraph(fig, y, "\u0394 > 0 (with tr A < 0) means small perturbations of the "
                  "rectilinear motion decay; \u0394 = h + c/m, so a lighter body or a centre "
                  "of mass nearer the vertex raises it. The fins keep the body an optimum body "
                  "(least drag for its base area): every loaded surface has the optimum "
                  "inclination \u03b2.")
    return fig
