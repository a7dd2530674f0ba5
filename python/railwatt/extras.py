"""The optional extras: what each brings and the one place that imports their modules, so that a
missing one is a line saying which extra to install, never an ImportError.

The core install (``pip install railwatt``) simulates, plans and runs, and writes CSV, JSON and
XLSX. ``railwatt[report]`` adds HTML (plotly) and PNG (matplotlib), ``railwatt[parquet]`` Parquet
files (pyarrow), ``railwatt[sweep]`` parameter studies (dask/distributed, their Parquet parts and
plots), ``railwatt[all]`` everything.
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from types import ModuleType

#: the extra that provides each optional module
EXTRA_OF = {
    "plotly": "report",
    "matplotlib": "report",
    "pyarrow": "parquet",
    "distributed": "sweep",
    "dask": "sweep",
}
#: the optional modules each output format needs
FORMAT_NEEDS = {"html": ("plotly",), "png": ("matplotlib",), "parquet": ("pyarrow",)}


class MissingExtra(RuntimeError):
    """An optional part of railwatt is not installed; the message says which extra brings it."""


def require(module: str, purpose: str, extra: str | None = None) -> ModuleType:
    """The module, or :class:`MissingExtra` naming the extra to install for ``purpose``."""
    try:
        return importlib.import_module(module)
    except ImportError:
        top = module.split(".")[0]
        name = extra or EXTRA_OF[top]
        raise MissingExtra(f"{purpose} needs {top}, an optional part: pip install 'railwatt[{name}]'") from None


def check_formats(formats: Sequence[str]) -> None:
    """Before any work: every module the output formats need is installed."""
    for fmt in formats:
        for module in FORMAT_NEEDS.get(fmt, ()):
            require(module, f"the {fmt} output")


def available(formats: Sequence[str]) -> tuple[list[str], list[str]]:
    """The formats whose modules are installed, and a line for each left out."""
    kept, missing = [], []
    for fmt in formats:
        try:
            check_formats([fmt])
            kept.append(fmt)
        except MissingExtra as e:
            missing.append(f"no {fmt} output: {e}")
    return kept, missing


def matplotlib_pyplot(purpose: str, extra: str | None = None) -> ModuleType:
    """matplotlib's pyplot on the file-only Agg backend (no display needed)."""
    mpl = require("matplotlib", purpose, extra)
    mpl.use("Agg")
    return require("matplotlib.pyplot", purpose, extra)
