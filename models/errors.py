"""The two kinds of failure a user can meet, and what the command line does with them.

* :class:`InputError` -- bad or infeasible input: the message names the parameter
  (``table.key``), its value and the allowed range. ``limstab`` exits with code 2.
* :class:`NumericalError` -- a numerical method failed on valid input (IPOPT, the
  integrator, a non-finite load): the message says what was being solved, the method's
  status, and what the user can change. ``limstab`` exits with code 3.

Anything else is a bug: a traceback and exit code 1.
"""

from __future__ import annotations

__all__ = ["InputError", "NumericalError", "one_line"]


class InputError(ValueError):
    """Bad user input: the message names the parameter, its value and the allowed range."""


class NumericalError(RuntimeError):
    """A numerical method failed on valid input: what was solved, its status, what to change."""


def one_line(message) -> str:
    """``message`` (an exception or text) as one line: whitespace runs become one space."""
    return " ".join(str(message).split())
