"""A hypothesis state machine over the L-box FMUs, FMI 2 (fmpy's FMU2Slave) and FMI 3 (FMU3Slave).

Every rule may be chosen in any phase, so calls out of order are exercised as much as calls in
order. The oracle is the calling-sequence state machine of src/fmi/instance.rs (phases
Instantiated, Initialization, StepMode, Terminated, Failed) and the library's documented rules:

- bad values are refused at set time, the whole configuration being validated then (so a
  configuration that exitInitializationMode would refuse is refused when it is set); a set of
  several values is all or nothing;
- doStep needs StepMode, a positive finite step, the model time as communication point (within
  1e-9 relative) and must not end past a defined stop time; a step below 1e-8 s is accepted;
- FMU states may be taken in every phase but Failed and restored in every phase; a state of
  another instance, a freed one or a made-up pointer is refused; a state serialised by the
  library deserialises again (in any phase), to the same bytes, and any flipped bit or
  truncation is refused;
- no call crashes the process, every call returns OK or an error status, and a refused call
  changes nothing: every readable variable (parameters, inputs, outputs, time; FMI 2's
  fmi2Terminated status) is compared bit for bit before and after it.

The model is kept cheap: dimension 2 and a 25 mm spacing are set right before every
exitInitializationMode (about a hundred fluid particles). SCC_HYPOTHESIS_EXAMPLES (and
SCC_HYPOTHESIS_STEPS) change the number of examples (and the most rules per example) from the
defaults; a failure names its seed, and SCC_HYPOTHESIS_SEED=<seed> draws the same examples again
(the printed @reproduce_failure blob replays the shrunk one). No example database is written.
"""
import collections
import ctypes
import math
import os
import random
import shutil
import struct
import tempfile
import time

import pytest
from hypothesis import HealthCheck, seed, settings, strategies as st
from hypothesis.stateful import RuleBasedStateMachine, rule, run_state_machine_as_test
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException, printLogMessage
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.fmi3 import FMU3Slave

from fmu_helpers import FMU2, FMU3

try:  # fmpy formats the printf-style FMI 2 messages in a small C proxy
    from fmpy.logging import addLoggerProxy
except Exception:  # pragma: no cover - fmpy without its binary helper
    addLoggerProxy = None

EXAMPLES = int(os.environ.get("SCC_HYPOTHESIS_EXAMPLES") or 250)
STEPS = int(os.environ.get("SCC_HYPOTHESIS_STEPS") or 40)
# A failure names its seed; SCC_HYPOTHESIS_SEED=<seed> replays the same examples.
SEED = int(os.environ.get("SCC_HYPOTHESIS_SEED") or random.SystemRandom().randrange(2**32))

OK, DISCARD, ERROR = 0, 2, 3
INSTANTIATED, INITIALIZATION, STEP_MODE, TERMINATED, FAILED = (
    "Instantiated", "Initialization", "StepMode", "Terminated", "Failed")
PHASE_CODE = {INSTANTIATED: 0, INITIALIZATION: 1, STEP_MODE: 2, TERMINATED: 3}
NAN, INF = float("nan"), float("inf")

# Values per settable variable: (good, bad). Each value is good or bad on its own whatever the
# other variables hold (within these menus and the start values); the one combination rule the
# configuration has across variables is in `joint_ok`.
REALS = {
    "gate_lift_time": ([0.0, -0.0, 0.05, 0.1, 1.0, 1e300],
                       [NAN, INF, -INF, -1.0, 1e-300, 0.01, 0.0499]),  # (0, 0.05) refused by design
    "yield_stress": ([0.0, -0.0, 30.0, 200.0], [NAN, INF, -INF, -5.0, -1e-300]),
    "plastic_viscosity": ([9.0, 20.0, 50.0], [0.0, -0.0, -1.0, NAN, INF, -INF]),
    "density": ([2310.0, 2000.0, 2400.0], [0.0, -2310.0, NAN, INF, -INF]),
    # 0.03 leaves fewer than 4 spacings across the 100 mm hopper; 1e-5 and 1e-300 are over the
    # particle limit, 1e300 leaves no particle across anything
    "particle_spacing": ([0.025, 0.02], [0.0, -0.025, NAN, INF, -INF, 1e-300, 1e300, 0.03, 1e-5]),
    "wall_friction": ([0.0, 0.55, 1.0], [-0.1, NAN, INF, -INF]),
    "regularisation": ([1000.0, 500.0], [0.0, -1.0, NAN, INF, -INF]),
}
# Raw Python ints: ctypes wraps them to int32 silently, so 2**32 + 2 arrives as 2 and 2**40 as 0.
INTEGERS = {
    "dimension": ([2, 3, 0, 1, 4, -1, 2**31 - 1, -2**31, 2**32 + 2, 2**40, -(2**32) + 3],
                  lambda v: v in (2, 3)),
    "bars": ([0, 2, 3, 1, 4, -2, 2**33 + 1, 2**32 + 3], lambda v: v in (0, 2, 3)),
    "seed": ([0, 1, 12345, 2**31 - 1, -1, -2**31, 2**31, 2**40 + 7], lambda v: v >= 0),
}
BOOLEANS = {"aggregates": [True, False, 2]}
# References that no setter of the type may write: unknown ones, FMI 3 arrays (4 elements for
# one value), and per type the time, outputs and variables of another type (added below).
UNKNOWN_VRS = [4, 9999, 2**32 - 1, 100, 101]

STEP_SIZES = [1e-12, 1e-9, 1e-8, 1e-6, 1e-3, 0.01, 0.02, 0.05, 0.1,
              0.0, -0.0, -0.01, NAN, INF, -INF, "to_stop", "past_stop"]
POINTS = ["exact", "exact", "exact", "exact", 1e-11, 1e-6, -1e-6, 0.05, -0.05,
          NAN, INF, -INF, "zero"]
START_TIMES = [0.0, 1.0, 0.0, -0.5, 0.0, 1.0, NAN, 0.0, INF, -INF]
STOP_TIMES = [None, 0.3, None, 1.0, None, 0.0, -1.0, NAN, INF]
TARGETS = ["own", "own", "own", "stale", "foreign", "bogus", "null"]
BOGUS = [0x1000, 0x8, 0x10, 0xDEADBEEF0, 0x7FFF0000]
CORRUPTIONS = ["good", "good", "good", "pool", "pool", "truncate", "flip", "truncate_pool",
               "flip_pool", "empty", "garbage"]

CHEAP = [("Boolean", [("aggregates", False)]), ("Integer", [("dimension", 2)]),
         ("Real", [("particle_spacing", 0.025)])]

COUNTS = collections.Counter()


def wrap32(v):
    return (int(v) + 2**31) % 2**32 - 2**31


def bits(v):
    return struct.pack("<d", v)


def key(value):
    """A value compared exactly: floats by their bits (NaN equals NaN, -0.0 differs from 0.0)."""
    if isinstance(value, float):
        return bits(value)
    if isinstance(value, bool):
        return bool(value)
    return value


def status_of(call, *args, **kwargs):
    """(status, result): fmpy raises FMICallException on statuses above Warning."""
    try:
        return OK, call(*args, **kwargs)
    except FMICallException as e:
        return e.status, None


class Quiet:
    """Keeps the last messages an instance logged (the library always logs why it refuses)."""

    def __init__(self):
        self.messages = collections.deque(maxlen=5)

    def fmi2(self, _env, _name, status, _category, message):
        self.messages.append((status, message.decode(errors="replace") if message else ""))

    def fmi3(self, _env, status, _category, message):
        self.messages.append((status, message.decode(errors="replace") if message else ""))

    def last(self):
        return " | ".join(m for _, m in self.messages)


# FMI 2 messages reach the Quiet of the instance that logged them through one set of callbacks
# for the whole process. fmpy's C proxy (addLoggerProxy) keeps the Python logger it wraps in a
# single global, shared by every FMI 2 instance of the process, fmpy's default callbacks
# included: callbacks made per instance and then collected would leave every later instance
# (other test files too) logging into freed memory, and a logger that kept only this file's
# messages would silence the others. So messages of instances this file did not make go on
# to fmpy's own printer, as before this module was imported.
_SINKS = {}


def _fmi2_dispatch(env, name, status, category, message):
    sink = _SINKS.get(name.decode(errors="replace") if name else "")
    if sink is not None:
        sink.fmi2(env, name, status, category, message)
    else:
        printLogMessage(env, name, status, category, message)


_FMI2_CALLBACKS = fmi2CallbackFunctions()
_FMI2_CALLBACKS.logger = fmi2CallbackLoggerTYPE(_fmi2_dispatch)
_FMI2_CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_FMI2_CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
if addLoggerProxy is not None:
    addLoggerProxy(ctypes.byref(_FMI2_CALLBACKS))


def instantiate(env, name):
    """An instance of the session's extracted FMU, logging into a Quiet."""
    cls = FMU3Slave if env.fmi3 else FMU2Slave
    fmu = cls(guid=env.md.guid, unzipDirectory=env.dir,
              modelIdentifier=env.md.coSimulation.modelIdentifier, instanceName=name)
    log = Quiet()
    if env.fmi3:
        fmu.instantiate(logMessage=log.fmi3)
    else:
        _SINKS[name] = log
        fmu.instantiate(callbacks=_FMI2_CALLBACKS)
    return fmu, log


class Api:
    """The calls whose names differ between fmpy's FMU2Slave and FMU3Slave."""

    def __init__(self, fmu, fmi3):
        self.fmu, self.fmi3 = fmu, fmi3
        p = "fmi3" if fmi3 else "fmi2"
        self.set = {"Real": fmu.setFloat64 if fmi3 else fmu.setReal,
                    "Integer": fmu.setInt32 if fmi3 else fmu.setInteger,
                    "Boolean": fmu.setBoolean}
        self.get = {"Real": fmu.getFloat64 if fmi3 else fmu.getReal,
                    "Integer": fmu.getInt32 if fmi3 else fmu.getInteger,
                    "Boolean": fmu.getBoolean}
        self.get_state = fmu.getFMUState if fmi3 else fmu.getFMUstate
        self.set_state = fmu.setFMUState if fmi3 else fmu.setFMUstate
        self.free_state = fmu.freeFMUState if fmi3 else fmu.freeFMUstate
        self.serialize = fmu.serializeFMUState if fmi3 else fmu.serializeFMUstate
        self.deserialize = fmu.deserializeFMUState if fmi3 else fmu.deSerializeFMUstate
        raw_get = getattr(fmu, p + ("GetFMUState" if fmi3 else "GetFMUstate"))
        self.get_state_into = lambda ptr: raw_get(fmu.component, ctypes.byref(ptr))

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)


class Env:
    """Per FMI version and session: the extracted archive, the variables, and another instance
    whose live states (foreign to every machine) and serialised states (a pool to restore)
    are made once."""

    def __init__(self, path):
        self.md = read_model_description(str(path))
        self.fmi3 = self.md.fmiVersion.startswith("3")
        self.dir = extract(str(path), unzipdir=tempfile.mkdtemp(prefix="scc-fsm-"))
        kind = {"Real": "Real", "Float64": "Real", "Integer": "Integer", "Int32": "Integer",
                "Boolean": "Boolean"}
        self.vars = {}  # vr -> (name, type, causality) of the scalar variables
        for v in self.md.modelVariables:
            if getattr(v, "dimensions", None):
                continue  # FMI 3 arrays: views of the scalars, read in `snapshot`
            self.vars[v.valueReference] = (v.name, kind[v.type], v.causality)
        self.by_name = {name: vr for vr, (name, _, _) in self.vars.items()}
        self.arrays = {v.valueReference: v.name for v in self.md.modelVariables
                       if getattr(v, "dimensions", None)}
        assert set(self.arrays) <= set(UNKNOWN_VRS), self.arrays
        for name in list(REALS) + list(INTEGERS) + list(BOOLEANS):
            assert name in self.by_name, f"{name} is not a variable of {path}"
        self.typed = collections.defaultdict(list)
        for vr, (_, t, _) in sorted(self.vars.items()):
            self.typed[t].append(vr)
        self.set_pool = {t: self.pool_for(t) for t in ("Real", "Integer", "Boolean")}
        self.get_pool = {t: self.typed[t] + [vr for u, vrs in self.typed.items() if u != t
                                             for vr in vrs[:2]] + UNKNOWN_VRS
                         for t in ("Real", "Integer", "Boolean")}

        self.other, self.other_log = instantiate(self, "scc-fsm-other")
        api = Api(self.other, self.fmi3)
        self.pool = []     # (bytes, meta, snapshot) of states serialised by `other`
        self.foreign = []  # pointer values of states live in `other`

        def keep():
            state = api.get_state()
            self.foreign.append(state.value)
            self.pool.append((api.serialize(state),
                              meta_of(phase, 0.0, stop, False), snapshot(self, api)))

        phase, stop = INSTANTIATED, None
        keep()
        api.set["Integer"]([self.by_name["dimension"]], [2])
        api.set["Real"]([self.by_name["particle_spacing"], self.by_name["gate_lift_time"]],
                        [0.025, 0.0])
        phase, stop = INITIALIZATION, 0.6
        if self.fmi3:
            self.other.enterInitializationMode(startTime=0.0, stopTime=stop)
        else:
            self.other.setupExperiment(startTime=0.0, stopTime=stop)
            self.other.enterInitializationMode()
        keep()
        self.other.exitInitializationMode()
        phase = STEP_MODE
        api.step(0.0, 0.05)
        api.step(0.05, 0.05)
        keep()
        self.other.terminate()
        phase = TERMINATED
        keep()

    def pool_for(self, t):
        menus = {"Real": {n: g + b for n, (g, b) in REALS.items()},
                 "Integer": {n: vals for n, (vals, _) in INTEGERS.items()},
                 "Boolean": BOOLEANS}[t]
        filler = {"Real": 0.5, "Integer": 2, "Boolean": True}[t]
        entries = [(self.by_name[n], v) for n, vals in menus.items() for v in vals]
        settable = {self.by_name[n] for n in menus}
        wrong = [(vr, filler) for vr in sorted(self.vars) if vr not in settable]
        wrong += [(vr, filler) for vr in UNKNOWN_VRS]
        # two settable values for each wrong reference, whatever the lengths of the lists
        return st.one_of(st.sampled_from(entries), st.sampled_from(entries), st.sampled_from(wrong))

    def close(self):
        self.other.freeInstance()  # frees its live states too
        shutil.rmtree(self.dir, ignore_errors=True)


def meta_of(phase, start, stop, terminated):
    return {"phase": phase, "start": start, "stop": stop, "terminated": terminated}


def snapshot(env, api):
    """Every scalar variable, the FMI 2 fmi2Terminated status, and (FMI 3) the two arrays,
    which must equal their scalar elements."""
    out = {}
    for t, vrs in env.typed.items():
        values = api.get[t](vrs)
        for vr, v in zip(vrs, values):
            out[vr] = float(v) if t == "Real" else bool(v) if t == "Boolean" else int(v)
    if env.fmi3:
        for vr, name in env.arrays.items():
            t = "Integer" if name == "agg_passed" else "Real"
            values = api.get[t]([vr], nValues=4)
            first = 30 if t == "Integer" else 40
            assert [key(float(v) if t == "Real" else int(v)) for v in values] == \
                [key(out[first + i]) for i in range(4)], f"array {name} differs from its elements"
    else:
        out["terminated"] = api.fmu.getBooleanStatus(3)  # fmi2Terminated
    return out


def same(a, b):
    return {k: key(v) for k, v in a.items()} == {k: key(v) for k, v in b.items()}


def diff(a, b):
    return {k: (a.get(k), b.get(k)) for k in set(a) | set(b) if key(a.get(k)) != key(b.get(k))}


class Saved:
    """A state live in the machine's instance, as the oracle expects it."""

    def __init__(self, ptr, meta, snap, blob=None):
        self.ptr, self.meta, self.snap, self.blob = ptr, meta, snap, blob


class FmuMachine(RuleBasedStateMachine):
    env = None  # set per FMI version before the run

    def __init__(self):
        super().__init__()
        env = self.env
        self.fmi3 = env.fmi3
        self.fmu, self.log = instantiate(env, "scc-fsm-machine")
        self.api = Api(self.fmu, self.fmi3)
        self.phase, self.start, self.stop, self.terminated = INSTANTIATED, 0.0, None, False
        self.live = {}    # pointer value -> Saved
        self.stale = []   # pointer values this instance handed out and freed
        self.blobs = []   # (bytes, meta, snapshot) serialised by this instance
        self.snap = snapshot(env, self.api)
        self.fresh = self.snap
        COUNTS["examples"] += 1

    def teardown(self):
        self.fmu.freeInstance()  # frees the states still live

    # -- the oracle's helpers ---------------------------------------------------------------

    def now(self):
        return self.snap[0]

    def where(self):
        return (f"phase {self.phase} (start {self.start}, stop {self.stop}, terminated "
                f"{self.terminated}), t = {self.now()!r}; FMU log: {self.log.last()}")

    def call(self, what, allowed, fn, *args, changes=False, **kwargs):
        """Runs one call the oracle allows or refuses; a refusal must be an error status and
        leave every variable as it was, and so must an allowed call unless it `changes` values.
        Returns (status, result, snapshot after)."""
        COUNTS["calls"] += 1
        before = snapshot(self.env, self.api)
        assert same(before, self.snap), f"values changed between calls: {diff(self.snap, before)}"
        status, result = status_of(fn, *args, **kwargs)
        after = snapshot(self.env, self.api)
        if allowed:
            assert status == OK, f"{what}: allowed in {self.where()}, but returned {status}"
            assert changes or same(before, after), f"{what} changed {diff(before, after)}"
            COUNTS["accepted"] += 1
        else:
            assert status == ERROR, f"{what}: must be refused in {self.where()}, returned {status}"
            assert same(before, after), f"{what} was refused but changed {diff(before, after)}"
            COUNTS["refused"] += 1
        self.snap = after
        return status, result, after

    def settable(self, causality):
        if causality == "parameter":
            return self.phase in (INSTANTIATED, INITIALIZATION)
        if causality == "input":
            return self.phase in (INSTANTIATED, INITIALIZATION, STEP_MODE)
        return False

    def good(self, name, value):
        if name in REALS:
            return any(bits(value) == bits(g) for g in REALS[name][0])
        if name in INTEGERS:
            return INTEGERS[name][1](value)
        return True

    def joint_ok(self, config):
        # Lbox::new refuses aggregates in 2D: set time must refuse that configuration too.
        return not (config[self.env.by_name["aggregates"]] and
                    config[self.env.by_name["dimension"]] == 2)

    def do_set(self, t, entries):
        """setReal/Float64, setInteger/Int32, setBoolean of (vr, raw value) entries."""
        env = self.env
        allowed, expected = True, dict(self.snap)
        values = []
        for vr, raw in entries:
            value = float(raw) if t == "Real" else wrap32(raw) if t == "Integer" else bool(raw)
            values.append(raw)
            info = env.vars.get(vr)
            if info is None or info[1] != t or not self.settable(info[2]) \
                    or not self.good(info[0], value):
                allowed = False
            else:
                expected[vr] = value
        if allowed and not self.joint_ok(expected):
            allowed = False
            COUNTS["sets refused for the combination"] += 1
        what = f"set{t}({[vr for vr, _ in entries]}, {values!r})"
        _, _, after = self.call(what, allowed, self.api.set[t], [vr for vr, _ in entries], values,
                                changes=True)
        if allowed:
            assert same(after, expected), f"{what} set {diff(expected, after)}"

    def pick(self, target, index):
        """A pointer for `target`, or None when there is none of that kind."""
        if target == "own":
            if not self.live:
                return None
            return sorted(self.live)[index % len(self.live)]
        if target == "stale":
            return self.stale[index % len(self.stale)] if self.stale else BOGUS[index % len(BOGUS)]
        if target == "foreign":
            return self.env.foreign[index % len(self.env.foreign)]
        if target == "bogus":
            return BOGUS[index % len(BOGUS)]
        return None  # null

    # -- rules ----------------------------------------------------------------------------

    @rule(data=st.data(), t=st.sampled_from(["Real", "Integer", "Boolean"]))
    def set_values(self, data, t):
        """One, two or three values; lists mix good and bad values and references."""
        entries = data.draw(st.lists(self.env.set_pool[t], min_size=1, max_size=3),
                            label="entries")
        self.do_set(t, entries)

    @rule(data=st.data(), t=st.sampled_from(["Real", "Integer", "Boolean"]))
    def get_values(self, data, t):
        vrs = data.draw(st.lists(st.sampled_from(self.env.get_pool[t]), min_size=1, max_size=4),
                        label="vrs")
        allowed = all(vr in self.env.vars and self.env.vars[vr][1] == t for vr in vrs)
        _, values, _ = self.call(f"get{t}({vrs})", allowed, self.api.get[t], vrs)
        if allowed:
            conv = float if t == "Real" else bool if t == "Boolean" else int
            assert [key(conv(v)) for v in values] == [key(self.snap[vr]) for vr in vrs]

    def experiment_ok(self, start, stop):
        return (self.phase == INSTANTIATED and math.isfinite(start)
                and (stop is None or (math.isfinite(stop) and stop >= start)))

    @rule(start=st.sampled_from(START_TIMES), stop=st.sampled_from(STOP_TIMES))
    def setup_experiment(self, start, stop):
        if self.fmi3:  # FMI 3 has no fmi3SetupExperiment: its arguments go with enter
            return self.enter_initialization(start, stop)
        allowed = self.experiment_ok(start, stop)
        self.call(f"setupExperiment({start}, {stop})", allowed,
                  self.fmu.setupExperiment, startTime=start, stopTime=stop)
        if allowed:
            self.start, self.stop = start, stop
            COUNTS[f"experiments from {start}"] += 1

    @rule(start=st.sampled_from(START_TIMES), stop=st.sampled_from(STOP_TIMES))
    def enter_initialization(self, start, stop):
        if self.fmi3:
            allowed = self.experiment_ok(start, stop)
            self.call(f"enterInitializationMode({start}, {stop})", allowed,
                      self.fmu.enterInitializationMode, startTime=start, stopTime=stop)
            if allowed:
                self.start, self.stop = start, stop
                COUNTS[f"experiments from {start}"] += 1
        else:
            allowed = self.phase == INSTANTIATED
            self.call("enterInitializationMode()", allowed, self.fmu.enterInitializationMode)
        if allowed:
            self.phase = INITIALIZATION

    @rule()
    def exit_initialization(self):
        if self.phase == INITIALIZATION:
            for t, values in CHEAP:  # keep the run cheap: 2D, 25 mm
                self.do_set(t, [(self.env.by_name[n], v) for n, v in values])
        if self.phase == INITIALIZATION and self.start != 0.0:
            # The L-box starts with the gate: exit fails and the instance is in error.
            COUNTS["calls"] += 1
            status, _ = status_of(self.fmu.exitInitializationMode)
            assert status == ERROR, f"exit with start time {self.start}: {status}"
            assert same(snapshot(self.env, self.api), self.snap)
            self.phase = FAILED
            COUNTS["failed"] += 1
            return
        allowed = self.phase == INITIALIZATION
        _, _, after = self.call("exitInitializationMode()", allowed, self.fmu.exitInitializationMode,
                                changes=True)
        if allowed:
            self.phase = STEP_MODE
            assert after[0] == 0.0, "initialised at t = 0"

    @rule(h=st.sampled_from([0.01, 0.02, 0.05]))
    def proceed(self, h):
        """The call a master makes next in the oracle's phase (from the start after an error
        or the end), so that long sequences reach step mode and stay there."""
        if self.phase == INSTANTIATED:  # FMI 2 keeps the experiment set up before, if any
            self.enter_initialization(0.0, None)
        elif self.phase == INITIALIZATION:
            self.exit_initialization()
        elif self.phase == STEP_MODE and not self.terminated:
            self.do_step("exact", h if self.stop is None else min(h, max(self.stop - self.now(), 1e-12)))
        else:
            self.reset()

    # Rules are drawn alike: two more entries for `proceed` keep runs in step mode longer.
    @rule(h=st.sampled_from([0.05, 0.01]))
    def proceed_too(self, h):
        self.proceed(h)

    @rule(h=st.sampled_from([1e-3, 0.02]))
    def proceed_again(self, h):
        self.proceed(h)

    @rule(point=st.sampled_from(POINTS), size=st.sampled_from(STEP_SIZES))
    def do_step(self, point, size):
        now = self.now()
        t = now if point == "exact" else 0.0 if point == "zero" else now + point
        if size in ("to_stop", "past_stop"):
            h = (self.stop - now if self.stop is not None else 0.05) + (1e-3 if size == "past_stop" else 0.0)
        else:
            h = size
        stop = self.stop
        allowed = (self.phase == STEP_MODE and not self.terminated
                   and math.isfinite(h) and h > 0.0
                   and math.isfinite(t) and abs(t - now) <= 1e-9 * (1.0 + abs(now))
                   and (stop is None or now + h <= stop + 1e-9 * (1.0 + abs(stop))))
        what = f"doStep({t!r}, {h!r})"
        if not allowed:
            self.call(what, False, self.api.step, t, h)
            return
        COUNTS["calls"] += 1
        before = snapshot(self.env, self.api)
        assert same(before, self.snap), f"values changed between calls: {diff(self.snap, before)}"
        status, _ = status_of(self.api.step, t, h)
        after = snapshot(self.env, self.api)
        self.snap = after
        if status == DISCARD:  # the physics may end the run: terminated, no further steps
            COUNTS["discards"] += 1
            self.terminated = True
            assert self.fmi3 or after["terminated"], "a Discard reports fmi2Terminated"
            return
        assert status == OK, f"{what}: allowed in {self.where()}, returned {status}"
        COUNTS["accepted"] += 1
        COUNTS["steps"] += 1
        assert bits(after[0]) == bits(now + h), f"{what}: time {after[0]!r}, not {now + h!r}"
        for vr, (_, _, causality) in self.env.vars.items():
            if causality in ("parameter", "input"):
                assert key(after[vr]) == key(before[vr]), f"{what} changed {self.env.vars[vr][0]}"

    @rule()
    def terminate(self):
        allowed = self.phase == STEP_MODE
        self.call("terminate()", allowed, self.fmu.terminate)
        if allowed:
            self.phase = TERMINATED

    @rule()
    def reset(self):
        _, _, after = self.call("reset()", True, self.fmu.reset, changes=True)
        self.phase, self.start, self.stop, self.terminated = INSTANTIATED, 0.0, None, False
        assert same(after, self.fresh), f"reset left {diff(self.fresh, after)}"

    def meta(self):
        return meta_of(self.phase, self.start, self.stop, self.terminated)

    @rule(which=st.sampled_from(["new", "new", "new"] + TARGETS[:-1]), index=st.integers(0, 15))
    def get_state(self, which, index):
        allowed = self.phase != FAILED
        if which == "new":
            _, ptr, _ = self.call("getFMUstate()", allowed, self.api.get_state)
            if allowed:
                assert ptr.value and ptr.value not in self.live and ptr.value not in self.stale
                self.live[ptr.value] = Saved(ptr, self.meta(), self.snap)
            return
        value = self.pick(which, index)
        if value is None:
            return
        ptr = self.live[value].ptr if which == "own" else ctypes.c_void_p(value)
        allowed = allowed and which == "own"
        self.call(f"getFMUstate(into {which} {value:#x})", allowed, self.api.get_state_into, ptr)
        assert ptr.value == value, "the pointer is kept (overwritten in place or refused)"
        if allowed:
            self.live[value] = Saved(ptr, self.meta(), self.snap)

    @rule(which=st.sampled_from(TARGETS), index=st.integers(0, 15))
    def set_state(self, which, index):
        value = self.pick(which, index)
        saved = self.live.get(value) if which == "own" else None
        ptr = saved.ptr if saved else ctypes.c_void_p(value)
        _, _, after = self.call(f"setFMUstate({which} {value})", saved is not None,
                                self.api.set_state, ptr, changes=True)
        if saved:
            m = saved.meta
            self.phase, self.start, self.stop, self.terminated = (
                m["phase"], m["start"], m["stop"], m["terminated"])
            assert same(after, saved.snap), f"restored state differs: {diff(saved.snap, after)}"

    @rule(which=st.sampled_from(TARGETS), index=st.integers(0, 15))
    def free_state(self, which, index):
        value = self.pick(which, index)
        saved = self.live.get(value) if which == "own" else None
        ptr = saved.ptr if saved else ctypes.c_void_p(value)
        self.call(f"freeFMUstate({which} {value})", saved is not None or value is None,
                  self.api.free_state, ptr)
        if saved:
            assert ptr.value is None, "freeFMUstate sets the pointer to NULL"
            del self.live[value]
            self.stale.append(value)
        else:
            assert ptr.value == value, "a refused free leaves the pointer"

    @rule(which=st.sampled_from(TARGETS), index=st.integers(0, 15))
    def serialize(self, which, index):
        value = self.pick(which, index)
        saved = self.live.get(value) if which == "own" else None
        ptr = saved.ptr if saved else ctypes.c_void_p(value)
        _, blob, _ = self.call(f"serializeFMUstate({which} {value})", saved is not None,
                               self.api.serialize, ptr)
        if not saved:
            return
        m = saved.meta
        # src/persist.rs: "SCCSTATE", kind and format version, then the envelope (strings
        # behind one-byte lengths here, all shorter than 128 bytes).
        assert blob[:8] == b"SCCSTATE" and blob[8:18] == b"\x09fmu-state" and blob[18] == 3
        n = blob[19]
        assert blob[20:20 + n] == b"lbox"
        o = 20 + n
        o += 1 + blob[o]
        assert blob[o] == PHASE_CODE[m["phase"]] and blob[o + 1] == int(m["terminated"])
        start, stop = struct.unpack_from("<dd", blob, o + 2)
        assert bits(start) == bits(m["start"])
        assert bits(stop) == bits(NAN if m["stop"] is None else m["stop"])
        if saved.blob is not None:
            assert blob == saved.blob, "one state serialises to the same bytes every time"
        saved.blob = blob
        self.blobs.append((blob, m, saved.snap))

    @rule()
    def round_trip(self):
        """getFMUstate, serialize, deserialize at once: a state the library saved in this phase
        must come back, and serialise to the same bytes again."""
        if self.phase == FAILED:
            return self.get_state("new", 0)
        before = set(self.live)
        self.get_state("new", 0)
        (made,) = set(self.live) - before
        self.serialize("own", sorted(self.live).index(made))
        blob = self.live[made].blob
        self.deserialize("good", "new", len(self.blobs) - 1, 0)
        (restored,) = set(self.live) - before - {made}
        self.serialize("own", sorted(self.live).index(restored))
        assert self.live[restored].blob == blob

    @rule(source=st.sampled_from(CORRUPTIONS), into=st.sampled_from(["new", "new"] + TARGETS[:-1]),
          index=st.integers(0, 15), where=st.integers(0, 2**24))
    def deserialize(self, source, into, index, where):
        own = self.blobs or self.env.pool
        if source in ("pool", "truncate_pool", "flip_pool"):
            own = self.env.pool
        blob, meta, snap = own[index % len(own)]
        good = source in ("good", "pool")
        if source.startswith("truncate"):
            blob = blob[:where % len(blob)]
        elif source.startswith("flip"):
            bit = where % (8 * len(blob))
            blob = bytearray(blob)
            blob[bit // 8] ^= 1 << (bit % 8)
            blob = bytes(blob)
        elif source == "empty":
            blob = b""
        elif source == "garbage":
            blob = b"SCCSTATE\x09fmu-state\x03" + bytes(range(where % 64))
        if into == "new":
            value, ptr = None, ctypes.c_void_p()
        else:
            value = self.pick(into, index)
            if into == "own" and value is None:
                return
            ptr = self.live[value].ptr if into == "own" else ctypes.c_void_p(value)
        allowed = good and into in ("new", "own")
        COUNTS["deserialize good" if good else "deserialize corrupted"] += 1
        what = f"deserializeFMUstate({source}, {len(blob)} bytes, into {into} {value})"
        self.call(what, allowed, self.api.deserialize, blob, ptr)
        if allowed:
            assert ptr.value and (into == "new" or ptr.value == value)
            self.live[ptr.value] = Saved(ptr, meta, snap, blob)
        else:
            assert ptr.value == value, "a refused deserialisation leaves the pointer"


@pytest.fixture(scope="module", params=[FMU2, FMU3], ids=["fmi2", "fmi3"])
def env(request):
    e = Env(request.param)
    yield e
    e.close()


def test_calling_sequence_state_machine(env):
    """Random calling sequences against the phase oracle; see the module docstring."""
    COUNTS.clear()
    FmuMachine.env = env
    began = time.monotonic()
    try:
        run_state_machine_as_test(seed(SEED)(FmuMachine), settings=settings(
            max_examples=EXAMPLES, stateful_step_count=STEPS, deadline=None, database=None,
            derandomize=False, print_blob=True, suppress_health_check=[HealthCheck.too_slow]))
    except BaseException as e:
        e.add_note(f"hypothesis seed {SEED}: rerun with SCC_HYPOTHESIS_SEED={SEED}")
        raise
    print(f"\n{'fmi3' if env.fmi3 else 'fmi2'} (seed {SEED}, {EXAMPLES} examples of up to "
          f"{STEPS} rules): {dict(COUNTS)} in {time.monotonic() - began:.1f} s")
    assert COUNTS["examples"] >= EXAMPLES, dict(COUNTS)
