"""IRIT data files, reading: the walk over objects.

Objects, attributes, curves, surfaces, trimmed surfaces and trivariates are read
in Python (control points as one array slice); polygonal bodies are only noted
during the walk and decoded afterwards, all at once (itd_polys).
"""
from __future__ import annotations

import zlib
from typing import Any

import numpy as np

from irilike.geom.polyops import from_irit_orientation
from irilike.io.itd_polys import _PolyDecoder, _PolyStub, _replace_stubs
from irilike.io.itd_tokens import (
    _BODY_KW,
    _REC_KINDS,
    _SIMPLE_KW,
    _UNSUPPORTED_KW,
    CLOSE,
    NUM,
    OPEN,
    STR,
    WORD,
    _key,
    _Tokens,
    _word_keys,
)
from irilike.lang import progress
from irilike.lang.errors import IritError
from irilike.model.geom import Curve, Instance, PolyObj, Surface, TrimSurface, Trivar
from irilike.model.values import PTYPES, CtlPt, IObj, IritList, Matrix, Plane, Point, Vector, ptype_dim, ptype_width


# ---------------------------------------------------------------------------
# parser
# ---------------------------------------------------------------------------
class _Skip:
    """Marker for an object that was skipped (unsupported) with a warning."""


_SKIP = _Skip()
# the plain-object path (simple_objects): files with at least this many top-level objects,
# heads of up to _HEAD_STEPS - 2 attributes
_SIMPLE_MIN = 64
_HEAD_STEPS = 12
_K_OBJECT = _key("OBJECT")
_REC_NAMES = tuple(_REC_KINDS)
# freeform body keywords and the parser method of each
_FREEFORM = {"CURVE": "parse_curve", "SURFACE": "parse_surface", "TRIMSRF": "parse_trimsrf",
             "TRIVAR": "parse_trivar"}


class _Parser(_PolyDecoder):
    def __init__(self, tk: _Tokens, warnings: list[str]) -> None:
        self.tk = tk
        self.warnings = warnings
        self.cur = 0  # token being parsed, for messages about Python-level failures
        self.polys: list[_PolyStub] = []
        self.obj_attrs = False  # whether some attribute holds an object (stubs may hide there)
        self.task: Any = progress.QUIET  # the progress of the load (tokens walked)

    def err(self, t: int, what: str) -> IritError:
        t = min(max(t, 0), len(self.tk.starts) - 1)
        return self.tk.err(int(self.tk.starts[t]) if len(self.tk.starts) else 0, what)

    def warn(self, t: int, what: str) -> None:
        tk = self.tk
        self.warnings.append(f"{tk.source}:{tk.line_of(int(tk.starts[t]))}: {what}")

    # top level ------------------------------------------------------------
    def parse_file(self) -> list[Any]:
        tk = self.tk
        out: list[Any] = []
        t, T = 0, len(tk.kinds)
        simple = self.simple_objects()
        while t < T:
            v = simple.get(t)
            if v is not None:
                out.append(v)
                t = int(tk.match[t]) + 1
                continue
            if tk.kinds[t] != OPEN or tk.word(t + 1) != "OBJECT":
                raise self.err(t, f"expected '[OBJECT', found {self.describe(t)}")
            v = self.parse_object(t)
            nxt = int(tk.match[t]) + 1
            self.task.advance(nxt - t)
            t = nxt
            if v is _SKIP:
                continue
            if isinstance(v, IritList) and (v.name or "").upper() == "MATRICES":
                out.extend(v.items)  # the view matrices, each with its name
            else:
                out.append(v)
        done: dict[int, PolyObj] = {}
        self.task.stage("load: polygons")
        while self.polys:  # attributes of records may hold polygonal objects: rounds
            batch, self.polys = self.polys, []
            done.update(self.build_polys(batch))
        # IRIT's polygons point their vertex order and planes inside; ours outside
        done = {k: from_irit_orientation(v) for k, v in done.items()}
        if done:
            out = [_replace_stubs(v, done, self.obj_attrs) for v in out]
        return out

    def simple_objects(self) -> dict[int, "_PolyStub"]:
        """The top-level objects of the plain shape '[OBJECT [name value]... NAME [KW ...]...]'
        (KW a polygonal record), read together: their heads a few array steps over all of
        them, their bodies as stubs for the batch.  {first token: stub}; the other objects
        (lists, freeforms, other heads) are left to parse_object.  A file of many small
        objects (IRIT's illustrt writes one per polyline) costs little more than one."""
        tk = self.tk
        k = tk.kinds
        T = len(k)
        tops = np.flatnonzero((k == OPEN) & (tk.depth == 1))
        if len(tops) < _SIMPLE_MIN or T == 0:
            return {}
        last = T - 1
        ok = (k[np.minimum(tops + 1, last)] == WORD) & (_word_keys(tk, np.minimum(tops + 1, last)) == _K_OBJECT) \
            & (tk.ends[tops + 1] - tk.starts[tops + 1] == 6)
        tops = tops[ok]
        ends = tk.match[tops].astype(np.int64)
        p = tops + 2
        state = np.zeros(len(tops), dtype=np.int8)        # 0 head, 1 body found, -1 not plain
        name_tok = np.full(len(tops), -1, dtype=np.int64)
        kw_of = np.full(len(tops), -1, dtype=np.int8)
        a_obj, a_tok = [], []
        rec_keys = [(_key(w), len(w)) for w in _REC_NAMES]
        for _ in range(_HEAD_STEPS):
            live = np.flatnonzero(state == 0)
            if not len(live):
                break
            pp = p[live]
            inside = pp < ends[live]
            q = np.minimum(pp, last)
            q1 = np.minimum(pp + 1, last)
            kk = k[q]
            opened = inside & (kk == OPEN) & (k[q1] == WORD)
            key1 = np.where(opened, _word_keys(tk, q1), np.uint64(0))
            len1 = tk.ends[q1] - tk.starts[q1]
            rec = np.full(len(live), -1, dtype=np.int8)
            for r, (key, n) in enumerate(rec_keys):
                rec[opened & (key1 == key) & (len1 == n)] = r
            body = (rec >= 0) & (name_tok[live] >= 0)
            # attributes come before the name (after it, a bracket is the body or not plain)
            value_kind = k[np.minimum(pp + 2, last)]
            attr = opened & (rec < 0) & (name_tok[live] < 0) & (tk.match[q] == pp + 3) \
                & ((value_kind == NUM) | (value_kind == STR) | (value_kind == WORD))
            named = inside & ((kk == WORD) | (kk == STR)) & (name_tok[live] < 0)
            state[live[body]] = 1
            kw_of[live[body]] = rec[body]
            a_obj.append(live[attr])
            a_tok.append(pp[attr])
            name_tok[live[named]] = pp[named]
            state[live[~(body | attr | named)]] = -1
            p[live[attr]] += 4
            p[live[named]] += 1
        good = np.flatnonzero(state == 1)
        if not len(good):
            return {}
        ao = np.concatenate(a_obj) if a_obj else np.zeros(0, np.int64)
        at = np.concatenate(a_tok) if a_tok else np.zeros(0, np.int64)
        keep = state[ao] == 1
        ao, at = ao[keep], at[keep]
        order = np.lexsort((at, ao))                       # each object's attributes in order
        ao, at = ao[order], at[order]
        # attribute names: one text per distinct spelling; values by kind
        nk = _word_keys(tk, at + 1)
        texts: dict[tuple[int, int], str] = {}
        names = []
        for key, n, t1 in zip(nk.tolist(), (tk.ends[at + 1] - tk.starts[at + 1]).tolist(), (at + 1).tolist()):
            s = texts.get((key, n))
            if s is None or n > 8:
                s = texts[(key, n)] = tk.text(t1)
            names.append(s)
        vk = k[at + 2]
        nums = tk.nums[tk.numidx[at + 2]].tolist()
        values: list[Any] = [x if kind == NUM else (tk.text(t2)[1:-1] if kind == STR else tk.text(t2))
                             for x, kind, t2 in zip(nums, vk.tolist(), (at + 2).tolist())]
        first_attr = np.searchsorted(ao, good)
        last_attr = np.searchsorted(ao, good, side="right")
        out: dict[int, _PolyStub] = {}
        kws = _REC_NAMES
        for i, a0, a1 in zip(good.tolist(), first_attr.tolist(), last_attr.tolist()):
            stub = _PolyStub(int(p[i]), int(ends[i]), kws[kw_of[i]])
            nt = int(name_tok[i])
            nm = tk.text(nt)
            if k[nt] == STR:
                nm = nm.strip('"')
            stub.name = None if nm.upper() == "NONE" else nm
            if a1 > a0:
                d = stub.attrs
                for j in range(a0, a1):
                    an = names[j]
                    low = an.lower()
                    old = d.get(low)
                    d[low] = (old[0] if old else an, values[j])
            self.polys.append(stub)
            out[int(tops[i])] = stub
        return out

    def describe(self, t: int) -> str:
        tk = self.tk
        k = tk.kinds[t]
        if k == OPEN:
            w = tk.word(t + 1)
            return f"'[{w}'" if w else "'['"
        if k == CLOSE:
            return "']'"
        return f"'{tk.text(t)[:40]}'"

    def children(self, a: int, end: int) -> list[int]:
        """The brackets directly inside, from token a up to token end."""
        tk = self.tk
        out = []
        t = a
        while t < end:
            if tk.kinds[t] != OPEN:
                raise self.err(t, f"unexpected {self.describe(t)}")
            out.append(t)
            t = int(tk.match[t]) + 1
        return out

    # objects ----------------------------------------------------------------
    def parse_object(self, o: int) -> Any:
        tk = self.tk
        self.cur = o
        end = int(tk.match[o])
        t = o + 2
        attrs: list[tuple[str, Any]] = []
        name: str | None = None
        while t < end:
            k = tk.kinds[t]
            if k == OPEN:
                kw = tk.word(t + 1)
                # a body keyword starts the body, unless a name still follows (then this
                # bracket is an attribute that happens to share the keyword's spelling)
                if kw in _BODY_KW and (name is not None or not self._name_follows(t, end)):
                    break
                a = self.parse_attr(t)
                if a is not None:
                    attrs.append(a)
                t = int(tk.match[t]) + 1
            elif name is None:
                name = tk.text(t).strip('"') if k == STR else tk.text(t)
                t += 1
            else:
                raise self.err(t, f"unexpected {self.describe(t)} after the object name")
        value = self.parse_body(t, end, o)
        if value is _SKIP:
            return _SKIP
        if isinstance(value, IObj):
            value.name = None if name is None or name.upper() == "NONE" else name
            for an, av in attrs:
                value.set_attr(an, av)
        return value

    def _name_follows(self, t: int, end: int) -> bool:
        """Whether a bare name comes after the brackets starting at t (so they are attributes).

        An object has a few attributes: after 64 brackets with no name they are its body.
        """
        tk = self.tk
        for _ in range(64):
            if t >= end:
                return False
            if tk.kinds[t] != OPEN:
                return True
            t = int(tk.match[t]) + 1
        return False

    def parse_attr(self, a: int) -> tuple[str, Any] | None:
        tk = self.tk
        end = int(tk.match[a])
        if tk.kinds[a + 1] not in (WORD, NUM) or a + 1 >= end:
            raise self.err(a, "an attribute must start with its name")
        name = tk.text(a + 1)
        t = a + 2
        if t == end:
            return name, ""
        if tk.kinds[t] == OPEN:
            if tk.word(t + 1) != "OBJECT" or int(tk.match[t]) + 1 != end:
                raise self.err(a, f"unknown object type '{name}' (or a bad attribute value)")
            v = self.parse_object(t)
            self.obj_attrs = True
            return None if v is _SKIP else (name, v)
        ks = tk.kinds[t:end]
        if np.any((ks == OPEN) | (ks == CLOSE)):
            raise self.err(a, f"unknown object type '{name}' (or a bad attribute value)")
        if end - t == 1:
            k = ks[0]
            if k == NUM:
                return name, tk.num(t)
            if k == STR:
                return name, tk.text(t)[1:-1]
            return name, tk.text(t)
        texts = [tk.text(i) for i in range(t, end)]
        sep = "," if np.all(ks == NUM) else " "  # [RGB 255 0 0] -> "255,0,0" as IRIT spells it
        return name, sep.join(x[1:-1] if x.startswith('"') else x for x in texts)

    def parse_body(self, t: int, end: int, o: int) -> Any:
        tk = self.tk
        kids = self.children(t, end) if t < end and tk.word(t + 1) not in _REC_KINDS else None
        if t >= end:
            return IritList()
        kw = tk.word(t + 1)
        if kw in _REC_KINDS:
            return self.parse_poly(t, end, kw)
        assert kids is not None
        if kw == "OBJECT":
            items = []
            for c in kids:
                if tk.word(c + 1) != "OBJECT":
                    raise self.err(c, f"a list object holds objects, found {self.describe(c)}")
                v = self.parse_object(c)
                if v is not _SKIP:
                    items.append(v)
            return IritList(items)
        if kw in _UNSUPPORTED_KW:
            self.warn(t, f"{kw.lower()} objects are not supported yet; object skipped")
            return _SKIP
        if kw in _FREEFORM:
            parts: list[Curve | Surface | TrimSurface | Trivar] = []
            for c in kids:
                w = tk.word(c + 1)
                if w in _FREEFORM:
                    parts.append(getattr(self, _FREEFORM[w])(c))
                elif w in _UNSUPPORTED_KW:
                    self.warn(c, f"{w.lower()} objects are not supported yet; object skipped")
                    return _SKIP
                else:
                    raise self.err(c, f"unexpected {self.describe(c)} among freeform shapes")
            if any(p is _SKIP for p in parts):
                return _SKIP
            return parts[0] if len(parts) == 1 else IritList(parts)
        if kw in _SIMPLE_KW:
            if len(kids) != 1:
                raise self.err(kids[1], f"unexpected {self.describe(kids[1])} after a "
                                        f"{kw.lower()}")
            return self.parse_simple(t, kw)
        if kw is None:
            raise self.err(t, "expected an object body keyword after '['")
        raise self.err(t, f"unknown object type '{kw}'")

    # small values -----------------------------------------------------------
    def numbers(self, a: int, end: int, count: int | None, what: str) -> np.ndarray:
        """The numbers between tokens a and end (all must be numbers)."""
        tk = self.tk
        ks = tk.kinds[a:end]
        if np.any(ks != NUM):
            bad = a + int(np.flatnonzero(ks != NUM)[0])
            raise self.err(bad, f"{what}: expected a number, found {self.describe(bad)}")
        if count is not None and end - a != count:
            raise self.err(a if end > a else a - 1,
                           f"{what}: expected {count} numbers, found {end - a}")
        i = int(tk.numidx[a]) if end > a else 0
        return tk.nums[i:i + (end - a)].copy()

    def parse_simple(self, b: int, kw: str) -> Any:
        tk = self.tk
        end = int(tk.match[b])
        t = b + 2
        if kw == "NUMBER":
            return float(self.numbers(t, end, 1, "number")[0])
        if kw == "STRING":
            if end - t != 1 or tk.kinds[t] not in (STR, WORD):
                raise self.err(t, "string: expected one quoted string")
            s = tk.text(t)
            return s[1:-1] if tk.kinds[t] == STR else s
        if kw in ("POINT", "VECTOR"):
            v = self.numbers(t, end, 3, kw.lower())
            return Point(v) if kw == "POINT" else Vector(v)
        if kw == "PLANE":
            return Plane(self.numbers(t, end, 4, "plane"))
        if kw == "MATRIX":
            return Matrix(self.numbers(t, end, 16, "matrix").reshape(4, 4))
        if kw == "INSTANCE":
            if t >= end or tk.kinds[t] != WORD:
                raise self.err(t, "instance: expected the name of the object it refers to")
            return Instance(tk.text(t), self.numbers(t + 1, end, 16, "instance").reshape(4, 4))
        if kw == "CTLPT":
            pt = self.ptype(t)
            return CtlPt(pt, self.numbers(t + 1, end, ptype_width(pt), "ctlpt"))
        raise self.err(b, f"unknown object type '{kw}'")  # pragma: no cover

    def ptype(self, t: int) -> str:
        w = self.tk.word(t)
        if w not in PTYPES:
            raise self.err(t, f"expected a point type (E1..E9, P1..P9), found {self.describe(t)}")
        return w

    def count(self, t: int, what: str, lo: int = 1) -> int:
        tk = self.tk
        if tk.kinds[t] != NUM:
            raise self.err(t, f"{what}: expected a number, found {self.describe(t)}")
        v = tk.num(t)
        if v != int(v) or v < lo or v > 1e9:
            raise self.err(t, f"{what}: expected a whole number of at least {lo}, found {tk.text(t)}")
        return int(v)

    # freeform ---------------------------------------------------------------
    def knots(self, t: int, end: int, expect_open: int, expect_per: int,
              what: str) -> tuple[np.ndarray, bool, int]:
        tk = self.tk
        if t >= end or tk.kinds[t] != OPEN or tk.word(t + 1) not in ("KV", "KVP"):
            raise self.err(t, f"{what}: expected a knot vector '[KV ...]'")
        periodic = tk.word(t + 1) == "KVP"
        e = int(tk.match[t])
        want = expect_per if periodic else expect_open
        kv = self.numbers(t + 2, e, want, f"{what} knot vector")
        if np.any(np.diff(kv) < 0):
            raise self.err(t, f"{what}: knot vector is not non-decreasing")
        return kv, periodic, e + 1

    def ctl_rows(self, t: int, end: int, n: int, width: int, what: str) -> np.ndarray:
        """n control points '[c1 .. cw]' from token t; the bracket must end right after."""
        tk = self.tk
        step = width + 2
        if end - t == n * step:
            ks = tk.kinds[t:end].reshape(n, step)
            if np.all(ks[:, 0] == OPEN) and np.all(ks[:, -1] == CLOSE) and np.all(ks[:, 1:-1] == NUM):
                i = int(tk.numidx[t + 1])
                rows = tk.nums[i:i + n * width]
                return rows.reshape(n, width).copy()
        # find the first bad point for the message
        p = t
        for j in range(n):
            if p >= end or tk.kinds[p] != OPEN:
                raise self.err(min(p, end), f"{what}: expected {n} control points, found {j}")
            e = int(tk.match[p])
            self.numbers(p + 1, e, width, f"{what} control point {j + 1}")
            p = e + 1
        raise self.err(p, f"{what}: more than {n} control points")

    def parse_curve(self, c: int) -> Curve:
        tk = self.tk
        self.cur = c
        end = int(tk.match[c])
        kind = tk.word(c + 2)
        if kind == "BEZIER":
            n = self.count(c + 3, "curve length", 1)
            pt = self.ptype(c + 4)
            rows = self.ctl_rows(c + 5, end, n, ptype_width(pt), "curve")
            return Curve(n, pt, rows)
        if kind == "BSPLINE":
            n = self.count(c + 3, "curve length", 1)
            k = self.count(c + 4, "curve order", 1)
            if k > n:
                raise self.err(c + 4, f"curve order {k} is larger than its length {n}")
            pt = self.ptype(c + 5)
            kv, per, t = self.knots(c + 6, end, n + k, n + 2 * k - 1, "curve")
            rows = self.ctl_rows(t, end, n, ptype_width(pt), "curve")
            return Curve(k, pt, rows, kv, per)
        if kind == "POWER":
            self.warn(c, "power basis curves are not supported yet; object skipped")
            return _SKIP  # type: ignore[return-value]
        raise self.err(c + 2, f"curve: expected BEZIER or BSPLINE, found {self.describe(c + 2)}")

    def parse_surface(self, s: int) -> Surface:
        tk = self.tk
        self.cur = s
        end = int(tk.match[s])
        kind = tk.word(s + 2)
        if kind == "BEZIER":
            nu = self.count(s + 3, "surface u length")
            nv = self.count(s + 4, "surface v length")
            pt = self.ptype(s + 5)
            w = ptype_width(pt)
            rows = self.ctl_rows(s + 6, end, nu * nv, w, "surface")
            return Surface((nu, nv), pt, rows.reshape(nv, nu, w))
        if kind == "BSPLINE":
            nu = self.count(s + 3, "surface u length")
            nv = self.count(s + 4, "surface v length")
            ku = self.count(s + 5, "surface u order")
            kv_ = self.count(s + 6, "surface v order")
            if ku > nu or kv_ > nv:
                raise self.err(s + 5, "surface order is larger than its length")
            pt = self.ptype(s + 7)
            w = ptype_width(pt)
            knu, pu, t = self.knots(s + 8, end, nu + ku, nu + 2 * ku - 1, "surface u")
            knv, pv, t = self.knots(t, end, nv + kv_, nv + 2 * kv_ - 1, "surface v")
            rows = self.ctl_rows(t, end, nu * nv, w, "surface")
            return Surface((ku, kv_), pt, rows.reshape(nv, nu, w), knu, knv, pu, pv)
        if kind == "POWER":
            self.warn(s, "power basis surfaces are not supported yet; object skipped")
            return _SKIP  # type: ignore[return-value]
        raise self.err(s + 2, f"surface: expected BEZIER or BSPLINE, found {self.describe(s + 2)}")

    def parse_trimsrf(self, s: int) -> TrimSurface:
        """[TRIMSRF [SURFACE ...] [TRIMCRV [TRIMCRVSEG [CURVE ...]] ...] ...]"""
        tk = self.tk
        end = int(tk.match[s])
        kids = self.children(s + 2, end)
        if not kids or tk.word(kids[0] + 1) != "SURFACE":
            raise self.err(kids[0] if kids else s, "trimmed surface: expected its '[SURFACE'")
        srf = self.parse_surface(kids[0])
        loops: list[list[Curve]] = []
        for c in kids[1:]:
            if tk.word(c + 1) != "TRIMCRV":
                raise self.err(c, f"trimmed surface: expected '[TRIMCRV', found {self.describe(c)}")
            loop = []
            for g in self.children(c + 2, int(tk.match[c])):
                segs = self.children(g + 2, int(tk.match[g])) if tk.word(g + 1) == "TRIMCRVSEG" else []
                if len(segs) != 1 or tk.word(segs[0] + 1) != "CURVE":
                    raise self.err(g, "trimming curve: expected '[TRIMCRVSEG [CURVE ...]]', "
                                      f"found {self.describe(g)}")
                crv = self.parse_curve(segs[0])
                if crv is _SKIP:
                    return _SKIP  # type: ignore[return-value]
                if ptype_dim(crv.ptype) < 2:
                    raise self.err(segs[0], "trimming curve: needs (u, v) coordinates, "
                                            f"found point type {crv.ptype}")
                loop.append(crv)
            if not loop:
                raise self.err(c, "trimming curve: no segments")
            loops.append(loop)
        if srf is _SKIP:
            return _SKIP  # type: ignore[return-value]
        return TrimSurface(srf, loops)

    def parse_trivar(self, s: int) -> Trivar:
        """[TRIVAR BEZIER nu nv nw pt ...] or [TRIVAR BSPLINE nu nv nw ku kv kw pt [KV]x3 ...]"""
        tk = self.tk
        self.cur = s
        end = int(tk.match[s])
        kind = tk.word(s + 2)
        if kind not in ("BEZIER", "BSPLINE"):
            raise self.err(s + 2, f"trivariate: expected BEZIER or BSPLINE, found {self.describe(s + 2)}")
        n = [self.count(s + 3 + i, f"trivariate {a} length") for i, a in enumerate("uvw")]
        if kind == "BEZIER":
            pt = self.ptype(s + 6)
            w = ptype_width(pt)
            rows = self.ctl_rows(s + 7, end, n[0] * n[1] * n[2], w, "trivariate")
            return Trivar(tuple(n), pt, rows.reshape(n[2], n[1], n[0], w))  # type: ignore[arg-type]
        k = [self.count(s + 6 + i, f"trivariate {a} order") for i, a in enumerate("uvw")]
        if any(a > b for a, b in zip(k, n)):
            raise self.err(s + 6, "trivariate order is larger than its length")
        pt = self.ptype(s + 9)
        w = ptype_width(pt)
        t = s + 10
        kvs, pers = [], []
        for a, ni, ki in zip("uvw", n, k):
            kv, per, t = self.knots(t, end, ni + ki, ni + 2 * ki - 1, f"trivariate {a}")
            kvs.append(kv)
            pers.append(per)
        rows = self.ctl_rows(t, end, n[0] * n[1] * n[2], w, "trivariate")
        return Trivar(tuple(k), pt, rows.reshape(n[2], n[1], n[0], w),  # type: ignore[arg-type]
                      tuple(kvs), tuple(pers))  # type: ignore[arg-type]


# ---------------------------------------------------------------------------
# public reading API
# ---------------------------------------------------------------------------
def read_bytes_itd(data: bytes, source_name: str = "<string>",
                   warnings: list[str] | None = None) -> list[Any]:
    """Parse the bytes of a data file into its top-level objects."""
    warns: list[str] = [] if warnings is None else warnings
    with progress.task("load: scanning") as task:
        tk = _Tokens(data, source_name)
        p = _Parser(tk, warns)
        p.task = task
        task.stage("load: objects", int(len(tk.kinds)))
        return _parse_file(p)


def _parse_file(p: "_Parser") -> list[Any]:
    """The parser's run over the file, with its errors as the file's."""
    try:
        return p.parse_file()
    except IritError:
        raise
    except RecursionError:
        raise p.err(p.cur, "objects nested too deeply") from None
    except (IndexError, ValueError, TypeError, KeyError, OverflowError) as e:
        # a shape the checks above did not foresee: still the user's file at fault
        raise p.err(p.cur, f"malformed data ({e})") from None


def loads_itd(text: str, source_name: str = "<string>",
              warnings: list[str] | None = None) -> list[Any]:
    """Parse data-file text into its top-level objects (names set on each object).

    Unsupported objects are skipped; a message naming the line is appended to
    ``warnings`` when given.  A MATRICES list is flattened into its matrices
    (VIEW_MAT, PRSP_MAT).  Bad input raises IritError("source:line: ...").
    """
    return read_bytes_itd(text.encode("utf-8"), source_name, warnings)


def load_itd(path: str, warnings: list[str] | None = None) -> list[Any]:
    """Read a .itd or .itd.gz file (gzip is recognised by its magic bytes), or
    irilike's binary .ibd (``irilike.io.ibd``)."""
    try:
        with progress.task("load: reading"), open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise IritError(f"cannot read '{path}': {e.strerror or e}") from None
    if data[:2] == b"\x1f\x8b":
        import gzip  # (here: most files are not compressed)
        try:
            data = gzip.decompress(data)
        except (OSError, EOFError, zlib.error) as e:
            raise IritError(f"{path}: bad gzip data ({e})") from None
    from irilike.io import ibd
    if data.startswith(ibd.MAGIC) or ibd.is_binary_name(path):
        data = ibd.unpack(data, path)
    return read_bytes_itd(data, path, warnings)
