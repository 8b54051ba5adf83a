"""Errors users see: one line, naming the key, the value, its unit and what is allowed.

Both come from the engine's binding, which maps every engine error to one of them in one place:
``ScenarioError`` for a wrong scenario, ``RailcorrError`` for anything else the engine refuses;
the Python front end raises ``RailcorrError`` too (a ``ValueError``). ``NotConverged`` is a
``RailcorrError`` for a computation that ran and wrote its results but whose solution did not
converge: the command line prints its one line and exits with status 1 (2 is for input it
refuses)."""

from railcorr._core import RailcorrError, ScenarioError

__all__ = ["NotConverged", "RailcorrError", "ScenarioError"]


class NotConverged(RailcorrError):
    """The results were written, marked not converged; exit status 1."""

    exit_code = 1
