"""IRIT text data files (.itd, .itd.gz): the public reading and writing calls.

Reading (``itd_tokens``, ``itd_read`` and ``itd_polys``) goes in vectorized passes over the
whole text and a small Python walk over the objects; writing (``itd_write``)
formats every number of a file in one vectorized, exact call.
"""
from __future__ import annotations

from irilike.io.itd_read import load_itd, loads_itd, read_bytes_itd
from irilike.io.itd_write import dumps_bytes_itd, dumps_itd, dumps_many_itd, format_numbers, save_itd

__all__ = ["load_itd", "loads_itd", "read_bytes_itd", "save_itd", "dumps_itd", "dumps_bytes_itd",
           "dumps_many_itd",
           "format_numbers"]
