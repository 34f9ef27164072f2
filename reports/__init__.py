"""limstab.reports: figures, drawings, history files and the design report, from results.

It computes nothing physical and never forces a matplotlib backend: figures are
:class:`matplotlib.figure.Figure` objects, saved atomically. Names are imported on first use.
"""

from limstab.models.util.exports import lazy_exports

_EXPORTS = {
    "write_design_report": "design_report", "trajectory_figure": "figures",
    "save_figure": "figures", "body_figure": "drawings", "write_history": "history",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
