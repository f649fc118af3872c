"""Composition: the rendering nodes' versions of a region merged sample by sample.

Seed 5.1: all rendering nodes transmit a region at once; each node compares,
pixel by pixel, its data with what arrives from upstream and sends the closer
one on.  Seed 6.2.1: what a sample carries is its *shader ID* (2 bytes) and
that instance's own *transfer map* -- only the varying parameters the
instance reads from the rendering nodes, each in the format of its slot in the
instance's pixel memory (binary32, or fixed point rounded half-even and
saturated: what ``pfman.runtime.store_value`` does).  Four more bytes of every
transfer carry the depth; the seed's effective bandwidth (5.6 GB/s of
6.4 GB/s) already leaves them out, and so does our accounting.

Contract
--------
* ``MapField(name, address, fmt, count)``: one parameter of a map, ``count``
  elements of ``fmt`` (a fixedfloat format) at ``address`` of the instance's
  pixel memory.  ``MapLayout(shader_id, fields)``: ``bytes`` = 2 + the fields'
  bytes per sample.
* ``encode(layout, values)``: ``values[name]`` is (n, count) float64; returns
  the (n, bytes - 2) uint8 payload, fields in layout order, each element
  little-endian.
* ``NodeTransfer``: one node's region: per lane ``ids`` (uint16, 0 = nothing
  drawn), depth key (``key``, ``tie``), binary32 depth ``z``; ``maps[id] =
  (lanes, payload)`` with ``lanes`` sorted.
* ``compose(transfers)``: merged in network order (node 0 most upstream);
  at each stage a sample from downstream replaces the upstream one only when
  its key is smaller (ties keep the upstream sample; keys never tie between
  different triangles, sim.raster).  Returns a ``RegionTransfer``: ``ids``,
  ``z``, ``maps`` as above, and ``bytes`` = sum over samples of 2 + the map
  bytes of the sample's instance (a sample with nothing drawn sends its 2-byte
  ID 0 only).
* ``SEED_BUDGET``: the seed's figures (6.2): 142 bytes per pixel at 30 Hz for
  1280x1024, from 5.6 GB/s.  ``budget_bytes_per_sample(samples_per_frame,
  hz=30)`` = 5.6e9 / (hz * samples).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fixedfloat import Fixed, FloatFormat

ID_BYTES = 2
EFFECTIVE_BYTES_PER_S = 5.6e9          # seed 6.2: 6.4 GB/s less the 4 depth bytes of 32
SEED_BUDGET = {"bytes_per_pixel": 142, "width": 1280, "height": 1024, "hz": 30,
               "effective_bytes_per_s": EFFECTIVE_BYTES_PER_S}


def budget_bytes_per_sample(samples_per_frame: int, hz: float = 30.0) -> float:
    """Composition bytes each sample may carry at ``hz`` frames per second."""
    return EFFECTIVE_BYTES_PER_S / (hz * samples_per_frame)


@dataclass(frozen=True)
class MapField:
    name: str
    address: int
    fmt: object
    count: int = 1

    @property
    def nbytes(self) -> int:
        return self.fmt.nbytes * self.count


@dataclass(frozen=True)
class MapLayout:
    shader_id: int
    fields: tuple = ()

    @property
    def bytes(self) -> int:
        """Bytes per sample: the shader ID and every field."""
        return ID_BYTES + sum(f.nbytes for f in self.fields)


def _field_bytes(fmt, values: np.ndarray) -> np.ndarray:
    """(n, count * fmt.nbytes) little-endian bytes of (n, count) values."""
    n = len(values)
    if isinstance(fmt, FloatFormat):
        if fmt.width != 32 or fmt.nbytes != 4:
            raise NotImplementedError(f"transfer of {fmt} parameters (binary32 only)")
        # numpy's float64 -> float32 cast is IEEE round-to-nearest-even
        return np.ascontiguousarray(values, dtype="<f4").view(np.uint8).reshape(n, -1)
    raw = np.asarray(Fixed.from_float(values.reshape(-1), fmt, rounding="half_even",
                                      overflow="saturate").raw).astype("<i8")
    return raw.view(np.uint8).reshape(n, -1, 8)[:, :, :fmt.nbytes].reshape(n, -1)


def encode(layout: MapLayout, values: dict) -> np.ndarray:
    """The map payload of ``values`` (module doc)."""
    parts = []
    n = 0
    for f in layout.fields:
        v = np.asarray(values[f.name], dtype=np.float64)
        v = v.reshape(len(v), -1)
        if v.shape[1] != f.count:
            raise ValueError(f"map field {f.name}: {v.shape[1]} values per sample, expected "
                             f"{f.count}")
        n = len(v)
        parts.append(_field_bytes(f.fmt, v))
    if not parts:
        return np.zeros((n, 0), dtype=np.uint8)
    return np.concatenate(parts, axis=1)


@dataclass
class NodeTransfer:
    ids: np.ndarray
    key: np.ndarray
    tie: np.ndarray
    z: np.ndarray
    maps: dict = field(default_factory=dict)


@dataclass
class RegionTransfer:
    ids: np.ndarray
    z: np.ndarray
    maps: dict
    bytes: int

    def instances(self) -> list:
        return sorted(self.maps)


def compose(transfers: list, layouts: dict, samples: int | None = None) -> RegionTransfer:
    """Merge the nodes' transfers of one region (module doc); ``layouts``:
    shader ID -> MapLayout (for the byte count); ``samples``: how many of the
    region's lanes are image samples (a region at the image's edge has fewer;
    default all) -- only they are sent."""
    if not transfers:
        raise ValueError("compose needs at least one rendering node's transfer")
    first = transfers[0]
    if len(transfers) == 1:                    # nothing to merge
        total = ID_BYTES * (len(first.ids) if samples is None else samples)
        total += sum((layouts[s].bytes - ID_BYTES) * len(lanes)
                     for s, (lanes, _) in first.maps.items())
        return RegionTransfer(first.ids, first.z, dict(first.maps), int(total))
    node = np.zeros(len(first.ids), dtype=np.int64)
    key, tie = first.key.copy(), first.tie.copy()
    for k, t in enumerate(transfers[1:], start=1):
        closer = (t.key < key) | ((t.key == key) & (t.tie < tie))
        node[closer] = k
        key[closer], tie[closer] = t.key[closer], t.tie[closer]
    lanes = np.arange(len(node))
    ids = np.zeros(len(node), dtype=np.uint16)
    z = np.ones(len(node), dtype=np.float32)
    for k, t in enumerate(transfers):
        mine = node == k
        ids[mine], z[mine] = t.ids[mine], t.z[mine]
    maps = {}
    total = ID_BYTES * (len(ids) if samples is None else samples)
    for sid in np.unique(ids):
        sid = int(sid)
        if sid == 0:
            continue
        use = np.nonzero(ids == sid)[0]
        width = layouts[sid].bytes - ID_BYTES
        payload = np.empty((len(use), width), dtype=np.uint8)
        for k, t in enumerate(transfers):
            from_k = node[use] == k
            if not from_k.any():
                continue
            src_lanes, src = t.maps[sid]
            rows = np.searchsorted(src_lanes, lanes[use[from_k]])
            payload[from_k] = src[rows]
        maps[sid] = (use, payload)
        total += width * len(use)
    return RegionTransfer(ids, z, maps, int(total))
