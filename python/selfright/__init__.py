"""selfright from Python: trials, runs, results folders and comparisons.

The functions here call the same C++ the ``selfright`` command line runs (the ``_selfright``
module, built with pybind11), so a run from Python writes the folder ``selfright run`` writes,
row for row. Units are SI; angles are in degrees only in names that end in ``_deg``.

    >>> import selfright
    >>> t = selfright.trial(wing_amplitude_deg=76, leg_amplitude_deg=40, phase=0.5)
    >>> t.outcome
    'success'

Errors in the input (a config key, a value out of range, an unknown engine) raise
:class:`InputError` with the command line's one-line message (file, key, value, allowed range).
See docs/python.md for the reference, docs/columns.md for the table's columns and
docs/trial_json.md for the trial's fields.
"""

from __future__ import annotations

import io
import json
import math
import os
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Optional, Union

from . import _selfright as _core

__all__ = [
    "InputError",
    "RunStopped",
    "Trial",
    "Results",
    "Comparison",
    "EffectiveConfig",
    "trial",
    "run",
    "load",
    "compare",
    "check",
    "columns",
    "trial_schema",
    "ENGINES",
]

InputError = _core.InputError
InputError.__doc__ = (
    "Bad input (config, key, value, engine): the message is the command line's, one line per "
    "problem, naming the source, the key, the value and what is allowed. A ValueError."
)
RunStopped = _core.RunStopped
RunStopped.__doc__ = (
    "run(progress=...) stopped by its callback returning False: the finished rows are kept in "
    "the folder, and run(..., out=that folder, resume=True) finishes it. A RuntimeError."
)

#: The engines, in the order the reports use.
ENGINES = tuple(_core.engines())

PathLike = Union[str, "os.PathLike[str]"]


# ------------------------------------------------------------------ settings


def _toml_value(key: str, value: Any) -> str:
    """A Python value as the TOML value text ``--set KEY=VALUE`` takes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            # Spelled as TOML spells it, so the config reader names the key and its range.
            return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k} = {_toml_value(key, v)}" for k, v in value.items()) + "}"
    if isinstance(value, Iterable):
        return "[" + ", ".join(_toml_value(key, v) for v in value) + "]"
    if hasattr(value, "item"):  # a NumPy scalar
        return _toml_value(key, value.item())
    raise InputError(
        f"<python>: settings['{key}'] = {value!r}: not a TOML value "
        "(allowed: bool, int, float, str, or a list or dict of them)"
    )


def _settings(settings: Optional[Mapping[str, Any]], argument: Optional[Mapping[str, str]] = None):
    """(key, TOML text, the argument that gave it) triples for the C++ side; ``argument`` names
    keyword arguments that stand for a key (trial's wing_amplitude_deg), else settings['KEY']."""
    if settings is None:
        return []
    if not isinstance(settings, Mapping):
        raise InputError(
            f"<python>: settings = {settings!r}: not a dict "
            "(allowed: {'TABLE.KEY': value, ...}, e.g. {'robot.friction_coefficient': 0.6})"
        )
    out = []
    for key, value in settings.items():
        if not isinstance(key, str):
            raise InputError(f"<python>: settings key {key!r}: not a string (allowed: 'TABLE.KEY')")
        name = (argument or {}).get(key, f"settings['{key}']")
        out.append((key, _toml_value(key, value), name))
    return out


def _config(config: Optional[PathLike]) -> Optional[str]:
    return None if config is None else os.fspath(config)


# ------------------------------------------------------------------ dictionaries


def columns():
    """results.csv's column dictionary (docs/columns.md) as a DataFrame: name, unit, type,
    meaning."""
    import pandas as pd

    return pd.DataFrame(_core.columns(), columns=["name", "unit", "type", "meaning"])


def trial_schema():
    """The fields of ``trial --json`` / :attr:`Trial.json` (docs/trial_json.md) as a DataFrame:
    path, type, unit, meaning."""
    import pandas as pd

    return pd.DataFrame(_core.trial_schema(), columns=["path", "type", "unit", "meaning"])


_COLUMN_TYPES = {name: kind for name, _unit, kind, _meaning in _core.columns()}


def _typed(frame):
    """results.csv read as text, typed by the column dictionary: categoricals for names,
    booleans for true/false columns, nullable integers where a count can be missing, NaN (or
    <NA>) only for an empty field."""
    import pandas as pd

    out = {}
    for name in frame.columns:
        text = frame[name]
        missing = text == ""
        kind = _COLUMN_TYPES.get(name)
        if kind is None:  # a [grid.sweep] key: a number, or one of named choices
            numbers = pd.to_numeric(text.where(~missing), errors="coerce")
            kind = "number" if numbers[~missing].notna().all() else "category"
        if kind == "number":
            out[name] = pd.to_numeric(text.where(~missing), errors="raise").astype("float64")
        elif kind == "integer":
            values = pd.to_numeric(text.where(~missing), errors="raise")
            out[name] = values.astype("Int64" if missing.any() else "int64")
        elif kind == "boolean":
            values = text.map({"true": True, "false": False, "": pd.NA})
            out[name] = values.astype("boolean" if missing.any() else "bool")
        elif kind == "category":
            out[name] = text.where(~missing).astype("category")
        elif kind == "list":  # one number per wing cycle of a repeated trial
            out[name] = text.map(lambda t: [float(v) for v in t.split(";")] if t else [])
        else:
            out[name] = text.where(~missing)
    return pd.DataFrame(out, index=frame.index)


def _read_rows(path: Path):
    import pandas as pd

    text = pd.read_csv(path, dtype=str, keep_default_na=False, na_filter=False)
    return _typed(text)


# ------------------------------------------------------------------ check


class EffectiveConfig(str):
    """The effective config (every default filled in) as TOML text, with its hash and cell
    count; ``str(c)`` is what ``selfright check CONFIG`` prints above its last line."""

    config_hash: str
    cells: int

    def __new__(cls, toml: str, config_hash: str, cells: int):
        obj = super().__new__(cls, toml)
        obj.config_hash = config_hash
        obj.cells = cells
        return obj

    @property
    def toml(self) -> str:
        return str(self)


def check(config: Optional[PathLike] = None, settings: Optional[Mapping[str, Any]] = None):
    """Validates a config (None: the embedded paper.toml) with ``settings`` overrides
    (``{'TABLE.KEY': value}``, as ``--set``) and returns the :class:`EffectiveConfig`. Raises
    :class:`InputError` with every problem."""
    d = _core.check(_config(config), _settings(settings))
    return EffectiveConfig(d["toml"], d["config_hash"], d["cells"])


# ------------------------------------------------------------------ trial

#: trial's keyword arguments and the config keys they set.
_TRIAL_ARGUMENTS = {
    "trial.wing_amplitude_deg": "wing_amplitude_deg",
    "trial.leg_amplitude_deg": "leg_amplitude_deg",
    "trial.phase": "phase",
    "control.single_stroke": "single_stroke",
}


class Trial:
    """One engine's trial at one point.

    Attributes: ``outcome`` (success, success_while_closing, failure, or a reason the trial has
    no valid outcome), ``success`` (bool, None without a valid outcome), ``reason``,
    ``predicted_outcome`` (Eq. 22), ``side``, ``t_success_s``, ``success_stroke``, ``energy``
    (the budget, a dict in J), ``ledger`` (dict, J), ``counts`` (special cases), ``anchor`` (an
    anchor's diagnostics, None for the template), ``events`` (a DataFrame, one row per event),
    ``trajectory`` (a DataFrame with the columns of ``selfright trial --trajectory``), and
    ``json``, the whole object ``selfright trial --json`` prints (docs/trial_json.md).
    """

    _VALID = ("success", "success_while_closing", "failure")

    def __init__(self, data: dict, trajectory_csv: str):
        self.json = data
        self._trajectory_csv = trajectory_csv
        self._trajectory = None
        for key in ("engine", "wing_amplitude_deg", "leg_amplitude_deg", "phase", "outcome",
                    "reason", "side", "t_success_s", "predicted_outcome", "energy", "ledger",
                    "counts", "t_end_s", "steps"):
            setattr(self, key, data[key])
        self.success_stroke = data["success_stroke"] if data["t_success_s"] is not None else None
        self.anchor = data.get("anchor")
        self.success = None if self.outcome not in self._VALID else self.outcome == "success"

    @property
    def events(self):
        import pandas as pd

        cols = ["t_s", "step", "kind", "tip", "dE_J", "contact_work_J", "motor_work_J",
                "modes_before", "modes_after"]
        return pd.DataFrame(self.json["events"], columns=cols)

    @property
    def trajectory(self):
        if self._trajectory is None:
            import pandas as pd

            self._trajectory = pd.read_csv(io.StringIO(self._trajectory_csv))
        return self._trajectory

    def __repr__(self) -> str:
        e = self.energy
        return (
            f"<selfright.Trial {self.engine} wing {self.wing_amplitude_deg} deg, leg "
            f"{self.leg_amplitude_deg} deg, phase {self.phase}: {self.outcome}; E_cum "
            f"{e['E_cum_J'] * 1e3:.3f} mJ, E_barrier {e['E_barrier_J'] * 1e3:.3f} mJ>"
        )


def trial(
    wing_amplitude_deg: Optional[float] = None,
    leg_amplitude_deg: Optional[float] = None,
    phase: Optional[float] = None,
    engine: str = "template",
    single_stroke: bool = False,
    settings: Optional[Mapping[str, Any]] = None,
    sample_hz: Optional[float] = None,
    config: Optional[PathLike] = None,
    repeated: Optional[int] = None,
) -> Trial:
    """One trial, as ``selfright trial``: the config's [trial] point (None: the embedded
    paper.toml's) with the amplitudes and phase given here, on one engine ("template",
    "bullet" or "mujoco"); ``single_stroke`` holds the leg after its first stroke;
    ``settings`` overrides config keys (``{'robot.friction_coefficient': 0.6}``);
    ``sample_hz`` samples the trajectory uniformly (else the engine's own samples);
    ``repeated`` = R runs replicate R of the repeated attempts (``selfright trial --repeated R``:
    wing cycles one after another with [repeated]'s noise; ``Trial.json["attempts"]`` has each
    cycle). The GIL is released while the trial runs."""
    if repeated is not None and (isinstance(repeated, bool) or not isinstance(repeated, int)):
        raise InputError(
            f"<python>: repeated = {repeated!r}: not a replicate number (allowed: an integer "
            "in [0, repeated.replicates - 1], or None for one attempt)"
        )
    extra = {}
    if wing_amplitude_deg is not None:
        extra["trial.wing_amplitude_deg"] = wing_amplitude_deg
    if leg_amplitude_deg is not None:
        extra["trial.leg_amplitude_deg"] = leg_amplitude_deg
    if phase is not None:
        extra["trial.phase"] = phase
    if single_stroke:
        extra["control.single_stroke"] = True
    pairs = _settings(settings) + _settings(extra, _TRIAL_ARGUMENTS)
    hz = None if sample_hz is None else float(sample_hz)
    if repeated is not None and not -(2**62) < repeated < 2**62:
        raise InputError(f"<python>: repeated = {repeated}: outside the allowed range")
    data, csv = _core.trial(_config(config), pairs, engine, hz, repeated)
    return Trial(json.loads(data), csv)


# ------------------------------------------------------------------ results folders


class Results:
    """A finished results folder (``selfright run --out DIR``).

    ``rows``: results.csv as a DataFrame typed by the column dictionary (docs/columns.md; a
    sweep's folder);
    ``agreement``: agreement.json as a dict; ``report_path``: report.md; ``manifest``:
    manifest.json; ``folder``; ``exit_code`` (0, or 1 when a threshold failed; None for a
    folder loaded from disk)."""

    def __init__(self, folder: PathLike, exit_code: Optional[int] = None):
        self.folder = Path(folder)
        if not (self.folder / "manifest.json").is_file():
            raise InputError(
                f"<python>: folder = {os.fspath(folder)}: is not a finished results folder "
                "(needs manifest.json)"
            )
        self.exit_code = exit_code
        self._rows = None

    @property
    def rows(self):
        """results.csv, typed; an analysis run (barrier_map, energy_landscape, design) has
        none and raises InputError."""
        if self._rows is None:
            path = self.folder / "results.csv"
            if not path.is_file():
                kind = self.manifest.get("analysis", "this analysis")
                raise InputError(
                    f"<python>: folder = {os.fspath(self.folder)}: has no results.csv ({kind} "
                    "writes its own tables; see its report.md)"
                )
            self._rows = _read_rows(path)
        return self._rows

    @property
    def agreement(self) -> dict:
        return json.loads((self.folder / "agreement.json").read_text())

    @property
    def manifest(self) -> dict:
        return json.loads((self.folder / "manifest.json").read_text())

    @property
    def report_path(self) -> Path:
        return self.folder / "report.md"

    def _table(self, name: str, what: str):
        import pandas as pd

        path = self.folder / name
        if not path.is_file():
            raise InputError(
                f"<python>: folder = {os.fspath(self.folder)}: has no {name} ({what})"
            )
        frame = pd.read_csv(path, dtype={"setting": "string", "variant": "string"},
                            keep_default_na=False, na_values=[""])
        for col in ("engine", "variant", "setting", "source"):
            if col in frame.columns:
                frame[col] = frame[col].astype("category")
        return frame

    @property
    def probabilities(self):
        """probabilities.csv as a DataFrame: per engine, variant, setting, cell and attempt_k
        = 1..repeated.attempts, the replicates (`trials`, `not_valid`), `righted`,
        `P_righted` with its 95 % Wilson bounds `P_lo`, `P_hi`, and `P_independent`, the
        independence prediction from the single-attempt phase map (NaN where there is none).
        Raises InputError for a run without repeated attempts."""
        return self._table("probabilities.csv", 'written when engines.attempts has "repeated"')

    @property
    def measured(self):
        """measured_comparison.csv as a DataFrame: per measured cell and attempt_k, one row for
        the measurement (`source` = "measured") and one per engine: `trials`, `righted`,
        `P_righted`, `P_lo`, `P_hi`. The scores (Brier, log-likelihood, cells outside the
        measured interval) are ``agreement["repeated"]["measured"]``. Raises InputError for a
        run without a [measured] file."""
        return self._table("measured_comparison.csv", "written when the config has [measured] file")

    def __repr__(self) -> str:
        return f"<selfright.Results {os.fspath(self.folder)}>"


def load(folder: PathLike) -> Results:
    """A finished results folder as :class:`Results`."""
    return Results(folder)


def _progress_callback(progress):
    """The callback run() hands the C++ side: the caller's, a tqdm bar, or none."""
    if callable(progress):
        return progress, None
    if progress is False:
        return None, None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, None
    bar = {}

    def update(done, total):
        if "bar" not in bar:
            bar["bar"] = tqdm(total=total, unit="trial")
        bar["bar"].update(done - bar["bar"].n)
        return True

    return update, bar


def run(
    config: Optional[PathLike] = None,
    out: Optional[PathLike] = None,
    settings: Optional[Mapping[str, Any]] = None,
    threads: int = 0,
    resume: bool = False,
    refine: int = 0,
    progress: Union[None, bool, Callable[[int, int], Optional[bool]]] = None,
    quiet: bool = True,
) -> Results:
    """``selfright run``: every engine and attempt of a config (None: the embedded paper.toml)
    over its grid into ``out`` (None: results/NAME-UTCSTAMP, as the CLI), then the report.
    ``settings`` are ``--set`` overrides; ``threads`` 0 uses every core. ``progress``:
    a callback ``f(done, total)`` after each trial (return False to stop), False for none, or
    None for a tqdm bar when tqdm is importable. The GIL is released while trials run; Ctrl-C
    (KeyboardInterrupt) stops the run after the trials in flight, keeping their rows for
    ``resume=True``. ``quiet=False`` prints the CLI's progress lines on stderr. Returns the
    folder as :class:`Results`."""
    pairs = _settings(settings)
    set_texts = [f"{k}={v}" for k, v, _argument in pairs]
    callback, bar = _progress_callback(progress)
    try:
        rc, folder = _core.run(_config(config), pairs, "" if out is None else os.fspath(out),
                               int(threads), bool(quiet), bool(resume), int(refine), set_texts,
                               callback)
    finally:
        if bar and "bar" in bar:
            bar["bar"].close()
    return Results(folder, rc)


# ------------------------------------------------------------------ compare


class Comparison:
    """``selfright compare A B``: ``json`` is what ``--out`` writes as agreement.json, ``text``
    the terminal table, ``table`` one DataFrame row per map (phase, setting, cells, agreement,
    kappa, cells only A or only B calls a success, boundary offset), ``shifts`` one row per map
    and leg amplitude with B's signed boundary shift against A."""

    def __init__(self, data: dict, text: str):
        self.json = data
        self.text = text

    @property
    def table(self):
        import pandas as pd

        keep = [{k: v for k, v in m.items() if k != "rows"} for m in self.json["maps"]]
        return pd.DataFrame(keep)

    @property
    def shifts(self):
        import pandas as pd

        rows = []
        for m in self.json["maps"]:
            for r in m["rows"]:
                rows.append({"phase": m["phase"], "setting": m["setting"], **r})
        return pd.DataFrame(rows)

    def __str__(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return self.text


def compare(
    a: Union[PathLike, Results],
    b: Union[PathLike, Results],
    engine_a: str = "template",
    engine_b: str = "bullet",
    attempt: str = "whole",
    attempt_b: Optional[str] = None,
    phase: Union[None, float, Iterable[float]] = None,
) -> Comparison:
    """Agreement between two results folders on the maps and cells they share, and B's signed
    boundary shift against A per leg amplitude, as ``selfright compare``."""
    fa = os.fspath(a.folder if isinstance(a, Results) else a)
    fb = os.fspath(b.folder if isinstance(b, Results) else b)
    phases = [] if phase is None else ([float(phase)] if isinstance(phase, (int, float))
                                       else [float(p) for p in phase])
    data, text = _core.compare(fa, fb, engine_a, engine_b, attempt, attempt_b or "", phases)
    return Comparison(json.loads(data), text)


# ------------------------------------------------------------------ docstrings from the code


def _dictionary(entries, title):
    """The C++ dictionaries (the same tables docs/columns.md and docs/trial_json.md print) as
    docstring text, so help() cannot drift from the code."""
    lines = [title]
    for name, unit, kind, meaning in entries:
        lines.append(f"    {name} ({kind}{', ' + unit if unit else ''}): {meaning}")
    return "\n".join(lines)


Results.__doc__ += "\n\n" + _dictionary(_core.columns(), "Columns of ``rows`` (docs/columns.md):")
Trial.__doc__ += "\n\n" + _dictionary(
    [(path, unit, kind, meaning) for path, kind, unit, meaning in _core.trial_schema()],
    "Fields of ``json`` (docs/trial_json.md):",
)
