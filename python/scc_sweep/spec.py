"""What a sweep runs: value specifications ("10:200:8", "0.5,1,2"), the grid, the run keys.

Everything here is checked before any task starts; a mistake is a `SpecError` with a message
that names the argument.
"""
import hashlib
import itertools
import json
import math

# Short names accepted on the command line beside the FMU's own (--viscosity for
# plastic_viscosity, --spacing for particle_spacing).
ALIASES = {"viscosity": "plastic_viscosity", "spacing": "particle_spacing"}

# Values beyond this many runs need --max-runs: a typo in a count should not queue a year.
DEFAULT_MAX_RUNS = 10_000


class SpecError(ValueError):
    """A sweep argument that cannot be run; the message says which and why."""


def variable_kind(variable):
    """'real', 'int' or 'bool' for an fmpy ModelVariable (FMI 2 or 3 type names)."""
    return {"Integer": "int", "Int32": "int", "Int64": "int", "Boolean": "bool"}.get(variable.type, "real")


def settable(md):
    """The FMU's inputs and parameters by name, in the model description's order."""
    return {v.name: v for v in md.modelVariables if v.causality in ("input", "parameter")}


def outputs(md):
    return [v.name for v in md.modelVariables if v.causality == "output"]


def start_values(md):
    """The start value of every input and parameter, typed."""
    out = {}
    for name, v in settable(md).items():
        if v.start is not None:
            out[name] = convert(v.start, variable_kind(v), name)
    return out


def resolve_name(md, name):
    """The FMU variable a command-line name means (dashes or underscores, or an alias)."""
    name = name.strip().replace("-", "_")
    name = ALIASES.get(name, name)
    variables = settable(md)
    if name not in variables:
        raise SpecError(f"unknown variable {name!r}: this FMU's inputs and parameters are "
                        + ", ".join(variables))
    return name


def convert(text, kind, name):
    """One value of a variable of `kind` from text (or a number), checked for type."""
    if kind == "bool":
        if isinstance(text, bool):
            return text
        word = str(text).strip().lower()
        if word in ("1", "true", "yes", "on"):
            return True
        if word in ("0", "false", "no", "off"):
            return False
        raise SpecError(f"{name}: {text!r} is not a boolean (true/false)")
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise SpecError(f"{name}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise SpecError(f"{name}: {text!r} is not a finite number")
    if kind == "int":
        if value != int(value):
            raise SpecError(f"{name} is an integer; {text!r} is not")
        return int(value)
    return value


def parse_values(text, kind, name):
    """The values of one argument: "a:b:n" (n evenly spaced from a to b, both included),
    "a:b:n:log" (geometric), "v1,v2,..." (a list) or "v" (one value)."""
    text = str(text).strip()
    if not text:
        raise SpecError(f"{name}: empty value")
    if ":" in text:
        parts = text.split(":")
        if len(parts) not in (3, 4) or (len(parts) == 4 and parts[3] not in ("lin", "log")):
            raise SpecError(f"{name}: a range is start:stop:count or start:stop:count:log, got {text!r}")
        if kind == "bool":
            raise SpecError(f"{name} is a boolean: give true,false rather than a range")
        start, stop = (convert(p, "real", name) for p in parts[:2])
        count = convert(parts[2], "int", f"{name} (count)")
        if count < 1:
            raise SpecError(f"{name}: the range {text!r} is empty (count {count})")
        if count == 1 and start != stop:
            raise SpecError(f"{name}: one value from {start:g} to {stop:g}? give count >= 2 or one value")
        if len(parts) == 4 and parts[3] == "log":
            if start <= 0 or stop <= 0:
                raise SpecError(f"{name}: a log range needs positive ends, got {text!r}")
            values = [start * (stop / start) ** (i / (count - 1)) if count > 1 else start for i in range(count)]
            values[-1] = stop
        else:
            values = [start + (stop - start) * i / (count - 1) if count > 1 else start for i in range(count)]
        values = [convert(v if kind != "int" else round(v, 9), kind, name) for v in values]
    else:
        items = [p.strip() for p in text.split(",")]
        if any(not p for p in items):
            raise SpecError(f"{name}: empty item in the list {text!r}")
        values = [convert(p, kind, name) for p in items]
    if len(set(values)) != len(values):
        raise SpecError(f"{name}: repeated values in {text!r}")
    return values


class Sweep:
    """The runs of a sweep: an ordered list of axes (name -> values), their product.

    `axes` maps an FMU variable (or "mix") to its values; `mixes` maps a mix name to the
    variables it sets. Each run is the FMU's start values updated by one point of the grid."""

    def __init__(self, md, axes, mixes=None, end_time=None, interval=None, stop_at_rest=True):
        self.md = md
        self.axes = dict(axes)
        self.mixes = mixes or {}
        experiment = md.defaultExperiment
        self.end_time = float(end_time if end_time is not None else experiment.stopTime)
        self.interval = float(interval if interval is not None else experiment.stepSize)
        self.stop_at_rest = bool(stop_at_rest)
        if not (self.end_time > 0 and math.isfinite(self.end_time)):
            raise SpecError(f"--end-time must be a positive number of seconds, got {self.end_time}")
        if not (0 < self.interval <= self.end_time):
            raise SpecError(f"--interval must be in (0, end time {self.end_time:g}] s, got {self.interval}")
        for name, values in self.axes.items():
            if not values:
                raise SpecError(f"{name}: no values")
        if "mix" in self.axes:
            clash = sorted({v for m in self.axes["mix"] for v in self.mixes[m]} & set(self.axes))
            if clash:
                raise SpecError(f"--mix sets {', '.join(clash)}: drop --{clash[0].replace('_', '-')} "
                                "or sweep the variables instead of the mixes")
        self.defaults = start_values(md)

    def __len__(self):
        return math.prod(len(v) for v in self.axes.values())

    def swept(self):
        """The axes with more than one value."""
        return [name for name, values in self.axes.items() if len(values) > 1]

    def settings(self):
        return {"end_time": self.end_time, "interval": self.interval, "stop_at_rest": self.stop_at_rest}

    def runs(self):
        """(key, label, values) of every run, in grid order (the last axis fastest)."""
        names = list(self.axes)
        for point in itertools.product(*(self.axes[n] for n in names)):
            chosen = dict(zip(names, point))
            values = dict(self.defaults)
            mix = chosen.pop("mix", None)
            if mix is not None:
                values.update(self.mixes[mix])
            values.update(chosen)
            yield run_key(values, self.settings()), mix, values


def run_key(values, settings):
    """The identity of a run: a hash of every value set and the run settings. Rows of the
    results file are keyed on it, so a run is written once however often it is computed."""
    text = json.dumps({"values": values, "settings": settings}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]
