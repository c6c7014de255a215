"""Exact, vectorized decoding of short decimal numbers (the bulk of a data file).

A number token like ``-0.4368758`` or ``134656`` (an optional sign, at most 7
integer digits, an optional point, at most 8 fraction digits) is decoded
without any per-number Python or C library call: the 16 bytes around each
token are gathered as two unsigned 64-bit words, aligned so that the decimal
point falls on byte 7, and the digits are combined with the 8-digits-at-once
multiply-shift trick (SWAR).  The result is the integer m = x * 10^8 < 2^53,
and m / 10^8 in float64 is the correctly rounded value of the decimal text,
hence bit for bit what ``strtod``/``float()`` returns.  Tokens of any other
shape (exponents, long mantissas, malformed text) are reported back so the
caller converts them the general way.
"""
from __future__ import annotations

import numpy as np

__all__ = ["digits8", "fast_decimals", "fixed_rows", "words_view"]

_U = np.uint64
_ZEROS = _U(0x3030303030303030)  # eight ASCII '0'
_ADD46 = _U(0x4646464646464646)
_HIGH = _U(0x8080808080808080)
_ONES = _U(0x0101010101010101)
_DOTS = _U(0x2E2E2E2E2E2E2E2E)  # eight '.'
# _LT[k]: the low k bytes of a word set (k = 0..8)
_LT = np.array([(1 << (8 * k)) - 1 for k in range(9)], dtype=np.uint64)
_M1, _M2, _M3 = _U(2561), _U(6553601), _U(42949672960001)
_K1, _K2 = _U(0x00FF00FF00FF00FF), _U(0x0000FFFF0000FFFF)
_S8, _S16, _S32 = _U(8), _U(16), _U(32)
_E7 = _U(10 ** 7)


def words_view(data: bytes) -> np.ndarray:
    """An unaligned little-endian uint64 view: element i holds bytes i-8 .. i-1 of data.

    Eight zero bytes before and twenty-four after the data make every window valid.
    """
    n = len(data)
    padded = np.empty(n + 32, dtype=np.uint8)  # one copy (concatenating bytes makes two)
    padded[:8] = 0
    padded[8:8 + n] = np.frombuffer(data, dtype=np.uint8)
    padded[8 + n:] = 0
    return np.ndarray(shape=(n + 25,), dtype="<u8", buffer=padded, strides=(1,))


def _parse8(d: np.ndarray) -> np.ndarray:
    """Eight decimal digit values per word (first byte most significant) as an integer."""
    d = ((d * _M1) >> _S8) & _K1
    d = ((d * _M2) >> _S16) & _K2
    return (d * _M3) >> _S32


_CHUNK = 1 << 15  # tokens per pass: the temporaries stay in the processor cache


def fast_decimals(data: bytes, starts: np.ndarray, lens: np.ndarray,
                  words: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Values of the number tokens data[starts[i] : starts[i] + lens[i]].

    Returns (values, ok): ``ok[i]`` tells that token i had the short decimal
    shape and ``values[i]`` is then its exact value (elsewhere meaningless).
    ``words`` may pass a ready ``words_view(data)`` view.
    """
    n = len(starts)
    if n == 0:
        return np.zeros(0), np.zeros(0, dtype=bool)
    if words is None:
        words = words_view(data)
    if n <= _CHUNK:
        return _chunk(words, starts, lens)
    vals = np.empty(n)
    ok = np.empty(n, dtype=bool)
    for i in range(0, n, _CHUNK):
        vals[i:i + _CHUNK], ok[i:i + _CHUNK] = _chunk(words, starts[i:i + _CHUNK],
                                                      lens[i:i + _CHUNK])
    return vals, ok


# masks of the window bytes that hold digits, by where the integer part starts (w0)
# and by the fraction's length plus one (w1); the other bytes are filled with '0'
_V0 = ~_LT & _LT[7]  # byte 7 is the point: never a digit
_F0 = _ZEROS & ~_V0
_V1 = _LT[np.maximum(np.arange(10) - 1, 0)]
_F1 = _ZEROS & ~_V1
_C76 = _U(0x7676767676767676)  # d + 0x76 sets a byte's high bit when d >= 10


def _lowest_flag_byte_frexp(z: np.ndarray) -> np.ndarray:
    """Per word of byte flags (0x80 bits): the lowest flagged byte, 8 when none.

    numpy < 2.0 has no popcount: the lowest set bit, a power of two, converts to
    a float exactly, and its exponent is the bit's position.
    """
    with np.errstate(over="ignore"):
        low = z & (~z + _U(1))
    e = np.frexp(low.astype(np.float64))[1].astype(np.int64) - 1
    return np.where(z == 0, 8, e >> 3)


def _lowest_flag_byte_popcount(z: np.ndarray) -> np.ndarray:
    """As :func:`_lowest_flag_byte_frexp`: the bits below the lowest flag, counted."""
    with np.errstate(over="ignore"):
        return (np.bitwise_count((z - _U(1)) & ~z) >> 3).astype(np.int64)


_lowest_flag_byte = _lowest_flag_byte_popcount if hasattr(np, "bitwise_count") else _lowest_flag_byte_frexp


def _chunk(words: np.ndarray, starts: np.ndarray, lens: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """fast_decimals on one cache-sized batch of tokens."""
    s = starts.astype(np.int64, copy=False)
    L = lens.astype(np.int64, copy=False)
    with np.errstate(over="ignore"):
        g = words[s + 8]  # the token's first 8 bytes
        # the first decimal point among them: the lowest zero byte of x; the bits below
        # its flag count 8 k + 7 (64 when there is none: k = 8)
        x = g ^ _DOTS
        z = (x - _ONES) & ~x & _HIGH
        dc = _lowest_flag_byte(z)
    dot = np.minimum(dc, L)  # no point (or one past the token): a virtual point at its end
    fd = L - dot  # fraction digits plus one (0 without a point)
    ok = (dot <= 7) & (fd <= 9)
    a = s + dot + 1  # the window (at data offset a - 8) puts the point on byte 7
    first = g & _U(0xFF)
    neg = first == _U(45)  # '-'
    lo = 7 - dot + (neg | (first == _U(43)))  # the integer part's first byte ('+' or '-' skipped)
    # (rows that are not ok compute garbage, never used; negative indices stay in range)
    w0 = (words[a] & _V0[lo]) | _F0[lo]
    k = np.minimum(fd, 9)
    w1 = (words[a + 8] & _V1[k]) | _F1[k]
    with np.errstate(over="ignore"):
        d0 = w0 - _ZEROS
        d1 = w1 - _ZEROS
        # every byte must be an ASCII digit: d < 10 in every byte (a byte below '0'
        # borrows and sets its own high bit)
        bad = (d0 | (d0 + _C76) | d1 | (d1 + _C76)) & _HIGH
        ok &= bad == 0
        m = _parse8(d0) * _E7 + _parse8(d1)  # = |x| 10^8 < 10^15 < 2^53
    short = np.flatnonzero(L <= 2)
    if len(short):
        # a sign and / or a point alone passes the digit test: it has no digit at all
        ls = L[short]
        ok[short[ls - (neg[short] | (first[short] == _U(43))) - (dot[short] < ls) < 1]] = False
    vals = m.astype(np.float64)
    vals /= 1e8
    np.negative(vals, out=vals, where=neg)
    return vals, ok


# ---------------------------------------------------------------------------
# writing: eight digits at once
# ---------------------------------------------------------------------------
_D100, _D10 = _U(5243), _U(103)  # x * 5243 >> 19 == x // 100 (x < 10^4); x * 103 >> 10 == x // 10 (x < 100)
_L32, _L16 = _U(0x0000007F0000007F), _U(0x000F000F000F000F)
_E4, _E8 = _U(10000), 10 ** 8
_FIELDS = np.dtype([("s", "u1"), ("i", "<u8"), ("p", "u1"), ("f", "<u8")])  # 18 packed bytes
_I10 = 10 ** np.arange(9, dtype=np.int64)


def _itoa8(x: np.ndarray) -> np.ndarray:
    """x < 10^8 as eight ASCII digits with leading zeros, first digit in the lowest byte."""
    x = x.astype(np.uint64)
    hi = (x * _U(3518437209)) >> _U(45)  # x // 10^4 for x < 2^32, without a division
    v = hi | ((x - hi * _E4) << _S32)  # two 4-digit lanes
    a = ((v * _D100) >> _U(19)) & _L32
    v = a | ((v - a * _U(100)) << _S16)  # four 2-digit lanes
    a = ((v * _D10) >> _U(10)) & _L16
    v = a | ((v - a * _U(10)) << _S8)  # eight digits
    return v | _ZEROS


def digits8(x: np.ndarray) -> np.ndarray:
    """Integers 0 <= x < 10^8 as (n, 8) rows of ASCII digits, leading zeros kept."""
    return _itoa8(np.asarray(x).reshape(-1)).astype("<u8", copy=False).view(np.uint8).reshape(-1, 8)


def fixed_rows(neg: np.ndarray, m: np.ndarray, dec: np.ndarray) -> np.ndarray | None:
    """The text of (-1)^neg * m / 10^dec as (n, 18) uint8 rows, NUL bytes to be dropped.

    Needs m // 10^dec < 10^8 and dec <= 8 everywhere (None otherwise): the integer
    and the fraction part are each rendered as one 64-bit word of digits.
    """
    dec = dec.astype(np.int64, copy=False)
    if len(m) == 0 or dec.min() < 0 or dec.max() > 8:
        return None
    m = m.astype(np.int64, copy=False)
    p = _I10[dec]
    # m // p through float64 (m < 2^53 and p are exact, the quotient correctly rounded:
    # its floor is at most one too high), then corrected in integers
    ip = np.floor(m / p.astype(np.float64)).astype(np.int64)
    ip -= ip * p > m
    if ip.max() >= _E8:
        return None
    fp = (m - ip * p) * _I10[8 - dec]  # the fraction's digits, left-aligned in 8
    nint = np.searchsorted(_I10, ip, side="right")  # digits of the integer part, >= 1
    nint = np.maximum(nint, 1)
    out = np.zeros(len(m), dtype=_FIELDS)
    out["s"] = np.where(neg, np.uint8(45), np.uint8(0))
    out["i"] = _itoa8(ip) & ~_LT[8 - nint]  # leading zero digits become NUL
    out["p"] = np.where(dec > 0, np.uint8(46), np.uint8(0))
    out["f"] = _itoa8(fp) & _LT[dec]
    return out.view(np.uint8).reshape(len(m), 18)
