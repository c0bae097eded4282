"""Numbers as ``%.10g`` text, a whole table at a time: the bytes Python's ``%`` operator (and
``numpy.savetxt(fmt="%.10g")``) writes, made by numpy array operations instead of one formatting
call per number.

How
---
For a finite, normal, nonzero x: the decimal exponent e = floor(log10 |x|), the ten significant
digits D = round(|x| * 10^(9 - e)) in [10^9, 10^10) (e corrected by one where the estimate was
off, a carry 10^10 -> 10^9 raising e), then the layout ``%g`` gives them: fixed notation for
-4 <= e < 10, else ``d.ddde+XX``, trailing zeros and a bare point removed. The digits come from a
table of the 100,000 five-digit strings, and the text of a row is gathered from a fixed grid of
character slots per number.

Exactness: ``%.10g`` rounds the exact binary value to 10 digits. |x| * 10^(9-e) is one correctly
rounded product or quotient (10^k is exact up to k = 22; beyond, the power's own rounding adds one
more half unit): it is within 3e-16 relative of the exact scaled value, i.e. within 3e-6 of it
(D < 10^10). So wherever its fractional part is further than :data:`TIE_MARGIN` (1e-3, some 300
times that) from one half, the rounding to the nearest integer is the exact one. Zeros are
``0`` (``-0``). The numbers within that margin of a tie (about 1 in 500 of random values),
infinities, NaN and subnormal or huge magnitudes (outside 1e-290 .. 1e290) are formatted by
Python's ``%`` itself.
"""
from __future__ import annotations

import numpy as np

#: Numbers whose scaled value is this close to a rounding tie are formatted by Python (see above).
TIE_MARGIN = 1e-3

#: Magnitudes formatted by array operations (the powers of ten stay normal numbers).
SMALLEST, LARGEST = 1e-290, 1e290

_SLOTS = 32  # sign, "0.000", 10 x (digit, point), "e", sign, 3 exponent digits, separator
_DIGITS = 6  # first digit slot
_EXPONENT = 26  # the "e" slot


def _tables():
    five = np.frombuffer("".join(f"{k:05d}" for k in range(100000)).encode(), dtype=np.uint8).reshape(100000, 5)
    trailing = np.zeros(100000, dtype=np.int64)
    for k in range(1, 6):
        trailing += (np.arange(100000) % 10**k == 0)
    three = np.frombuffer("".join(f"{k:03d}" for k in range(1000)).encode(), dtype=np.uint8).reshape(1000, 3)
    powers = np.array([float(f"1e{k}") for k in range(-330, 331)])  # correctly rounded, from the parser
    return five, trailing, three, powers


_FIVE, _TRAILING_ZEROS, _THREE, _POWERS = _tables()
# the same tables as one 8-byte word a row: a gather of words is several times faster than of 5 bytes
_FIVE_WORDS = np.zeros((100000, 8), dtype=np.uint8)
_FIVE_WORDS[:, :5] = _FIVE
_FIVE_WORDS = _FIVE_WORDS.view(np.uint64)[:, 0]
_THREE_WORDS = np.zeros((1000, 8), dtype=np.uint8)
_THREE_WORDS[:, :3] = _THREE
_THREE_WORDS = _THREE_WORDS.view(np.uint64)[:, 0]
_P0 = 330  # index of 1e0 in _POWERS


def _scaled(magnitude: np.ndarray, exponent: np.ndarray) -> np.ndarray:
    """|x| * 10^(9 - e), by one multiplication or division by an exact power where there is one."""
    k = 9 - exponent
    up = k >= 0
    out = np.empty_like(magnitude)
    out[up] = magnitude[up] * _POWERS[_P0 + k[up]]
    out[~up] = magnitude[~up] / _POWERS[_P0 - k[~up]]
    return out


def format_rows(table: np.ndarray) -> bytes:
    """The CSV text of ``table`` ([rows, columns] floats): each number as ``%.10g``, ``,`` between
    the numbers of a row, ``\\n`` after each row; byte for byte ``"".join(("%.10g," * (c-1) +
    "%.10g\\n") % tuple(row) for row in table)``.
    """
    table = np.asarray(table, dtype=float)
    step = max(1, _BLOCK_NUMBERS // max(1, table.shape[1]))
    return b"".join(_format_block(table[i:i + step]) for i in range(0, len(table), step))


#: Numbers formatted per block of array operations: their 32 character slots (1 MB) stay in the
#: processor's caches, where the whole table's would be fetched from memory a dozen times.
_BLOCK_NUMBERS = 1 << 16


def _format_block(table: np.ndarray) -> bytes:
    rows, columns = table.shape
    x = table.ravel()
    n = x.size
    magnitude = np.abs(x)
    fast = (magnitude >= SMALLEST) & (magnitude <= LARGEST)  # False for 0, inf, nan
    a = np.where(fast, magnitude, 1.0)
    exponent = np.floor(np.log10(a)).astype(np.int64)
    scaled = _scaled(a, exponent)
    digits = np.floor(scaled + 0.5)
    for _ in range(2):  # log10's estimate off by one near a power of ten
        low, high = digits < 1e9, digits > 1e10
        if not (low.any() or high.any()):
            break
        exponent = exponent - low + high
        scaled = _scaled(a, exponent)
        digits = np.floor(scaled + 0.5)
    carry = digits == 1e10  # 9999999999.5 and up: one more digit before the point
    digits[carry] = 1e9
    e = exponent + carry
    fraction = scaled - np.floor(scaled)
    zero = x == 0.0  # "0" or "-0": one digit, drawn as a 1 below and set to 0 after
    digits[zero] = 1e9
    e[zero] = 0
    slow = ~((fast & (np.abs(fraction - 0.5) > TIE_MARGIN) & (digits >= 1e9) & (digits < 1e10)) | zero)
    d = np.clip(digits, 1e9, 1e10 - 1).astype(np.int64)
    high_digits, low_digits = np.divmod(d, 100000)
    trailing = np.where(low_digits == 0, 5 + _TRAILING_ZEROS[high_digits], _TRAILING_ZEROS[low_digits])
    significant = 10 - trailing
    fixed = (e >= -4) & (e < 10)
    small = fixed & (e < 0)
    large = fixed & (e >= 0)
    scientific = ~fixed
    # [number, slot] grids: a slot is a 1-D strided column, written whole by each operation
    chars = np.empty((n, _SLOTS), dtype=np.uint8)
    shown = np.empty((n, _SLOTS), dtype=bool)

    def slot(k):
        return slice(None), k

    chars[slot(0)] = ord("-")
    shown[slot(0)] = np.signbit(x)
    for j, c in enumerate(b"0.000"):
        chars[slot(1 + j)] = c
        shown[slot(1 + j)] = small & (j < 1 - e)
    five_high, five_low = (_FIVE_WORDS[k].view(np.uint8).reshape(-1, 8) for k in (high_digits, low_digits))
    count = np.where(large, np.maximum(significant, e + 1), significant)
    point = np.where(large & (significant > e + 1), e, np.where(scientific & (significant > 1), 0, -1))
    for i in range(10):
        chars[slot(_DIGITS + 2 * i)] = five_high[:, i] if i < 5 else five_low[:, i - 5]
        shown[slot(_DIGITS + 2 * i)] = i < count
        chars[slot(_DIGITS + 2 * i + 1)] = ord(".")
        shown[slot(_DIGITS + 2 * i + 1)] = point == i
    chars[slot(_DIGITS)][zero] = ord("0")
    magnitude_e = np.abs(e)
    three = _THREE_WORDS[np.minimum(magnitude_e, 999)].view(np.uint8).reshape(-1, 8)
    chars[slot(_EXPONENT)] = ord("e")
    chars[slot(_EXPONENT + 1)] = np.where(e < 0, ord("-"), ord("+"))
    for j in range(3):
        chars[slot(_EXPONENT + 2 + j)] = three[:, j]
    shown[slot(_EXPONENT)] = scientific
    shown[slot(_EXPONENT + 1)] = scientific
    shown[slot(_EXPONENT + 2)] = scientific & (magnitude_e >= 100)
    shown[slot(_EXPONENT + 3)] = scientific
    shown[slot(_EXPONENT + 4)] = scientific
    separator = np.full((rows, columns), ord(","), dtype=np.uint8)
    separator[:, -1] = ord("\n")
    chars[slot(_SLOTS - 1)] = separator.ravel()
    shown[slot(_SLOTS - 1)] = True
    for text, where in ((b"nan", np.isnan(x)), (b"inf", x == np.inf), (b"-inf", x == -np.inf)):
        rows_of = np.flatnonzero(where)  # as Python writes them (a nan's sign is not shown), at once:
        if rows_of.size:                 # a running RMS is nan for its first whole time constant
            chars[rows_of, :len(text)] = np.frombuffer(text, dtype=np.uint8)
            shown[rows_of, :-1] = False
            shown[rows_of, :len(text)] = True
    slow &= np.isfinite(x)
    for i in np.flatnonzero(slow):  # zeros, extreme magnitudes, near-ties: Python's own text
        text = np.frombuffer(("%.10g" % x[i]).encode(), dtype=np.uint8)
        chars[i, :text.size] = text
        shown[i, :-1] = False
        shown[i, :text.size] = True
    return chars[shown].tobytes()
