"""limstab.design.montecarlo: the Monte Carlo of impacts and the robust design under it
(theory section 11), one module per idea:

- :mod:`~limstab.design.montecarlo.dispersion`: the ``[dispersion]`` distributions and the
  counter-based sample stream (sample ``i`` depends only on the seed and ``i``).
- :mod:`~limstab.design.montecarlo.run`: the run itself (:func:`run_montecarlo`: resumable
  rows in a CSV file) and its statistics (:func:`summarize`, :func:`wilson`,
  :func:`sensitivity`, :func:`rest_ellipse`).
- :mod:`~limstab.design.montecarlo.engines`: where the batches run: in this process, on
  local worker processes or on a Dask cluster.
- :mod:`~limstab.design.montecarlo.robust_box` and
  :mod:`~limstab.design.montecarlo.robust_study`: the robust design's scatter box and the
  nominal and robust designs compared over the same samples.

The names of :mod:`~limstab.design.montecarlo.run` are exported here too
(``from limstab.design.montecarlo import run_montecarlo``), imported on first use: reading a
case imports :mod:`~limstab.design.montecarlo.dispersion` alone.
"""

from limstab.models.util.exports import lazy_exports

HOMES = {  # public name -> the submodule that defines it
    name: "run" for name in (
        "OUTPUTS", "OUTCOMES", "run_sample", "run_montecarlo", "wilson", "summarize",
        "read_rows", "MonteCarlo", "rest_ellipse", "sensitivity", "CHI2_2_95")
}
__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES, globals())
