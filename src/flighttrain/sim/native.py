"""What compiled code needs to work with C: an address as a pointer, calls of C functions
at run-time addresses, and a record of arrays (a NamedTuple such as model.layout.Core)
passed through one `void *`.

A record travels as a flat int64 table of RECORD_WORDS words per field, in field order:
the data address, then the shape (unused dimensions 0). `record_table` writes it from
Python, checking every field against the dtype and dimension its annotation declares
(model.layout.Kind); `read_record` rebuilds the record inside compiled code as views of
the same memory (no copy), typed from the same annotations, so the two cannot disagree.
"""

import functools
from typing import Any, NamedTuple, get_type_hints

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.arrayobj import get_itemsize, make_array, populate_array
from numpy.typing import NDArray

from flighttrain.model.layout import Kind

#: words per field in a record table: address, then up to 2 dimensions
RECORD_WORDS = 3
_I64 = ir.IntType(64)
#: the unused shape words of a field of each dimension
_PAD = {d: (0,) * (RECORD_WORDS - 1 - d) for d in range(RECORD_WORDS)}
_I8P = ir.IntType(8).as_pointer()


@functools.cache
def kinds(cls: type) -> tuple[Kind, ...]:
    """The `Kind` of every field of the NamedTuple class `cls`, in field order."""
    hints = get_type_hints(cls, include_extras=True)
    out = []
    for name in cls._fields:  # type: ignore[attr-defined]
        meta = [m for m in getattr(hints[name], "__metadata__", ()) if isinstance(m, Kind)]
        if not meta:
            raise TypeError(f"{cls.__name__}.{name}: its annotation declares no Kind")
        if meta[0].ndim > RECORD_WORDS - 1:
            raise TypeError(f"{cls.__name__}.{name}: {meta[0].ndim} dimensions, at most 2")
        out.append(meta[0])
    return tuple(out)


@functools.cache
def _dtypes(cls: type) -> tuple[np.dtype[Any], ...]:
    return tuple(np.dtype(k.dtype) for k in kinds(cls))


def _numba_types(cls: type) -> list[types.Array]:
    return [types.Array(numba.from_dtype(np.dtype(k.dtype)), k.ndim, "C") for k in kinds(cls)]


def record_table(record: NamedTuple) -> NDArray[np.int64]:
    """The table that `read_record` reads `record` from. The record's arrays must outlive
    every use of the table (it holds their addresses, not them)."""
    cls = type(record)
    words: list[int] = []
    for k, (a, kind, dtype) in enumerate(zip(record, kinds(cls), _dtypes(cls), strict=True)):
        ok = isinstance(a, np.ndarray) and a.dtype == dtype and a.ndim == kind.ndim
        if not ok or not a.flags.c_contiguous:
            name = cls._fields[k]
            got = f"{a.dtype} {a.ndim}-d" if isinstance(a, np.ndarray) else type(a).__name__
            raise TypeError(
                f"{cls.__name__}.{name}: {got}, expected a C-contiguous {kind.dtype} "
                f"{kind.ndim}-d array"
            )
        words.append(a.__array_interface__["data"][0])
        words.extend(a.shape)
        words.extend(_PAD[a.ndim])
    return np.array(words, dtype=np.int64)


def _read_record_typing(typingctx: Any, address: Any, cls: Any) -> Any:
    """read_record(address, Cls): the record of class Cls whose table is at `address`."""
    record_class = cls.instance_class
    arrays = _numba_types(record_class)
    result = types.BaseTuple.from_types(arrays, record_class)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        words = builder.inttoptr(args[0], _I64.as_pointer())

        def word(k: int) -> Any:
            return builder.load(builder.gep(words, [ir.Constant(_I64, k)]))

        values = []
        for k, aty in enumerate(arrays):
            base = RECORD_WORDS * k
            shape = [word(base + 1 + d) for d in range(aty.ndim)]
            itemsize = cgutils.intp_t(get_itemsize(context, aty))
            strides: list[Any] = []
            step = itemsize
            for s in reversed(shape):  # C order
                strides.insert(0, step)
                step = builder.mul(step, s)
            data = builder.inttoptr(word(base), context.get_data_type(aty.dtype).as_pointer())
            ary = make_array(aty)(context, builder)
            populate_array(
                ary, data=data, shape=shape, strides=strides, itemsize=itemsize, meminfo=None
            )
            values.append(ary._getvalue())
        return context.make_tuple(builder, result, values)

    return result(types.int64, cls), codegen


read_record: Any = intrinsic(_read_record_typing)


def _pointer_typing(typingctx: Any, address: Any) -> Any:
    """The int64 `address` as a void pointer."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.inttoptr(args[0], context.get_value_type(types.voidptr))

    return types.voidptr(types.int64), codegen


pointer: Any = intrinsic(_pointer_typing)


def _address_of_typing(typingctx: Any, ptr: Any) -> Any:
    """A void pointer as an int64 address."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.ptrtoint(args[0], _I64)

    return types.int64(types.voidptr), codegen


address_of: Any = intrinsic(_address_of_typing)


def _call_p_p_typing(typingctx: Any, fn: Any, arg: Any) -> Any:
    """void *f(void *) called at the address `fn` (N_VGetArrayPointer,
    SUNBandMatrix_Data); the argument is a void pointer, the result an int64 address."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        f, a = args
        fnty = ir.FunctionType(_I8P, [_I8P])
        result = builder.call(builder.inttoptr(f, fnty.as_pointer()), [builder.bitcast(a, _I8P)])
        return builder.ptrtoint(result, _I64)

    return types.int64(types.int64, types.voidptr), codegen


call_p_p: Any = intrinsic(_call_p_p_typing)


def _call_step_typing(
    typingctx: Any, fn: Any, mem: Any, tout: Any, y: Any, tret: Any, itask: Any
) -> Any:
    """int f(void *mem, double tout, N_Vector yout, double *tret, int itask) called at the
    address `fn` (CVode; ARKodeEvolve has the same form); pointers as int64 addresses."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        f, m, t, v, r, task = args
        i32 = ir.IntType(32)
        fnty = ir.FunctionType(
            i32, [_I8P, ir.DoubleType(), _I8P, ir.DoubleType().as_pointer(), i32]
        )
        call = builder.inttoptr(f, fnty.as_pointer())
        return builder.call(
            call,
            [builder.inttoptr(m, _I8P), t, builder.inttoptr(v, _I8P),
             builder.inttoptr(r, ir.DoubleType().as_pointer()), builder.trunc(task, i32)],
        )  # fmt: skip

    i8 = types.int64
    return types.int32(i8, i8, types.float64, i8, i8, i8), codegen


call_step: Any = intrinsic(_call_step_typing)


def _call_p_l_typing(typingctx: Any, fn: Any, mem: Any, value: Any) -> Any:
    """int f(void *mem, long value) called at the address `fn` (CVodeSetMaxNumSteps); with
    an address as `value`, the getters of the form int f(void *, long *) or (void *,
    double *): a pointer and a 64-bit integer pass alike on the x86-64 and AArch64 C
    conventions."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        f, m, v = args
        fnty = ir.FunctionType(ir.IntType(32), [_I8P, _I64])
        return builder.call(builder.inttoptr(f, fnty.as_pointer()), [builder.inttoptr(m, _I8P), v])

    return types.int32(types.int64, types.int64, types.int64), codegen


call_p_l: Any = intrinsic(_call_p_l_typing)


def _call_d_ppp_typing(typingctx: Any, fn: Any, t: Any, a: Any, b: Any, c: Any) -> Any:
    """int f(double t, void *a, void *b, void *c) called at the address `fn` (a system's
    right-hand side or root function, sim/callback_api.py); pointers as int64 addresses."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        f, tt, *ptrs = args
        fnty = ir.FunctionType(ir.IntType(32), [ir.DoubleType(), _I8P, _I8P, _I8P])
        call = builder.inttoptr(f, fnty.as_pointer())
        return builder.call(call, [tt, *(builder.inttoptr(p, _I8P) for p in ptrs)])

    i8 = types.int64
    return types.int32(i8, types.float64, i8, i8, i8), codegen


call_d_ppp: Any = intrinsic(_call_d_ppp_typing)


def _call_d_p7_typing(
    typingctx: Any, fn: Any, t: Any, a: Any, b: Any, c: Any, d: Any, e: Any, f: Any, g: Any
) -> Any:
    """int f(double t, void *a, ..., void *g) (seven pointers) called at the address `fn`
    (a system's band Jacobian, sim/callback_api.py); pointers as int64 addresses."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        fp, tt, *ptrs = args
        fnty = ir.FunctionType(ir.IntType(32), [ir.DoubleType(), *([_I8P] * 7)])
        call = builder.inttoptr(fp, fnty.as_pointer())
        return builder.call(call, [tt, *(builder.inttoptr(p, _I8P) for p in ptrs)])

    i8 = types.int64
    return types.int32(i8, types.float64, i8, i8, i8, i8, i8, i8, i8), codegen


call_d_p7: Any = intrinsic(_call_d_p7_typing)
