"""sea_toolchain: the sea-toolchain C++ layers as a Python library.

The same code as the five tools, called in-process: ``read_log`` reads a CSV log into numpy columns,
``identify`` is sea-identify (its keywords are sea-identify's flags), ``design`` is sea-design (its keywords are
sea-design's flags), and ``Device`` is what sea-chirp and sea-run do on a port: a serial device, a sea-sim
pseudo-terminal, or ``"sim"``, the virtual SEA in-process. For the same inputs the results are those of the
tools to the last digit: ``Model.save`` writes the model.json sea-identify writes and ``Design.save`` the
controller.json sea-design writes, byte for byte.

    import sea_toolchain as sea
    log = sea.read_log("out/chirp.csv")
    model = sea.identify(log, poles=2, zeros=0)
    design = sea.design(model, config="configs/design-recommended.json")
    with sea.Device("sim", sim_config="configs/sim.json", seed=1) as dev:
        chirp = dev.chirp(amplitude=50, f0_hz=0.1, f1_hz=20, duration_s=10)
        run = dev.run(design, duration_s=6, reference="step:0.5@1")

Errors are exceptions whose message is the tool's one-line error, one class per exit code: ``UsageError`` (2),
``DataError`` (3), ``DeviceError`` (4), ``FaultError`` (5), ``FitError`` (6), all subclasses of ``Error`` (each
has ``exit_code``). Long work releases the GIL; Ctrl-C during a chirp or a run stops the device (STOP,
acknowledged, as the tools do) and raises KeyboardInterrupt; during a fit or a design it raises
KeyboardInterrupt when the computation returns.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import warnings
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._core import DataError, Design, DeviceError, Error, FaultError, FitError, Model, UsageError

__version__: str = _core.__version__
__all__ = [
    "Error", "UsageError", "DataError", "DeviceError", "FaultError", "FitError",
    "IncompleteLogWarning", "Log", "ChirpLog", "RunLog", "Model", "Design", "Device",
    "read_log", "identify", "design",
]


class Log:
    """A signal log: every column of the CSV as a numpy array, by name (``log.t``, ``log.u``, ``log.y``, and
    in a run log ``log.r``, ``log.u0``, ``log.d_e``, ...), its ``# key: value`` metadata and its path.

    ``t``, ``u`` and ``y`` are the columns picked by ``read_log``'s column names (the same as sea-identify's
    --time-col, --input-col, --output-col); ``lines`` holds the file line of each row (for messages).
    The arrays are the reader's own buffers, not copies.
    """

    def __init__(self, raw: Mapping[str, Any]):
        self.path: str = raw["path"]
        self.metadata: Dict[str, str] = dict(raw["metadata"])
        self.columns: Dict[str, np.ndarray] = dict(raw["columns"])
        self.t: np.ndarray = raw["t"]
        self.u: np.ndarray = raw["u"]
        self.y: np.ndarray = raw["y"]
        self.seq: np.ndarray = raw["seq"]
        self.lines: np.ndarray = raw["lines"]

    def __getattr__(self, name: str) -> np.ndarray:
        columns = self.__dict__.get("columns", {})
        if name in columns:
            return columns[name]
        raise AttributeError(f"{self.__dict__.get('path', 'log')}: no column '{name}' "
                             f"(the log has {', '.join(columns) or 'none'})")

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.path!r}, {len(self)} rows, columns {list(self.columns)})"


class ChirpLog(Log):
    """The log of ``Device.chirp`` (seq, t, u, y) and ``stats``: samples, planned, missing, saturated, the u
    and y range and the largest deviation of u from the planned chirp (sea-chirp's summary)."""

    stats: Dict[str, Any]


class RunLog(Log):
    """The log of ``Device.run`` (seq, t, r, y, u, u0, u_d, d_e, s2, flags), its ``metrics`` (sea-run's:
    max_abs_e, rms_e, ..., mean_d_e), the ``summary`` lines sea-run prints (the comparison with sea-design's
    prediction when the scenario is the predicted one) and how it ``end``-ed."""

    metrics: Dict[str, float]
    summary: list
    end: str


class IncompleteLogWarning(UserWarning):
    """A log whose closing ``# end:`` line says the recording ended early, taken with ``accept_incomplete=True``
    (sea-identify --accept-incomplete's warning)."""


def _check_complete(log: "Log", accept_incomplete: bool, stacklevel: int) -> None:
    warning = _core._check_complete(log.path, log.metadata, bool(accept_incomplete))
    if warning:
        warnings.warn(warning, IncompleteLogWarning, stacklevel=stacklevel + 1)


def _read_log(path: Union[str, os.PathLike], time_col: str = "t", input_col: str = "u", output_col: str = "y",
              seq_col: str = "seq", sample_time_s: float = 0.0) -> Log:
    return Log(_core.read_log(os.fspath(path), time_col, input_col, output_col, seq_col, float(sample_time_s)))


def read_log(path: Union[str, os.PathLike], *, time_col: str = "t", input_col: str = "u", output_col: str = "y",
             seq_col: str = "seq", sample_time_s: float = 0.0) -> Log:
    """Reads a CSV log as the tools read it (sea::io::read_log): ``#`` comment lines, a header row, numbers.

    Columns may be given by name or 1-based number; ``sample_time_s`` > 0 builds t = k T for a log without a
    time column. Raises DataError with the reader's one-line message (file, line, what was expected).

    Any log is read, also one whose closing ``# end:`` line says the recording ended early (a run stopped by
    Ctrl-C, a fault): ``log.metadata["end"]`` says how it ended. identify() refuses such a log with DataError,
    as sea-identify does, unless ``accept_incomplete=True`` (then an IncompleteLogWarning)."""
    return _read_log(path, time_col, input_col, output_col, seq_col, sample_time_s)


def _word(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, complex):
        return f"{v.real!r}{v.imag:+}i"
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return os.fspath(v) if isinstance(v, os.PathLike) else str(v)


def _flag_words(tool: str, flags: Mapping[str, Any], rejected: Mapping[str, str],
                delimiters: Mapping[str, str] = {}) -> list:
    """Keywords as the tool's command-line words: poles=2 -> --poles=2, no_dob=True -> --no-dob, a list -> a
    comma-separated value (orders=(1, 4) -> --orders=1:4). None and False leave a flag out."""
    words = []
    for key, value in flags.items():
        if key in rejected:
            raise UsageError(f"{tool}: '{key}' is not a keyword here: {rejected[key]}")
        if value is None or value is False:
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            words.append(flag)
            continue
        if isinstance(value, (list, tuple, np.ndarray)):
            text = delimiters.get(key, ",").join(_word(x) for x in value)
        else:
            text = _word(value)
        words.append(f"{flag}={text}")
    return words


def _signals(data: Union[Log, str, os.PathLike], u: Any, y: Any, what: str, accept_incomplete: bool) -> Tuple:
    if isinstance(data, (str, os.PathLike)):
        data = _read_log(data)
    if isinstance(data, Log):
        if u is not None or y is not None:
            raise UsageError(f"identify(): give a Log or t, u, y arrays as the {what}, not both")
        _check_complete(data, accept_incomplete, 3)
        seq = data.seq if data.seq.shape[0] else None
        return (data.t, data.u, data.y, seq, data.lines, data.path)
    if u is None or y is None:
        raise UsageError(f"identify(): the {what} needs t, u and y (or a Log)")
    return (data, u, y, None, None, "")


_IDENTIFY_REJECTED = {
    "output": "use model.save(path)",
    "plot_dir": "use sea-identify --plot-dir, or plot model and log with matplotlib",
    "export": "use sea-identify --export",
    "time_col": "give read_log(path, time_col=...) the column names",
    "input_col": "give read_log(path, input_col=...) the column names",
    "output_col": "give read_log(path, output_col=...) the column names",
    "seq_col": "give read_log(path, seq_col=...) the column names",
    "sample_time_s": "give read_log(path, sample_time_s=...) the sample time",
}


def identify(t: Union[Log, str, os.PathLike, Sequence[float], np.ndarray], u: Any = None, y: Any = None, *,
             validate: Union[Log, str, os.PathLike, None] = None, **flags: Any) -> Model:
    """Identifies G(s) from a logged chirp: sea-identify, in-process.

    ``identify(log, poles=2, zeros=0)`` or ``identify(t, u, y, ...)`` (arrays of equal length) or
    ``identify("log.csv", ...)``. The keywords are sea-identify's flags with ``_`` for ``-``: poles, zeros,
    delay ("auto" or samples), max_delay, offset ("estimate", "mean", "initial", "none"), initial_state
    ("auto", "zero", "estimate"), min_fit, trim_s, time_tol, orders ((1, 4) or "1:4"), no_global,
    max_iterations, estimate_initial_state, friction ("auto", "none", "coulomb", "stribeck"; the result's
    ``friction`` is a dict or None), accept_incomplete. ``validate`` is a second log to validate on.
    A log (or Log) whose ``# end:`` line says the recording ended early is refused with DataError unless
    ``accept_incomplete=True`` (then an IncompleteLogWarning), as sea-identify does.

    Returns a Model (model.json in memory; ``save`` writes the file sea-identify -o writes, byte for byte for
    the same log). Raises UsageError (bad keywords, exit 2), DataError (bad data, 3), FitError (no
    acceptable model, 6), with sea-identify's one-line message.
    """
    accept = bool(flags.pop("accept_incomplete", False))
    est = _signals(t, u, y, "estimation data", accept)
    val = _signals(validate, None, None, "validation data", accept) if validate is not None else None
    words = _flag_words("identify()", flags, _IDENTIFY_REJECTED, {"orders": ":"})
    return _core._identify(est, val, words)


_DESIGN_REJECTED = {
    "output": "use design.save(path)",
    "plot_dir": "use sea-design --plot-dir",
    "front": "use sea-design --front (or sweep design() over a knob: scripts/examples/design_front.py)",
}


def design(model: Union[Model, str, os.PathLike, None] = None, *,
           config: Union[str, os.PathLike, Mapping[str, Any], None] = None, **flags: Any) -> Design:
    """Designs the controller for a model: sea-design, in-process.

    ``model`` is a Model, the path of a model.json, or None with ``num=[...], den=[...]``. ``config`` is a
    design config file (configs/design.json's format) or the same as a dict; without it the paper's design.
    The keywords are sea-design's flags with ``_`` for ``-``: poles (a list, complex allowed), rate_hz, dmax,
    dob_ratio, dmax_floor, q_cutoff_hz (Hz or "auto"), switching, observer, observer_poles, no_dob, no_ismc,
    force, tune, sim_config, num, den.

    Returns a Design (controller.json in memory with sea-design's prediction; ``save`` writes the file
    sea-design -o writes, byte for byte). Raises UsageError (2) or DataError (3) with sea-design's message.
    """
    config_text = None
    words = _flag_words("design()", flags, _DESIGN_REJECTED)
    if isinstance(config, Mapping):
        config_text = json.dumps(config)
    elif config is not None:
        words.append(f"--config={os.fspath(config)}")
    if isinstance(model, Model):
        return _core._design(model, "", config_text, words)
    path = os.fspath(model) if model is not None else ""
    return _core._design(None, path, config_text, words)


class Device:
    """A session with an actuator: a serial port ("/dev/ttyACM0"), a sea-sim pseudo-terminal ("/dev/pts/N"),
    or "sim", the virtual SEA in-process (``sim_config``: configs/sim.json's format, default the shipped one;
    ``seed``: its noise seed). Use it as a context manager; ``close()`` stops an activity still going.

    Opening it shakes hands with the device, stops an activity left running and clears a watchdog fault (any
    latched fault with ``clear_fault=True``), as sea-chirp and sea-run do. Raises DeviceError (no answer, a
    protocol mismatch), FaultError (a latched fault), DataError (a bad sim config), UsageError (a bad port).
    """

    def __init__(self, port: str, *, sim_config: Union[str, os.PathLike, None] = None, seed: int = 1,
                 baud: int = 921600, retries: int = 3, reply_timeout_s: float = 0.1, clear_fault: bool = False,
                 _sim_misbehave: str = ""):
        # _sim_misbehave: the tools' hidden test hook --sim-misbehave (stop@S, silent@S, deaf@S, mute), "sim" only.
        self._dev = _core._Device(str(port), os.fspath(sim_config) if sim_config is not None else None, int(seed),
                                  int(baud), int(retries), float(reply_timeout_s), bool(clear_fault),
                                  str(_sim_misbehave))

    @property
    def port(self) -> str:
        return self._dev.port

    def info(self) -> Dict[str, Any]:
        """The device's INFO (a fresh handshake): name, firmware, protocol_version, limits, state, fault."""
        return self._dev.info()

    def close(self) -> None:
        """Stops an activity still going and closes the link (idempotent)."""
        self._dev.close()

    def __enter__(self) -> "Device":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _with_output(self, output, name, record):
        if output is not None:
            return record(os.fspath(output))
        tmp = tempfile.mkdtemp(prefix="sea_toolchain_")
        try:
            return record(os.path.join(tmp, name))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def chirp(self, output: Union[str, os.PathLike, None] = None, *, config: Union[str, os.PathLike, None] = None,
              force: bool = False, **flags: Any) -> ChirpLog:
        """Excites the actuator with the device's chirp and logs it: sea-chirp, in-process.

        The keywords are sea-chirp's flags: f0_hz, f1_hz, duration_s, amplitude, offset, fade_s, settle_s,
        rate_hz, repeat, decimate, over ``config`` (default configs/chirp.json as sea-chirp finds it). The log
        is written to ``output`` (refused if it exists unless ``force``) or a temporary file, and returned as a
        ChirpLog. Raises DataError (a bad chirp: nothing moved), DeviceError, FaultError; Ctrl-C stops the
        device and raises KeyboardInterrupt (the log at ``output`` keeps what was recorded).
        """
        words = _flag_words("chirp()", flags, {"port": "give it to Device()", "output": "the first argument",
                                               "plot": "plot the log with matplotlib"})
        if config is not None:
            words.append(f"--config={os.fspath(config)}")

        def record(path):
            stats = self._dev.chirp(path, bool(force), words)
            log = ChirpLog(_core.read_log(path))
            log.stats = stats
            return log

        return self._with_output(output, "chirp.csv", record)

    def run(self, design: Union[Design, str, os.PathLike], duration_s: Optional[float] = None,
            reference: str = "zero", output: Union[str, os.PathLike, None] = None, *, force: bool = False,
            tolerance: float = 0.25) -> RunLog:
        """Uploads a controller, verifies it by read-back, runs the loop and logs it: sea-run, in-process.

        ``design`` is a Design or a controller.json path; ``reference`` sea-run's --reference (step:A[@t0],
        sine:A,f[@t0], square:A,f[@t0], chirp:A,f0,f1,T[@t0] (a sweep the device makes, repeated until the run ends),
        zero, file:REF.csv); ``duration_s`` (at most 24 h; 0: until Ctrl-C) defaults
        to the prediction's scenario, else 6.
        Returns a RunLog with sea-run's metrics and summary. Raises FaultError (the device stopped on a
        fault), DeviceError (link lost, a device that stopped early or went silent), DataError (a controller the
        device refused, a bad file), UsageError; Ctrl-C stops the
        device and raises KeyboardInterrupt.
        """
        tmp = None
        if isinstance(design, Design):
            path = design.path
            if not path:
                tmp = tempfile.mkdtemp(prefix="sea_toolchain_")
                path = os.path.join(tmp, "controller.json")
                with open(path, "w", encoding="utf-8") as f:  # not design.save(): its path stays its own
                    f.write(design.to_json())
        else:
            path = os.fspath(design)

        def record(out):
            r = self._dev.run(path, str(reference), None if duration_s is None else float(duration_s), out,
                              bool(force), float(tolerance))
            log = RunLog(_core.read_log(out))
            log.metrics, log.summary, log.end = r["metrics"], list(r["summary"]), r["end"]
            return log

        try:
            return self._with_output(output, "run.csv", record)
        finally:
            if tmp is not None:
                shutil.rmtree(tmp, ignore_errors=True)
