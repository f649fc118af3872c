"""``HostArray``: the numpy-array behaviour ``Fixed`` and ``Float`` share.

A ``Fixed`` or ``Float`` is one numpy array of stored words (``.raw`` /
``.bits``) and one format.  Everything here works on that array on the host,
the way numpy works on an ndarray, and charges **no PE cycles**:

* shape: ``shape``, ``ndim``, ``size``, ``len``, iteration, ``T``,
  ``transpose``, ``reshape``, ``ravel``, ``flatten``, ``squeeze``,
  ``broadcast_to``, ``copy``; ``concatenate``, ``stack``, ``broadcast_to``
  below.  Results are views where numpy's are (``x.T``, ``x[1:]``,
  ``x.reshape(...)``: writing through them writes ``x``); ``flatten`` and
  ``copy`` copy; ``broadcast_to`` is read-only, as in numpy.
* indexing: ints, slices, boolean masks, integer arrays (numpy's rules).
* item assignment ``x[idx] = y`` is a host store (no cycles): ``y`` of the
  same class and format is copied bit for bit; a Python/numpy number or
  array is converted exactly as ``type(x).from_float(y, x.fmt)`` converts
  it (its default rounding); another format or class raises TypeError
  naming both.
* ``np.asarray(x)`` (``__array__``): the decoded values, float32 for
  binary32, float64 otherwise (exact for every Float format; for Fixed
  exact where ``|raw| < 2**53``), then ``dtype=`` if asked (numpy's astype).
  ``copy=False`` is honoured only for binary32 / binary64 (a float view of
  the bits, sharing memory); everything else is decoded into a new array and
  raises ValueError with ``copy=False``.

numpy ufuncs and array functions (``np.sqrt(x)``, ``np.concatenate``) are
routed by ``fixedfloat.array_protocol``.

A subclass provides ``_store`` (the stored-word array), ``_like(store)``
(the same class and format around another stored-word array, no copy),
``_decoded()`` (numbers), ``_native_view()`` (a zero-copy float view or
None), ``_encode(values)`` (numbers to stored words of ``fmt``) and
``_convert_hint`` (how to convert another format of the same class).
"""

from __future__ import annotations

import numpy as np

__all__ = ["HostArray", "concatenate", "stack", "broadcast_to"]


def _shape_args(args):
    """``f(2, 3)`` and ``f((2, 3))`` both mean the shape ``(2, 3)``."""
    if len(args) == 1 and (args[0] is None or isinstance(args[0], (tuple, list))):
        return args[0]
    return args


def format_name(fmt) -> str:
    """``binary32`` for a FloatFormat, ``fixed<16,8>`` for a FixedFormat."""
    return getattr(fmt, "name", None) or str(fmt)


class HostArray:
    """Host-side array behaviour of ``Fixed`` and ``Float`` (module docstring)."""

    __slots__ = ()

    # -- shape ------------------------------------------------------------------
    @property
    def shape(self) -> tuple:
        return self._store.shape

    @property
    def ndim(self) -> int:
        return self._store.ndim

    @property
    def size(self) -> int:
        return self._store.size

    def __len__(self) -> int:
        if self._store.ndim == 0:
            raise TypeError(f"len() of a 0-d {type(self).__name__}")
        return len(self._store)

    def __iter__(self):
        if self._store.ndim == 0:
            raise TypeError(f"iteration over a 0-d {type(self).__name__}")
        return (self[i] for i in range(len(self._store)))

    @property
    def T(self):
        return self._like(self._store.T)

    def transpose(self, *axes):
        return self._like(self._store.transpose(_shape_args(axes)))

    def reshape(self, *shape, order: str = "C"):
        return self._like(self._store.reshape(_shape_args(shape), order=order))

    def ravel(self, order: str = "C"):
        return self._like(self._store.ravel(order=order))

    def flatten(self, order: str = "C"):
        return self._like(self._store.flatten(order=order))

    def squeeze(self, axis=None):
        return self._like(self._store.squeeze(axis=axis))

    def broadcast_to(self, shape):
        """A read-only view of ``shape`` (numpy's broadcasting rules)."""
        return self._like(np.broadcast_to(self._store, shape))

    def copy(self):
        return self._like(self._store.copy())

    # -- indexing -----------------------------------------------------------------
    def __getitem__(self, idx):
        return self._like(np.asarray(self._store[_plain_index(idx)]))

    def __setitem__(self, idx, value) -> None:
        if isinstance(value, HostArray):
            check_same_format(self, value, "x[...] = y")
            words = value._store
        else:
            words = self._encode(value)
        self._store[_plain_index(idx)] = words

    # -- numpy conversion ---------------------------------------------------------
    def __array__(self, dtype=None, copy=None):
        if copy is False:
            view = self._native_view()
            if view is None or (dtype is not None and np.dtype(dtype) != view.dtype):
                raise ValueError(
                    f"np.asarray(..., copy=False): a {format_name(self.fmt)} "
                    f"{type(self).__name__} is decoded into a new array"
                    + ("" if dtype is None else f" of {np.dtype(dtype)}")
                    + "; pass copy=None")
            return view
        out = self._decoded()
        return out if dtype is None else out.astype(dtype, copy=False)

    # numpy calls these for np.<ufunc>(x) and np.<function>(x)
    # (the handlers live in fixedfloat.array_protocol, which routes to the operations of
    # fixed.py and floating.py -- modules built on this one -- and installs itself here
    # when the package is imported: no import back from this module)
    def __array_ufunc__(self, ufunc, method, *inputs, **kwargs):
        return _PROTOCOL["ufunc"](self, ufunc, method, inputs, kwargs)

    def __array_function__(self, func, types, args, kwargs):
        return _PROTOCOL["function"](self, func, args, kwargs)


_PROTOCOL: dict = {}


def install_protocol(array_ufunc, array_function) -> None:
    """Set the handlers of ``np.<ufunc>(x)`` and ``np.<function>(x)`` for every
    HostArray (fixedfloat.array_protocol calls this once, on import)."""
    _PROTOCOL.update(ufunc=array_ufunc, function=array_function)


def _plain_index(idx):
    if isinstance(idx, HostArray) or (isinstance(idx, tuple)
                                      and any(isinstance(i, HostArray) for i in idx)):
        raise TypeError("index with ints, slices, bool or int numpy arrays, not with a "
                        "Fixed or Float (a comparison of them gives a bool mask)")
    return idx


def check_same_format(a: HostArray, b, what: str) -> None:
    """TypeError unless ``b`` is a ``HostArray`` of ``a``'s class and format."""
    if not isinstance(b, HostArray):
        raise TypeError(f"{what}: expected a {type(a).__name__}, got {type(b).__name__}; "
                        f"convert it first with {type(a).__name__}.from_float(x, fmt)")
    if type(a) is not type(b):
        raise TypeError(f"{what}: cannot mix {type(a).__name__} ({format_name(a.fmt)}) with "
                        f"{type(b).__name__} ({format_name(b.fmt)}); convert with "
                        f"Float.from_fixed(...) or Float.to_fixed(...)")
    if a.fmt != b.fmt:
        raise TypeError(f"{what}: formats differ ({format_name(a.fmt)} vs "
                        f"{format_name(b.fmt)}); convert the {format_name(b.fmt)} values "
                        f"first with {a._convert_hint(a.fmt)}")


def _joined(arrays, what: str):
    arrays = list(arrays)
    if not arrays:
        raise ValueError(f"{what} needs at least one array")
    first = arrays[0]
    if not isinstance(first, HostArray):
        raise TypeError(f"{what}: expected Fixed or Float arrays, got {type(first).__name__}")
    for x in arrays[1:]:
        check_same_format(first, x, what)
    return first, [x._store for x in arrays]


def concatenate(arrays, axis: int = 0):
    """numpy's concatenate of Fixed (or Float) arrays of one format (host-side, no cycles)."""
    first, stores = _joined(arrays, "concatenate")
    return first._like(np.concatenate(stores, axis=axis))


def stack(arrays, axis: int = 0):
    """numpy's stack of Fixed (or Float) arrays of one format (host-side, no cycles)."""
    first, stores = _joined(arrays, "stack")
    return first._like(np.stack(stores, axis=axis))


def broadcast_to(x: HostArray, shape):
    """``x.broadcast_to(shape)``: a read-only view (host-side, no cycles)."""
    if not isinstance(x, HostArray):
        raise TypeError(f"broadcast_to: expected a Fixed or Float, got {type(x).__name__}")
    return x.broadcast_to(shape)
