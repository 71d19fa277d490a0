"""Progress bars for :func:`hypersnake.simulate` (tqdm)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Optional

from ._core import InvalidInputError


def progress_bar(progress: Any, total: int) -> Optional[Any]:
    """The tqdm bar that ``simulate(progress=...)`` advances, or None for no bar.

    ``progress`` is ``True`` (a bar of ``total`` steps, :mod:`tqdm.auto`: a widget in a
    notebook, text on a terminal), ``False``, or a mapping of tqdm options (``desc``,
    ``delay``, ``disable``, ``file``, ...) that override the defaults. A bar that tqdm itself
    disables (``disable=None`` off a terminal) is no bar: the run then takes the plain path.

    Examples
    --------
    >>> progress_bar(False, 10) is None
    True
    >>> bar = progress_bar({"disable": True}, 10)
    >>> bar is None
    True
    """
    if isinstance(progress, bool) and not progress:
        return None
    options: dict[str, Any] = {"total": total, "unit": "step", "dynamic_ncols": True}
    if isinstance(progress, Mapping):
        options.update(progress)
    elif progress is not True:
        raise InvalidInputError(
            f"progress: expected True, False or a dict of tqdm options, got {type(progress).__name__}"
        )
    from tqdm.auto import tqdm

    bar = tqdm(**options)
    if getattr(bar, "disable", False):
        bar.close()
        return None
    return bar
