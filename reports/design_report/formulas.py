"""The formulas page: the key formulas of the theory, from the load model to the NLP.
"""

from __future__ import annotations

from matplotlib.lines import Line2D

from .. import layout as lay

FORMULAS = (
    ("Local interaction model (theory section 2)",
     "An element with outward normal \u03bd and velocity U = U_c + \u03a9 \u00d7 r is loaded "
     "iff U\u00b7\u03bd > 0:",
     [r"$\sigma_n = A_1\,(\mathbf{U}\cdot\boldsymbol{\nu})^2 + C_1,\qquad "
      r"\sigma_t = 0\ \ |\ \ \tau_0\ \ |\ \ k\,\sigma_n\ \ |\ \ \min(k\,\sigma_n,\ \tau_s)$",
      r"$\mathbf{t} = -\sigma_n\,\boldsymbol{\nu} - \sigma_t\,\mathbf{U}_t/|\mathbf{U}_t|,"
      r"\qquad \mathbf{F} = \int_S \mathbf{t}\,dS,\qquad "
      r"\mathbf{M} = \int_S \mathbf{r}\times\mathbf{t}\,dS$"]),
    ("Optimum bodies (sections 3, 4)",
     "Least drag for the base area, every loaded surface at the optimum inclination "
     "\u03b2*; the fins are planes tangent to a shorter cone of the same half-angle:",
     [r"$D^* = f(\beta^*, V)\,S,\qquad x^* = \dfrac{x_f}{1-\cos\gamma},\qquad "
      r"r_{max} = \dfrac{(L - x_f)\tan\beta}{\cos\gamma}$"]),
    ("Linearized plane motion (section 7)",
     "In the path coordinate s\u0304 = s/L, z = (\u03b1, q), q = \u03c9L/V: dz/ds\u0304 = A z, "
     "A the Jacobian of the exact equations of motion (CasADi):",
     ["MATRIX",
      r"$\mathrm{stable}\ \Leftrightarrow\ \mathrm{tr}\,A < 0\ \ \mathrm{and}\ \ \det A > 0,\qquad "
      r"x_{cp} = x_c + M_\alpha/Y_\alpha,\qquad h = \dfrac{M_\alpha}{L\,Y_\alpha}$",
      r"$\Delta = \dfrac{J\,\det A}{L^3\,|Y_\alpha|} = h + \dfrac{c}{m},\qquad "
      r"c = \dfrac{(d_0 - Y_\alpha)(M_q + d_0 k^2/L) + Y_q M_\alpha}{Y_\alpha},\qquad "
      r"m_{cr} = \dfrac{c}{-h}$"]),
    ("The NLP (section 8)",
     "Maximize \u0394 over the fin parameters; without \u03b3 \u2264 \u03b3_max, \u0394 has no "
     "maximum:",
     [r"$\max_{x_f,\,\gamma}\ \Delta(x_f, \gamma)\quad\mathrm{s.t.}\quad S(x_f,\gamma) = S,"
      r"\quad x^* < L,\quad \gamma - \arccos(1 - x_f/L) \leq \pi/N,\quad "
      r"\gamma \leq \gamma_{max}$"]),
    ("The Cauchy problem (section 6)",
     "Integrated (LSODA) to rest from a small perturbation; the verdict is the growth or "
     "decay of |\u03b1| and the loss of depth against the rectilinear depth H:",
     [r"$m\,\dot{\mathbf{U}}_c + m\,\boldsymbol{\Omega}\times\mathbf{U}_c = \mathbf{F},"
      r"\qquad I\,\dot{\boldsymbol{\Omega}} + \boldsymbol{\Omega}\times I\boldsymbol{\Omega}"
      r" = \mathbf{M}$"]),
)


MATRIX = ((r"$\dfrac{L}{m}(d_0 - Y_\alpha)$", r"$-\left(1 + \dfrac{L\,Y_q}{m}\right)$"),
          (r"$\dfrac{L^2 M_\alpha}{J}$", r"$\dfrac{L^2 M_q}{J} + \dfrac{L\,d_0}{m}$"))


def formulas_page(doc):
    fig = doc.page("formulas")
    y = lay.TOP
    for title, text, formulas in FORMULAS:
        y -= lay.heading(fig, y, title)
        y -= lay.paragraph(fig, y, text) + 0.006
        for f in formulas:
            if f == "MATRIX":
                y -= _matrix(fig, y) + 0.012
                continue
            fig.text(lay.LEFT + 0.04, y, f, fontsize=11, va="top")
            y -= 0.052 if "frac" in f else 0.036
        y -= 0.012
    lay.paragraph(fig, y, "Symbols (theory section 7): the drag D = d\u2080 V\u00b2, the "
                  "body-axis lateral force F_y = V\u00b2 (Y_\u03b1 \u03b1 + Y_q q) and the "
                  "moment about the centre of mass C, M_z = V\u00b2 (M_\u03b1 \u03b1 + M_q q); "
                  "J = m k\u00b2 the transverse moment of inertia, k its radius of gyration; "
                  "c does not depend on m. All derivatives are of the same exact load model "
                  "(CasADi AD).", color=lay.MUTED)
    return fig


def _matrix(fig, y) -> float:
    x0 = lay.LEFT + 0.04
    fig.text(x0, y - 0.035, r"$A\ =$", fontsize=11, va="center")
    xs = (x0 + 0.08, x0 + 0.27)
    h = 0.075
    for i, row in enumerate(MATRIX):
        for j, cell in enumerate(row):
            fig.text(xs[j] + 0.09, y - 0.016 - i * 0.039, cell, fontsize=11, va="center",
                     ha="center")
    for xb, s in ((x0 + 0.075, 1), (x0 + 0.46, -1)):
        fig.add_artist(Line2D([xb + s * 0.008, xb, xb, xb + s * 0.008],
                              [y + 0.002, y + 0.002, y - h, y - h], transform=fig.transFigure,
                              color="k", lw=0.9))
    return h
