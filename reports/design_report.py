"""The PDF report of ``limstab design`` (matplotlib, multi-page); computes nothing physical.

Pages: 1 summary (inputs with units and sources, the result, the verdicts); 2 drawings of the
designed body (side, top and base views and a 3-D view, from its surface mesh); 3 the NLP per
fin count with the active constraints; 4 the comparison table; 5 the simulated motions; 6 the
key formulas; 7 provenance (version, case file and its SHA-256). Written to a temporary file
in the target directory and renamed.
"""

from __future__ import annotations

import datetime
import hashlib
import math
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from limstab.models.files import atomic_output  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from .study_figures import studies_figure  # noqa: E402

A4 = (8.27, 11.69)
PAGES = ("Summary", "Drawings of the designed body", "The NLP, per fin count",
         "Comparison with the bodies a designer would otherwise pick", "Simulated motion",
         "Key formulas", "Provenance", "Studies: the seed's claims")


def _fmt(v, nd=4):
    if v is None:
        return "none"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{nd}g}"
    return str(v)


def _num(v, spec: str) -> str:
    """``format(v, spec)``, or "n/a" where a failed row has no value."""
    return "n/a" if v is None else format(v, spec)


def _text_page(pdf, title, lines, size=9.0):
    fig = plt.figure(figsize=A4)
    fig.text(0.07, 0.955, title, fontsize=14, weight="bold", va="top")
    y = 0.92
    for line in lines:
        fig.text(0.07, y, line, fontsize=size, family="monospace", va="top")
        y -= 0.0165 * size / 9.0 * (1 + line.count("\n"))
        if y < 0.04:
            break
    pdf.savefig(fig)
    plt.close(fig)


def _summary_lines(res, version):
    c, sp, m = res.case, res.case.spec, res.case.medium
    b = res.rows["finned"]
    lines = [
        f"limstab {version} -- design of a finned optimum body ({datetime.date.today()})",
        f"case: {c.source}",
        "",
        "INPUTS (SI units; angles in degrees)",
        f"  medium            {m.name}: A1 = {m.A1:g} kg/m^3, C1 = {m.C1:g} Pa, friction {m.friction}"
        + (f", k = {m.k:g}" if m.friction in ("coulomb", "mixed") else "")
        + (f", tau_s = {m.tau_s:g} Pa" if m.friction == "mixed" else ""),
        "                    (local interaction model, sigma_n = A1 (U.nu)^2 + C1)",
        f"  design speed      V = {c.velocity:g} m/s",
        f"  nose half-angle   beta = {math.degrees(c.beta):.4f} deg ({c.beta_source})",
        f"  mass, length      m = {sp.mass:g} kg, L = {sp.length:g} m",
        f"  base area         S = {sp.base_area:g} m^2 "
        f"(optimum cone of this length: {math.pi * (sp.length * math.tan(c.beta)) ** 2:.5g} m^2)",
        f"  fin counts        {', '.join(map(str, sp.fins))}",
        f"  objective         {sp.objective}"
        + (f" (target Delta >= {sp.margin_target:g})" if sp.margin_target is not None else ""),
        f"  constraints       gamma <= {math.degrees(sp.gamma_max):g} deg"
        + (f", span <= {sp.span_max:g} m" if sp.span_max else "")
        + (f", density >= {sp.density_min:g}" if sp.density_min else "")
        + (f", density <= {sp.density_max:g} kg/m^3" if sp.density_max else ""),
        "",
        "RESULT",
        f"  best fin count    N = {b['fins']}  (IPOPT: {res.best.status}, "
        f"{res.best.iterations} iterations)",
        f"  fin geometry      x_f = {b['fin_vertex']:.5f} m, gamma = {b['fin_gamma_deg']:.4f} deg, "
        f"span = {b['span']:.5f} m",
        f"  active            {', '.join(res.best.active) or 'none (interior optimum)'}",
        f"  margin Delta      {_num(b['margin'], '+.5f')}   (static margin h = "
        f"{_num(b['static_margin'], '+.5f')})",
        "  critical mass     " + _critical_mass_text(b)
        + f"; density {_num(b['density'], '.5g')} kg/m^3",
        f"  drag, depth       D = {_num(b['drag'], '.5g')} N at V, H = {_fmt(b['depth'], 5)} m",
        "",
        "SIMULATION (Cauchy problem, perturbation alpha0 = "
        f"{math.degrees(c.simulation.alpha0):g} deg)",
    ]
    for name, t in res.trajectories.items():
        lines.append(f"  {name:22s} {t.verdict:9s} depth {t.final_depth:8.4g} m, "
                     f"max |alpha| {math.degrees(t.max_alpha):.3g} deg")
    for name in res.failures:
        if name.startswith("simulation: "):
            lines.append(f"  {name[12:]:22s} not simulated (see the notes)")
    st = res.studies
    if st:
        lines += ["", "STUDIES (the seed's claims, page 5)"]
        if st["mass"] is not None:
            crit = "; ".join(f"{sw.name} {_fmt(sw.critical_mass, 4)}"
                             + (" kg" if sw.critical_mass else "") for sw in st["mass"])
            lines.append(f"  critical mass  {crit}")
        mm = st["map"]
        if mm is not None:
            lines += [f"  (m, S) map     m in [{mm.masses[0]:.3g}, {mm.masses[-1]:.3g}] kg, S "
                      f"in [{mm.areas[0]:.3g}, {mm.areas[-1]:.3g}] m^2: Delta* > 0 at "
                      f"{100 * mm.positive_fraction:.0f} %",
                      "                 of the points with an optimum finned body; least "
                      f"Delta* {np.nanmin(mm.margin):+.4f}"]
    lines += ["", "NOTES"]
    for n in res.notes:
        lines += textwrap.wrap(n, 86, initial_indent="  - ", subsequent_indent="    ")
    lines += ["", "How to read: Delta > 0 (with tr A < 0) means small perturbations of the",
              "rectilinear motion decay; Delta = h + c/m, so a lighter body or a centre of mass",
              "nearer the vertex raises it. The fins keep the body an optimum body (least drag",
              "for its base area): every loaded surface has the optimum inclination beta."]
    return lines


def _critical_mass_text(b) -> str:
    if b["critical_mass"] is not None:
        return f"{b['critical_mass']:.5g} kg"
    if b["static_margin"] is None:
        return "n/a"
    if b["static_margin"] >= 0:
        return "none (h >= 0: no mass limit)"
    return "none (h < 0 and c <= 0: unstable at any mass)"


def _drawings(pdf, body):
    mesh = body.mesh(48)
    V = mesh.vertices
    F = mesh.faces
    fig = plt.figure(figsize=A4)
    fig.text(0.07, 0.955, PAGES[1], fontsize=14, weight="bold", va="top")
    fig.text(0.07, 0.925, f"{body.fins} fins, x_f = {body.fin_vertex:.4f} m, gamma = "
             f"{math.degrees(body.fin_gamma):.3f} deg, L = {body.length:g} m, span = "
             f"{body.span:.4f} m (lengths in m; side and top views stretched across)",
             fontsize=8.5, va="top")
    views = ((0, 1, "side view (x, y)"), (0, 2, "top view (x, z)"))
    for k, (i, j, title) in enumerate(views):
        ax = fig.add_axes([0.08, 0.74 - 0.2 * k, 0.86, 0.13])
        edges = V[F[:: max(1, len(F) // 6000)]][:, [0, 1, 2, 0]][:, :, [i, j]]
        ax.add_collection(LineCollection(edges, colors="0.35", linewidths=0.15))
        ax.autoscale_view()
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("x [m]", fontsize=8)
        ax.tick_params(labelsize=7)
    ax = fig.add_axes([0.08, 0.08, 0.38, 0.38])
    sel = np.abs(V[F].mean(axis=1)[:, 0] - body.length) < 1e-9
    ax.add_collection(PolyCollection(V[F[sel]][:, :, [1, 2]], facecolors="0.75",
                                     linewidths=0))
    edges = V[F[~sel][:: max(1, len(F) // 4000)]][:, [0, 1, 2, 0]][:, :, [1, 2]]
    ax.add_collection(LineCollection(edges, colors="0.3", linewidths=0.15))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_title("base view (y, z), from behind", fontsize=9)
    ax.tick_params(labelsize=7)
    ax3 = fig.add_axes([0.5, 0.05, 0.48, 0.45], projection="3d")
    coll = Poly3DCollection(V[F], facecolor="0.7", edgecolor="0.35", lw=0.05)
    ax3.add_collection3d(coll)
    r = body.span
    ax3.set_xlim(0, body.length)
    ax3.set_ylim(-r, r)
    ax3.set_zlim(-r, r)
    ax3.set_box_aspect((body.length, 2 * r * 4, 2 * r * 4))
    ax3.view_init(elev=20, azim=-60)
    ax3.set_title("3-D view (radial scale x4)", fontsize=9)
    ax3.tick_params(labelsize=6)
    pdf.savefig(fig)
    plt.close(fig)


def _nlp_lines(res):
    lines = ["Maximize the objective over the fin parameters (x_f, gamma) at fixed m, L, S,",
             "beta; IPOPT with exact first and second derivatives (CasADi). Constraints:",
             "base area = S; the ridge x* = x_f/(1 - cos gamma) starts before the base;",
             "no overlap, gamma - arccos(1 - x_f/L) <= pi/N; gamma <= gamma_max; x_f >= 1e-5 L",
             "(the ribbed end, where the geometry's derivatives are infinite). IPOPT is local",
             "and Delta can peak at either end of the feasible curve, so it is started from",
             "both ends and the middle of the curve; the best solution is kept.", "",
             f"{'N':>3s} {'status':24s} {'x_f m':>9s} {'gamma deg':>10s} {'span m':>9s} "
             f"{'Delta':>9s} {'iter':>5s} {'time s':>7s}  active"]
    for N, r in res.per_fin_count.items():
        if isinstance(r, str):
            lines.append(f"{N:3d} infeasible / failed: {r[:80]}")
            continue
        lines.append(f"{N:3d} {r.status:24s} {r.body.fin_vertex:9.5f} "
                     f"{math.degrees(r.body.fin_gamma):10.4f} {r.body.span:9.5f} "
                     f"{r.margin:+9.5f} {r.iterations:5d} {r.solve_time:7.2f}  "
                     f"{', '.join(r.active) or '-'}")
    lines += ["", f"best: N = {res.best.fins} (objective {res.best.objective} = "
              f"{res.best.objective_value:.6g})"]
    lines += textwrap.wrap("IPOPT's status from each start: " + ", ".join(res.best.start_status),
                           88, subsequent_indent="  ")
    lines.append("Active constraints are the design insight:")
    act = res.best.active
    if "fin_gamma_max" in act:
        lines += ["  gamma at its bound: the fins are as thin as allowed; a larger gamma_max",
                  "  (thinner fins) would raise the objective."]
    if "fin_vertex_min" in act:
        lines.append("  x_f at its bound: the best body is (nearly) ribbed, fins from the vertex.")
    for a in act:
        if a not in ("fin_gamma_max", "fin_vertex_min"):
            lines.append(f"  {a}: active (its bound limits the objective).")
    if not act:
        lines.append("  none: an interior optimum along the feasible curve.")
    lines.append("")
    sens = res.best.sensitivities
    lines += ["Sensitivities of the optimum (best N; envelope theorem: the parameter gradient",
              "of the Lagrangian at the solution, with IPOPT's multipliers, by CasADi AD):",
              f"  d objective*/d m = {sens['d_objective_d_mass']:+.5g} per kg",
              f"  d objective*/d L = {sens['d_objective_d_length']:+.5g} per m",
              f"  d objective*/d S = {sens['d_objective_d_base_area']:+.5g} per m^2",
              ("  (a lighter body raises Delta, seed claim 2; a larger base area allows larger fins)"
               if res.best.objective != "min_span" else "  (objective: the span [m])")]
    return lines


def _comparison_lines(res):
    cols = ("beta_deg", "drag", "depth", "static_margin", "margin", "critical_mass",
            "density", "span")
    head = f"{'body':20s} {'beta deg':>8s} {'drag N':>9s} {'depth m':>8s} {'h':>8s} " \
           f"{'Delta':>8s} {'m_cr kg':>8s} {'rho kg/m3':>9s} {'span m':>7s}"
    lines = [f"Same mass m = {res.case.spec.mass:g} kg and length, homogeneous; design speed "
             f"{res.case.velocity:g} m/s.", "", head]
    for name, r in res.rows.items():
        if r.get("error"):
            lines.append(f"{name:20s} not computed (see below)")
            continue
        vals = [r[c] for c in cols]
        lines.append(f"{name:20s} {vals[0]:8.4f} {vals[1]:9.5g} {_fmt(vals[2], 5):>8s} "
                     f"{vals[3]:+8.4f} {vals[4]:+8.4f} {_fmt(vals[5], 4):>8s} "
                     f"{vals[6]:9.5g} {vals[7]:7.4f}")
    for name, r in res.rows.items():
        if r.get("skirt_start") is not None:
            lines.append(f"  {name}: skirt from x_s = {r['skirt_start']:.5f} m at "
                         f"{r['skirt_beta_deg']:.4f} deg")
    lines += ["", "The cone has the same length and mass but the least base area of an optimum",
              "body (pi (L tan beta)^2); the skirt cones and ribbed bodies have the same S. The",
              "skirt starts x_s are chosen by IPOPT: least drag with the designed Delta, and the",
              "largest Delta. The designed body is an optimum body: its drag is f(beta) S, the",
              "least for its base area; so is a ribbed body (x_f = 0), where one exists."]
    for n in res.notes:
        lines += textwrap.wrap(n, 86, initial_indent="Note: ", subsequent_indent="      ")
    return lines


def _studies_page(pdf, res):
    st = res.studies
    fig = studies_figure(st["mass"], st["centre"], st["map"], res.case.spec.mass,
                         res.failures)
    mm = st["map"]
    bottom = ("Bottom: the (m, S) map could not be computed" if mm is None else
              f"Bottom: the best Delta* at each (m, S), L = {mm.length:g} m: "
              f"{int(np.isfinite(mm.margin).sum())} points with an optimum finned body, "
              f"Delta* > 0 at {100 * mm.positive_fraction:.0f} % of them")
    fig.suptitle(
        f"{PAGES[7]} (homogeneous bodies, {res.case.velocity:g} m/s)\n"
        "Top: Delta = h + c/m falls as the mass grows; a body with h < 0 is stable only below "
        "its critical mass m_cr.\nMiddle: at fixed mass and radius of gyration, moving the "
        "centre of mass forward raises Delta (the zero lies aft of x_cp: damping).\n"
        f"{bottom}\n"
        "(objective margin, no span or density bounds; near the cone's area S_cone the fins "
        "vanish and the body is the cone).", fontsize=8, x=0.02, ha="left")
    pdf.savefig(fig)
    plt.close(fig)


def _simulation_page(pdf, res):
    fig, axs = plt.subplots(2, 1, figsize=A4)
    fig.suptitle(PAGES[4], fontsize=14, weight="bold", x=0.07, ha="left")
    for name, t in res.trajectories.items():
        a = np.maximum(np.abs(np.degrees(t.alpha)), 1e-9)
        axs[0].semilogy(t.path, a, lw=1.1, label=f"{name}: {t.verdict}")
        axs[1].plot(t.lateral, t.depth, lw=1.1, label=f"{name}: depth {t.final_depth:.4g} m")
    axs[0].set_xlabel("path s [m]")
    axs[0].set_ylabel("|alpha| [deg]")
    axs[0].legend(fontsize=8)
    axs[0].set_title("angle of attack from the same perturbation", fontsize=10)
    axs[1].set_xlabel("lateral offset [m]")
    axs[1].set_ylabel("depth along the initial velocity [m]")
    axs[1].invert_yaxis()
    axs[1].legend(fontsize=8)
    axs[1].set_title("path of the centre of mass", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    pdf.savefig(fig)
    plt.close(fig)


FORMULAS = [
    "Local interaction model (theory section 2), element with outward normal nu,",
    "velocity U = U_c + Omega x r, loaded iff U.nu > 0:",
    "  sigma_n = A1 (U.nu)^2 + C1,  sigma_t = 0 | tau0 | k sigma_n | min(k sigma_n, tau_s)",
    "  t = -sigma_n nu - sigma_t U_t/|U_t|,  F = int t dS,  M = int r x t dS",
    "",
    "Optimum bodies (section 3): least drag for the base area, D* = f(beta*, V) S, with every",
    "loaded surface at the optimum inclination beta*; the fins are planes tangent to a",
    "shorter cone of the same half-angle (section 4).",
    "",
    "Linearized plane motion in the path coordinate sbar = s/L (section 7), z = (alpha, q),",
    "q = omega L / V:  dz/dsbar = A z, A = Jacobian of the exact equations of motion (CasADi):",
    "  A = [[ (L/m)(d0 - Y_a),   -(1 + L Y_q/m)       ],",
    "       [ L^2 M_a / J,        L^2 M_q/J + L d0/m   ]]",
    "  stable iff tr A < 0 and det A > 0",
    "  centre of pressure x_cp = x_c + M_a/Y_a, static margin h = M_a/(L Y_a)",
    "  margin of stability of motion Delta = J det(A)/(L^3 |Y_a|) = h + c/m,",
    "  c = [(d0 - Y_a)(M_q + d0 k^2/L) + Y_q M_a]/Y_a,  critical mass m_cr = c/(-h)",
    "",
    "The NLP (section 8): maximize Delta(x_f, gamma) subject to base area = S, ridge before",
    "the base, no fin overlap, gamma <= gamma_max (without it Delta has no maximum).",
    "",
    "The Cauchy problem (section 6): m dU_c/dt + m Omega x U_c = F, I dOmega/dt + Omega x",
    "I Omega = M, integrated (LSODA) to rest from a small perturbation; the verdict is the",
    "growth or decay of |alpha| and the loss of depth against the rectilinear depth H.",
]


def write_design_report(res, path: str, version: str = "") -> str:
    """Write the report of a :class:`design.job.DesignResult` to ``path`` (PDF); returns the
    path. Atomic: a temporary file in the same directory, then a rename."""
    text = res.case.text or ""
    sha = hashlib.sha256(text.encode()).hexdigest()
    with atomic_output(path, ".pdf") as tmp, PdfPages(tmp) as pdf:
        _text_page(pdf, f"limstab design report -- {PAGES[0]}", _summary_lines(res, version))
        _drawings(pdf, res.best.body)
        _text_page(pdf, PAGES[2], _nlp_lines(res), size=8.0)
        _text_page(pdf, PAGES[3], _comparison_lines(res), size=7.6)
        if res.studies:
            _studies_page(pdf, res)
        _simulation_page(pdf, res)
        _text_page(pdf, PAGES[5], FORMULAS, size=8.5)
        _text_page(pdf, PAGES[6], [f"limstab {version}", f"case file: {res.case.source}",
                                   f"SHA-256 of the case text: {sha}", "",
                                   "case text:", ""] + text.splitlines(), size=8.0)
        info = pdf.infodict()
        info["Title"] = "limstab design report"
        info["Subject"] = f"case {res.case.source}, sha256 {sha}"
    return path
