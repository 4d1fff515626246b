"""Serialised FMU states of the L-box FMUs: a good one round-trips bit for bit across processes,
and every corrupted one is refused by fmi2DeSerializeFMUstate / fmi3DeserializeFMUState, with
the instance unchanged and still usable.

The layout of a serialised state (src/persist.rs and Instance::serialize in src/fmi/instance.rs,
postcard encoding): 8-byte magic "SCCSTATE", the kind "fmu-state" and the format version (a
varint-length-prefixed string and a varint), then the envelope: model identity and build string
(varint-length-prefixed), phase u8, terminated u8, start f64, stop f64 (NaN: none), the model's
bytes behind a varint length (model time f64, inputs-changed flag u8, ...), then a CRC-32
(zlib.crc32, little-endian u32) of everything before it. Floats are little-endian.
"""
import collections
import json
import struct
import subprocess
import sys
import zlib

import pytest
from fmpy.fmi1 import FMICallException

from conftest import ROOT
from fmu_helpers import FMU2, FMU3, Slave

CHEAP = {"dimension": 2, "particle_spacing": 0.025, "gate_lift_time": 0.0}
H = 0.05


def bits(v):
    return struct.pack("<d", v).hex()


def snapshot(s):
    """Every scalar variable, floats by their bits."""
    out = {}
    for name, v in s.vars.items():
        if getattr(v, "dimensions", None):
            continue
        value = s.get(name)
        out[name] = bits(value) if isinstance(value, float) else int(value)
    return out


def api(s):
    f = s.fmu
    if s.fmi3:
        return f.getFMUState, f.setFMUState, f.freeFMUState, f.serializeFMUState, f.deserializeFMUState
    return f.getFMUstate, f.setFMUstate, f.freeFMUstate, f.serializeFMUstate, f.deSerializeFMUstate


def started(path, steps):
    s = Slave(path)
    s.initialize(**CHEAP)
    for _ in range(steps):
        s.step(H)
    return s


def serialized(s):
    get, _, free, serialize, _ = api(s)
    state = get()
    blob = serialize(state)
    free(state)
    return blob


def varint(blob, at):
    """The postcard varint at `at`: (value, length in bytes)."""
    value, n = 0, 0
    while blob[at + n] & 0x80:
        value |= (blob[at + n] & 0x7F) << (7 * n)
        n += 1
    return value | (blob[at + n] << (7 * n)), n + 1


def encode_varint(value):
    out = bytearray()
    while value >= 0x80:
        out.append((value & 0x7F) | 0x80)
        value >>= 7
    out.append(value)
    return bytes(out)


class Layout:
    """Offsets of the fields of one serialised state."""

    def __init__(self, blob):
        assert blob[:8] == b"SCCSTATE"
        kind_len = blob[8]
        assert blob[9:9 + kind_len] == b"fmu-state"
        self.version = 9 + kind_len
        self.identity = self.version + varint(blob, self.version)[1]
        self.build = self.identity + 1 + blob[self.identity]
        self.phase = self.build + 1 + blob[self.build]
        self.terminated = self.phase + 1
        self.start = self.phase + 2
        self.stop = self.start + 8
        self.model_len = self.stop + 8
        length, n = varint(blob, self.model_len)
        self.model = self.model_len + n
        self.crc = self.model + length
        assert self.crc + 4 == len(blob), "the model bytes run to the checksum"
        assert zlib.crc32(blob[:-4]) == struct.unpack_from("<I", blob, self.crc)[0]
        self.time = self.model
        self.inputs_changed = self.model + 8


def with_model_length(blob, at, length):
    """`blob` with the model's length field replaced by `length` (re-encoded), resealed."""
    _, n = varint(blob, at.model_len)
    body = blob[:at.model_len] + encode_varint(length) + blob[at.model_len + n:-4]
    return body + struct.pack("<I", zlib.crc32(body))


def patched(blob, offset, fmt, value):
    """`blob` with the field at `offset` rewritten and the checksum recomputed."""
    body = bytearray(blob[:-4])
    struct.pack_into(fmt, body, offset, value)
    return bytes(body) + struct.pack("<I", zlib.crc32(bytes(body)))


def test_a_good_state_round_trips_bit_for_bit_across_processes(tmp_path):
    """Serialise after two steps here, deserialise in a fresh Python through fmpy, step both
    alike: outputs equal exactly, and the subprocess serialises the same bytes as this process
    at the same points (right after the restore and after the steps)."""
    for path in (FMU2, FMU3):
        s = started(path, 2)
        blob = serialized(s)
        (tmp_path / "state.bin").write_bytes(blob)
        for _ in range(3):
            s.step(H)
        reference = snapshot(s)
        blob_after = serialized(s)
        script = f"""
import json, struct, sys
sys.path.insert(0, {str(ROOT / 'tests' / 'python')!r})
from fmu_helpers import Slave
from test_fmu_state_corruption import api, serialized, snapshot, H
s = Slave({str(path)!r}, instance="elsewhere")
get, set_state, free, serialize, deserialize = api(s)
state = deserialize(open({str(tmp_path / 'state.bin')!r}, "rb").read())
again = serialize(state)
set_state(state)
free(state)
s.time = 2 * H
for _ in range(3):
    s.step(H)
print(json.dumps({{"again": again.hex(), "outputs": snapshot(s), "after": serialized(s).hex()}}))
s.free()
"""
        out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                             cwd=str(ROOT / "tests" / "python"))
        assert out.returncode == 0, out.stderr
        got = json.loads(out.stdout.strip().splitlines()[-1])
        assert bytes.fromhex(got["again"]) == blob, f"{path.name}: restored state serialises anew"
        assert got["outputs"] == reference, f"{path.name}: outputs after the same steps"
        assert bytes.fromhex(got["after"]) == blob_after, f"{path.name}: state after the steps"
        s.free()


def corruptions(blob):
    """(kind, description, bytes) of corrupted states; every one must be refused."""
    n = len(blob)
    for length in sorted({0, 1, 7, 8, 12, 16, n // 2, n - 4, n - 1}):
        yield "truncated", f"first {length} of {n} bytes", blob[:length]
    # every bit of the first and last 64 bytes, and a sample spread over the rest
    positions = set(range(0, 64 * 8)) | set(range((n - 64) * 8, n * 8))
    stride = max(1, (n - 128) // 300)
    positions |= {byte * 8 + byte % 8 for byte in range(64, n - 64, stride)}
    for bit in sorted(positions):
        flipped = bytearray(blob)
        flipped[bit // 8] ^= 1 << (bit % 8)
        yield "bit flip", f"bit {bit % 8} of byte {bit // 8}", bytes(flipped)
    at = Layout(blob)
    for what, offset, fmt, value in [
        ("model time NaN", at.time, "<d", float("nan")),
        ("model time -5", at.time, "<d", -5.0),
        ("model time 1e300", at.time, "<d", 1e300),
        ("stop time -1", at.stop, "<d", -1.0),
        ("stop time before the model time", at.stop, "<d", 0.001),
        ("phase 9", at.phase, "<B", 9),
        ("phase 4 (Failed)", at.phase, "<B", 4),
        ("terminated 7", at.terminated, "<B", 7),
        ("start time NaN", at.start, "<d", float("nan")),
        ("start time inf", at.start, "<d", float("inf")),
        ("format version 2 (the hand-written layout)", at.version, "<B", 2),
        ("kind fmu-stata", 9, "<9s", b"fmu-stata"),
        ("inputs-changed flag 5", at.inputs_changed, "<B", 5),
        ("identity lbux", at.identity + 1, "<4s", b"lbux"),
        ("another build", at.build + 1, "<12s", b"libscc 9.9.9"),
    ]:
        yield "patched", what, patched(blob, offset, fmt, value)
    for what, length in [
        ("model length + 1", at.crc - at.model + 1),
        ("model length - 1", at.crc - at.model - 1),
        ("model length 2**63", 2**63),
        ("model length 2**64 - 1", 2**64 - 1),
    ]:
        yield "patched", what, with_model_length(blob, at, length)


@pytest.mark.parametrize("path", [FMU2, FMU3], ids=["fmi2", "fmi3"])
def test_every_corrupted_state_is_refused_and_changes_nothing(path):
    s = started(path, 2)
    get, set_state, free, serialize, deserialize = api(s)
    blob = serialized(s)
    at = Layout(blob)
    # The patching is sound: rewriting a field with its own value (checksum recomputed) is
    # accepted, so the patched states below are refused for their values alone.
    same_time = struct.unpack_from("<d", blob, at.time)[0]
    control = patched(blob, at.time, "<d", same_time)
    assert control == blob
    existing = deserialize(control)
    kept = snapshot(s)
    tried, refused_into_existing = collections.Counter(), 0
    for i, (kind, what, bad) in enumerate(corruptions(blob)):
        tried[kind] += 1
        into = existing if i % 7 == 0 else None  # now and then over a live state
        with pytest.raises(FMICallException) as e:
            deserialize(bad, into) if into is not None else deserialize(bad)
        assert e.value.status == 3, f"{kind} ({what}): status {e.value.status}"
        if into is not None:
            refused_into_existing += 1
            assert into.value == existing.value
        if kind != "bit flip" or i % 50 == 0:
            assert snapshot(s) == kept, f"{kind} ({what}) was refused but changed the instance"
    assert snapshot(s) == kept
    s.step(H)  # still usable
    stepped = snapshot(s)
    # the live state over which refused states were written is intact
    set_state(existing)
    free(existing)
    assert snapshot(s) == kept
    s.time = 2 * H
    s.step(H)
    assert snapshot(s) == stepped
    counts = f"{path.name}: {dict(tried)} corrupted states refused, {refused_into_existing} of them over a live state"
    print("\n" + counts)
    assert tried["truncated"] >= 8 and tried["bit flip"] >= 450 and tried["patched"] >= 6, counts
    s.free()
