"""IRIT data files, reading polygonal bodies (POLYGON, POLYLINE, POINTLIST, POLYSTRIP).

The walk over objects (itd_read) only notes each polygonal body as a stub; they
are decoded here once the walk is done.  A big body whose records are mostly plain
``[KW n [x y z] ...]`` is checked by token positions and sliced out directly, its
few other records decoded apart; every other polygonal body of the file is decoded
in one batch with array operations grouped by bracket depth (no Python loop per
vertex; simple ``[name number]`` record attributes without parsing).
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from irilike.io.itd_tokens import (
    _HEAD_ATTRS_MAX,
    _K_INTERNAL,
    _K_NORMAL,
    _K_PLANE,
    _LEN_MASK,
    _PLAIN_MIN,
    _REC_KINDS,
    _U40,
    _VERTEX_KINDS,
    CLOSE,
    NUM,
    OPEN,
    STR,
    WORD,
    _key,
    _Tokens,
    _word_keys,
)
from irilike.lang.errors import IritError
from irilike.model.geom import POLYGONS, PolyObj
from irilike.model.recattrs import RecordAttrs
from irilike.model.values import IObj, IritList


class _PolyDecoder:
    """The polygonal half of the parser (mixed into itd_read's _Parser, which gives
    the token arrays, messages and attribute parsing)."""

    tk: _Tokens
    cur: int
    polys: list["_PolyStub"]

    def err(self, t: int, what: str) -> IritError:
        raise NotImplementedError

    def describe(self, t: int) -> str:
        raise NotImplementedError

    def parse_attr(self, a: int) -> tuple[str, Any] | None:
        raise NotImplementedError

    # polygonal objects --------------------------------------------------------
    def parse_poly(self, t: int, end: int, kw0: str) -> "_PolyStub":
        """A placeholder: every polygonal body of the file is decoded in one batch."""
        stub = _PolyStub(t, end, kw0)
        self.polys.append(stub)
        return stub

    def build_polys(self, stubs: list["_PolyStub"]) -> dict[int, PolyObj]:
        """Decode polygonal bodies: big plain ones alone (plain_poly), the others at once
        (vectorized over every record and vertex of the batch, so many small objects
        cost little more than one big one)."""
        out: dict[int, PolyObj] = {}
        rest = []
        for stub in stubs:
            obj = self.plain_poly(stub) if stub.end - stub.t >= _PLAIN_MIN else None
            if obj is None:
                rest.append(stub)
            else:
                out[id(stub)] = obj
        if rest:
            out.update(self.batch_polys(rest))
        for stub in stubs:
            if stub.kw == "POLYSTRIP":
                strips = out[id(stub)]
                if np.any(strips.counts() < 3):
                    raise self.err(stub.t, "a triangle strip needs at least 3 vertices")
                out[id(stub)] = _strip_triangles(strips)
        return out

    def plain_poly(self, stub: "_PolyStub") -> PolyObj | None:
        """The body when most records have the plain shape '[KW n [x y z] ...]', else None
        (the general decoder takes it all).

        A record is plain when its tokens sit exactly where that shape puts them (a
        few gathers over the body, no per-record Python); the other records (with
        attributes) go through the general decoder one record each and are merged in.
        """
        tk = self.tk
        t0, t1 = stub.t, stub.end
        if not len(tk.nums):
            return None
        k = tk.kinds[t0:t1]
        n = len(k)
        d = tk.depth[t0:t1]
        rec = np.flatnonzero((k == OPEN) & (d == d[0]))
        R = len(rec)
        if R == 0 or rec[0] != 0:
            return None
        span = np.diff(np.append(rec, n))
        kw_word = k[np.minimum(rec + 1, n - 1)] == WORD
        na = self.head_attr_counts(t0, k, rec, kw_word)
        hrec = rec + 4 * na  # the record as if its head attributes were not there
        at = np.minimum(hrec + 2, n - 1)
        cand = kw_word & (k[at] == NUM) & (span >= 4 + 4 * na)
        cnt_f = np.where(cand, tk.nums[tk.numidx[at + t0]], 0.0)
        counts = np.clip(cnt_f, 0, 2 ** 40).astype(np.int64)
        plain = cand & (counts == cnt_f) & (span == 4 + 4 * na + 5 * counts)
        counts = np.where(plain, counts, 0)
        first = np.cumsum(counts) - counts
        Kp = int(counts.sum())
        vrec = np.repeat(np.arange(R), counts)
        vo = np.repeat(hrec + 3 - 5 * first, counts) + 5 * np.arange(Kp)
        # a vertex is the five kinds '[' n n n ']': one unaligned 8-byte gather each
        k8 = np.ndarray(shape=(n,), dtype="<u8", buffer=np.concatenate([k, np.zeros(8, np.uint8)]),
                        strides=(1,))
        bad_v = (k8[vo] & _U40) != _VERTEX_KINDS
        bad = np.bincount(vrec[bad_v], minlength=R) > 0
        bad |= k[np.minimum(hrec + 3 + 5 * counts, n - 1)] != CLOSE
        kw_ok = (_word_keys(tk, rec + 1 + t0) == _key(stub.kw)) & \
            (tk.ends[rec + 1 + t0] - tk.starts[rec + 1 + t0] == len(stub.kw))
        plain &= ~bad & kw_ok
        odd = np.flatnonzero(~plain)
        if len(odd) * 4 > R:
            return None
        subs = {}
        if len(odd):
            stubs = [_PolyStub(int(rec[r]) + t0, int(rec[r] + span[r]) + t0, stub.kw)
                     for r in odd.tolist()]
            done = self.batch_polys(stubs)
            for r, st_ in zip(odd.tolist(), stubs):
                q = done[id(st_)]
                if q.planes is not None or q.normals is not None or q.internal is not None:
                    return None
                subs[r] = q
        cnt = np.where(plain, counts, 0)
        for r, q in subs.items():
            cnt[r] = len(q.verts)
        offsets = np.zeros(R + 1, dtype=np.int64)
        np.cumsum(cnt, out=offsets[1:])
        K = int(offsets[-1])
        if not subs and K == Kp:  # every record plain: the vertices in file order
            verts = tk.nums[tk.numidx[vo + 1 + t0][:, None] + np.arange(3)]
        else:
            verts = np.empty((K, 3))
            keep_v = plain[vrec]
            vn = tk.numidx[vo[keep_v] + 1 + t0]
            dest = offsets[vrec[keep_v]] + (np.arange(Kp) - first[vrec])[keep_v]
            verts[dest] = tk.nums[vn[:, None] + np.arange(3)]
        rec_attrs = self.head_attrs(t0, rec, np.where(plain, na, 0))
        corner_attrs: dict[int, dict] = {}
        if any(q.rec_attrs for q in subs.values()):
            rec_attrs = dict(rec_attrs)  # a few odd records: back to plain dicts
        for r, q in subs.items():
            o = int(offsets[r])
            verts[o:o + len(q.verts)] = q.verts
            if q.rec_attrs and 0 in q.rec_attrs:
                assert isinstance(rec_attrs, dict)  # made a dict above
                rec_attrs[r] = q.rec_attrs[0]
            for c, ad in (q.corner_attrs or {}).items():
                corner_attrs[o + c] = ad
        obj = PolyObj(_REC_KINDS[stub.kw], verts, offsets, np.arange(K, dtype=np.int64),
                      rec_attrs=rec_attrs or None, corner_attrs=corner_attrs or None)
        obj.name = stub.name
        obj.attrs = stub.attrs
        return obj

    def head_attr_counts(self, t0: int, k: np.ndarray, rec: np.ndarray,
                         live: np.ndarray) -> np.ndarray:
        """Per record (token offsets rec into a body starting at token t0, kinds k): how
        many '[name number]' attributes open its head, names of at most 16 bytes other
        than PLANE (up to _HEAD_ATTRS_MAX; a record with more goes the general way)."""
        tk = self.tk
        n = len(k)
        na = np.zeros(len(rec), dtype=np.int64)
        live = live.copy()
        for _ in range(_HEAD_ATTRS_MAX):
            p0 = np.minimum(rec + 2 + 4 * na, n - 4)
            ok = live & (rec + 5 + 4 * na < n)
            ok &= (k[p0] == OPEN) & (k[p0 + 1] == WORD) & (k[p0 + 2] == NUM) & (k[p0 + 3] == CLOSE)
            if not ok.any():
                break
            w = p0[ok] + 1 + t0
            ok[ok] = (tk.ends[w] - tk.starts[w] <= 16) & (_word_keys(tk, w) != _K_PLANE)
            na += ok
            live &= ok
        return na

    def head_attrs(self, t0: int, rec: np.ndarray, na: np.ndarray) -> Mapping:
        """rec_attrs of records whose heads open with na[r] '[name number]' attributes
        (see head_attr_counts): names decoded once per distinct spelling, values in
        one gather, kept by column (a RecordAttrs: no Python per record)."""
        tk = self.tk
        A = int(na.sum())
        if not A:
            return {}
        ar = np.repeat(np.arange(len(rec)), na)
        j = np.arange(A) - np.repeat(np.cumsum(na) - na, na)
        w = rec[ar] + 3 + 4 * j + t0  # the name tokens; the values follow them
        lw = tk.ends[w] - tk.starts[w]
        ws = tk.starts[w]
        key = np.stack([tk.u64[ws] & _LEN_MASK[np.minimum(lw, 8)],
                        tk.u64[ws + 8] & _LEN_MASK[np.clip(lw - 8, 0, 8)]], axis=1)
        # one integer per spelling: unique 1-D sorts are far cheaper than row sorts
        _, i0 = np.unique(key[:, 0], return_inverse=True)
        _, i1 = np.unique(key[:, 1], return_inverse=True)
        _, first, inv = np.unique(i0.reshape(-1) * (int(i1.max()) + 1) + i1.reshape(-1),
                                  return_index=True, return_inverse=True)
        inv = inv.reshape(-1)
        names = [tk.text(int(w[i])) for i in first.tolist()]
        vals = tk.nums[tk.numidx[w + 1]]
        # records alike (the same names in the same order) share their keys
        has = np.flatnonzero(na)
        width = int(na.max())
        sig = np.full((len(rec), width), -1, dtype=np.int64)
        sig[ar, j] = inv
        vmat = np.zeros((len(rec), width))
        vmat[ar, j] = vals
        base = len(names) + 1
        if base ** width < 2 ** 62:  # a list of names as one integer
            code = (sig[has] + 1) @ (base ** np.arange(width, dtype=np.int64))
            _, gfirst, ginv = np.unique(code, return_index=True, return_inverse=True)
            usig = sig[has][gfirst]
        else:
            usig, ginv = np.unique(sig[has], axis=0, return_inverse=True)
        ginv = ginv.reshape(-1)
        groups = []
        for g, row in enumerate(usig.tolist()):  # one step per distinct list of names
            nm = tuple(names[i] for i in row if i >= 0)
            rs = has[ginv == g]
            groups.append((nm, rs, vmat[rs, :len(nm)]))
        if all(len({n.lower() for n in nm}) == len(nm) for nm, _, _ in groups):
            return RecordAttrs(groups)
        out: dict[int, dict] = {}  # a name given twice in one head: the last one counts
        for nm, rs, vm in groups:
            lk = [x.lower() for x in nm]
            for r, vs in zip(rs.tolist(), vm.tolist()):
                out[r] = dict(zip(lk, zip(nm, vs)))
        return out

    def simple_attrs(self, br: np.ndarray) -> list[tuple[str, float] | None]:
        """(name, value) of each '[name number]' attribute at brackets br whose name has
        at most 16 bytes, None for the others (parse_attr reads those): the names are
        decoded once per distinct spelling, so many attributes cost no Python parsing."""
        tk = self.tk
        out: list[tuple[str, float] | None] = [None] * len(br)
        if not len(br):
            return out
        nt = np.minimum(br + 3, len(tk.kinds) - 1)
        ln = tk.ends[br + 1] - tk.starts[br + 1]
        ok = ((tk.match[br] == br + 3) & (tk.kinds[br + 1] == WORD) & (tk.kinds[br + 2] == NUM)
              & (ln <= 16) & (nt == br + 3))
        idx = np.flatnonzero(ok)
        if not len(idx):
            return out
        w = br[idx] + 1
        lw = ln[idx]
        ws = tk.starts[w]
        # the exact bytes of the name (case kept) as two words
        key = np.stack([tk.u64[ws] & _LEN_MASK[np.minimum(lw, 8)],
                        tk.u64[ws + 8] & _LEN_MASK[np.clip(lw - 8, 0, 8)]], axis=1)
        _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
        names = [tk.text(int(w[i])) for i in first.tolist()]
        vals = tk.nums[tk.numidx[w + 1]].tolist()
        for i, j, v in zip(idx.tolist(), inv.reshape(-1).tolist(), vals):
            out[i] = (names[j], v)
        return out

    def batch_polys(self, stubs: list["_PolyStub"]) -> dict[int, PolyObj]:
        """Decode polygonal bodies at once (vectorized over every record and vertex)."""
        tk = self.tk
        if not stubs:
            return {}
        S = len(stubs)
        b_start = np.array([s.t for s in stubs], dtype=np.int64)
        b_end = np.array([s.end for s in stubs], dtype=np.int64)
        b_len = b_end - b_start
        # depth relative to each body: records at 1, their brackets at 2, vertex brackets at 3
        if S == 1:  # one body: slices, no gathers
            t0, t1 = int(b_start[0]), int(b_end[0])
            idx = np.arange(t0, t1)
            body_of = np.zeros(t1 - t0, dtype=np.int64)
            d = tk.depth[t0:t1] - (tk.depth[t0] - 1)
            k = tk.kinds[t0:t1]
        else:
            idx = np.repeat(b_start - (np.cumsum(b_len) - b_len), b_len) + np.arange(int(b_len.sum()))
            body_of = np.repeat(np.arange(S), b_len)
            d = tk.depth[idx] - (tk.depth[b_start] - 1)[body_of]
            k = tk.kinds[idx]
        isopen = k == OPEN
        self.cur = int(b_start[0])

        # positions in idx of the brackets of each level; a running count of them gives,
        # for any token, the bracket of that level it sits in (cheaper than searching)
        rec_mask = isopen & (d == 1)
        rec_pos = np.flatnonzero(rec_mask)
        rec = idx[rec_pos]
        rank_rec = np.cumsum(rec_mask, dtype=np.int32) - 1
        others = idx[(d == 0) & ~isopen & (k != CLOSE)]
        if len(others):
            raise self.err(int(others[0]), f"unexpected {self.describe(int(others[0]))}")
        rec_body = body_of[rec_pos]
        if np.any(tk.kinds[rec + 1] != WORD):
            bad = int(rec[np.flatnonzero(tk.kinds[rec + 1] != WORD)[0]])
            raise self.err(bad, f"expected a record keyword, found {self.describe(bad)}")
        want_kw = [s.kw for s in stubs]
        kw_keys = {w: (_key(w), len(w)) for w in set(want_kw)}
        want_key = np.array([kw_keys[w][0] for w in want_kw], dtype=np.uint64)[rec_body]
        want_len = np.array([kw_keys[w][1] for w in want_kw], dtype=np.int64)[rec_body]
        rkeys = _word_keys(tk, rec + 1)
        wrong = (rkeys != want_key) | (tk.ends[rec + 1] - tk.starts[rec + 1] != want_len)
        if np.any(wrong):
            i = int(np.flatnonzero(wrong)[0])
            raise self.err(int(rec[i]), f"expected '[{want_kw[rec_body[i]]}' like the records "
                                        f"before it, found {self.describe(int(rec[i]))}")
        nrec = len(rec)
        what = "polygonal object"

        # brackets one and two levels down: attributes or vertices, then vertex attributes
        c1_mask = isopen & (d == 2)
        c1_pos = np.flatnonzero(c1_mask)
        c1 = idx[c1_pos]
        rank_c1 = np.cumsum(c1_mask, dtype=np.int32) - 1
        head1 = tk.kinds[c1 + 1]
        if np.any(head1 == CLOSE):
            bad = int(c1[np.flatnonzero(head1 == CLOSE)[0]])
            raise self.err(bad, "empty brackets '[]'")
        is_attr1 = head1 == WORD
        key1 = np.zeros(len(c1), dtype=np.uint64)
        key1[is_attr1] = _word_keys(tk, c1[is_attr1] + 1)
        is_plane = is_attr1 & (key1 == _K_PLANE)
        gen1 = is_attr1 & ~is_plane
        is_vert = ~is_attr1
        c2_mask = isopen & (d == 3)
        c2_pos = np.flatnonzero(c2_mask)
        c2 = idx[c2_pos]
        rank_c2 = np.cumsum(c2_mask, dtype=np.int32) - 1
        par2 = rank_c1[c2_pos]
        head2 = tk.kinds[c2 + 1]
        key2 = np.zeros(len(c2), dtype=np.uint64)
        w2 = head2 == WORD
        key2[w2] = _word_keys(tk, c2[w2] + 1)
        in_vert2 = is_vert[par2] if len(c2) else np.zeros(0, bool)
        is_norm = in_vert2 & (key2 == _K_NORMAL)
        is_int = in_vert2 & (key2 == _K_INTERNAL) & (tk.match[c2] == c2 + 2)
        gen2 = in_vert2 & ~is_norm & ~is_int
        if np.any(in_vert2 & ~w2):
            bad = int(c2[np.flatnonzero(in_vert2 & ~w2)[0]])
            raise self.err(bad, f"{what}: a vertex holds attributes and three numbers, "
                                f"found {self.describe(bad)}")

        # everything inside a general attribute is parsed the slow way, below
        gen = np.concatenate([c1[gen1], c2[gen2]])
        keep = np.ones(len(idx), dtype=bool)
        if len(gen):
            mark = np.zeros(len(idx) + 1, dtype=np.int32)
            gpos = np.concatenate([c1_pos[gen1], c2_pos[gen2]])
            np.add.at(mark, gpos, 1)
            np.add.at(mark, gpos + (tk.match[gen] - gen) + 1, -1)
            keep = np.cumsum(mark[:-1]) == 0
        deep = keep & (d >= 4) & ~((k == CLOSE) & (d == 3))
        if np.any(deep):
            bad = int(idx[np.flatnonzero(deep)[0]])
            raise self.err(bad, f"{what}: unexpected {self.describe(bad)} inside a vertex attribute")
        heads = np.zeros(len(idx), dtype=bool)
        heads[rec_pos + 1] = True  # a body is one run of idx: the next token is at pos + 1
        heads[c1_pos[is_attr1] + 1] = True
        heads[c2_pos[w2] + 1] = True
        stray = keep & ~heads & ((k == WORD) | (k == STR)) & (d >= 1)
        if np.any(stray):
            bad = int(idx[np.flatnonzero(stray)[0]])
            raise self.err(bad, f"{what}: unexpected {self.describe(bad)}")

        # vertex counts: one number directly in each record
        cnt_pos = np.flatnonzero(keep & (k == NUM) & (d == 1))
        cnt_tok = idx[cnt_pos]
        cnt_rec = rank_rec[cnt_pos]
        per = np.bincount(cnt_rec, minlength=nrec)
        if np.any(per != 1):
            r = int(np.flatnonzero(per != 1)[0])
            msg = "missing vertex count" if per[r] == 0 else "more than one vertex count"
            raise self.err(int(rec[r]), f"{what}: {msg}")
        counts_f = tk.nums[tk.numidx[cnt_tok]]
        counts = np.clip(counts_f, -1, 2 ** 40).astype(np.int64)
        vrec = rank_rec[c1_pos[is_vert]]
        have = np.bincount(vrec, minlength=nrec)
        if np.any((counts != counts_f) | (counts != have)):
            r = int(np.flatnonzero((counts != counts_f) | (counts != have))[0])
            raise self.err(int(rec[r]), f"{what}: vertex count says {tk.text(int(cnt_tok[r]))} "
                                        f"but {int(have[r])} vertices follow")

        # numbers one level down: vertex coordinates and polygon planes
        n1_pos = np.flatnonzero(keep & (k == NUM) & (d == 2))
        n1 = idx[n1_pos]
        box1 = rank_c1[n1_pos]
        nper1 = np.bincount(box1, minlength=len(c1))
        bad1 = (is_vert & (nper1 != 3)) | (is_plane & (nper1 != 4)) | (gen1 & (nper1 != 0))
        if np.any(bad1):
            b = int(np.flatnonzero(bad1)[0])
            need = 3 if is_vert[b] else 4
            raise self.err(int(c1[b]), f"{what}: expected {need} numbers in "
                                       f"{'a vertex' if is_vert[b] else 'a plane'}, found {int(nper1[b])}")
        v1 = tk.nums[tk.numidx[n1]]
        verts = v1[is_vert[box1]].reshape(-1, 3)
        K = len(verts)
        offsets = np.zeros(nrec + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        planes = np.zeros((nrec, 4))
        has_plane = np.zeros(nrec, dtype=bool)
        if np.any(is_plane):
            prec = rank_rec[c1_pos[is_plane]]
            if np.any(np.bincount(prec, minlength=nrec) > 1):
                r = int(np.flatnonzero(np.bincount(prec, minlength=nrec) > 1)[0])
                raise self.err(int(rec[r]), f"{what}: more than one plane")
            planes[prec] = v1[is_plane[box1]].reshape(-1, 4)
            has_plane[prec] = True

        # vertex attributes: normals and internal-edge flags
        vert_of_c1 = np.cumsum(is_vert) - 1
        n2_pos = np.flatnonzero(keep & (k == NUM) & (d == 3))
        n2 = idx[n2_pos]
        box2 = rank_c2[n2_pos]
        nper2 = np.bincount(box2, minlength=len(c2))
        if np.any(is_norm & (nper2 != 3)):
            b = int(np.flatnonzero(is_norm & (nper2 != 3))[0])
            raise self.err(int(c2[b]), f"{what}: expected 3 numbers in a normal, found {int(nper2[b])}")
        normals = np.zeros((K, 3))
        has_normal = np.zeros(K, dtype=bool)
        if np.any(is_norm):
            nvert = vert_of_c1[par2[is_norm]]
            if np.any(np.bincount(nvert, minlength=K) > 1):
                raise self.err(int(c2[is_norm][0]), f"{what}: a vertex with two normals")
            normals[nvert] = tk.nums[tk.numidx[n2]][is_norm[box2]].reshape(-1, 3)
            has_normal[nvert] = True
        internal = np.zeros(K, dtype=bool)
        if np.any(is_int):
            internal[vert_of_c1[par2[is_int]]] = True

        rec_attrs: dict[int, dict] = {}
        corner_attrs: dict[int, dict] = {}
        g1 = np.flatnonzero(gen1)
        simple = self.simple_attrs(c1[g1])
        for b, r, sa in zip(g1.tolist(), rank_rec[c1_pos[g1]].tolist(), simple):
            a = sa if sa is not None else self.parse_attr(int(c1[b]))
            if a is not None:
                rec_attrs.setdefault(r, {})[a[0].lower()] = a
        for b in np.flatnonzero(gen2).tolist():
            a = self.parse_attr(int(c2[b]))
            if a is not None:
                corner_attrs.setdefault(int(vert_of_c1[par2[b]]), {})[a[0].lower()] = a

        # cut the batch into its objects
        r_lo = np.searchsorted(rec, b_start)
        r_hi = np.searchsorted(rec, b_end)
        out: dict[int, PolyObj] = {}
        newell = None
        # per object, from running counts: whether any / all of its records have a plane,
        # its vertices a normal, any edge is internal (no per-object array passes)
        va_all, vb_all = offsets[r_lo], offsets[r_hi]
        n_rec, n_vert = r_hi - r_lo, vb_all - va_all

        def counted(flags: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
            cs = np.concatenate([[0], np.cumsum(flags, dtype=np.int64)])
            return cs[hi] - cs[lo]

        planes_n = counted(has_plane, r_lo, r_hi)
        normals_n = counted(has_normal, va_all, vb_all)
        internal_n = counted(internal, va_all, vb_all)
        # the attribute tables of each object: the keys grouped by object once
        ra_of = _group_keys(rec_attrs, r_lo, r_hi)
        ca_of = _group_keys(corner_attrs, va_all, vb_all)
        kinds = {w: _REC_KINDS[w] for w in kw_keys}
        rows = zip(stubs, r_lo.tolist(), r_hi.tolist(), va_all.tolist(), vb_all.tolist(),
                   planes_n.tolist(), n_rec.tolist(), normals_n.tolist(), n_vert.tolist(),
                   internal_n.tolist())
        for i, (stub, ra, rb, va, vb, npl, nr, nnm, nv, nin) in enumerate(rows):
            pl = None
            if npl:
                pl = planes[ra:rb]
                if npl < nr:  # some polygons lack a plane: compute theirs
                    if newell is None:
                        newell = _newell_planes(verts, counts)
                    pl = np.where(has_plane[ra:rb, None], pl, newell[ra:rb])
            nm = None
            if nnm:
                nm = normals[va:vb]
                if nnm < nv:  # some vertices lack a normal: use their polygon's
                    if pl is None:
                        if newell is None:
                            newell = _newell_planes(verts, counts)
                        src = newell[ra:rb]
                    else:
                        src = pl
                    nm = np.where(has_normal[va:vb, None], nm, np.repeat(src[:, :3], counts[ra:rb], axis=0))
            obj = PolyObj.from_arrays(kinds[stub.kw], verts[va:vb], offsets[ra:rb + 1] - va,
                                      np.arange(nv, dtype=np.int64), planes=pl, normals=nm,
                                      internal=internal[va:vb] if nin else None,
                                      rec_attrs=ra_of.get(i), corner_attrs=ca_of.get(i))
            obj.name = stub.name
            obj.attrs = stub.attrs
            out[id(stub)] = obj
        return out


def _group_keys(table: dict[int, Any], lo: np.ndarray, hi: np.ndarray) -> dict[int, dict[int, Any]]:
    """{object: {key - lo[object]: value}} for the keys of ``table`` that fall in the
    objects' ranges [lo, hi) (ranges in order, not overlapping): one pass over the keys,
    not one over all keys per object."""
    if not table:
        return {}
    keys = np.fromiter(table, dtype=np.int64, count=len(table))
    obj = np.searchsorted(lo, keys, side="right") - 1
    ok = (obj >= 0) & (keys < hi[np.maximum(obj, 0)])
    out: dict[int, dict[int, Any]] = {}
    lo_l = lo.tolist()
    for key, o in zip(keys[ok].tolist(), obj[ok].tolist()):
        d = out.get(o)
        if d is None:
            d = out[o] = {}
        d[key - lo_l[o]] = table[key]
    return out


class _PolyStub(IObj):
    """Stands in for a polygonal object until the batch decoding replaces it."""

    TYPE_NAME = "poly"
    __slots__ = ("t", "end", "kw")

    def __init__(self, t: int, end: int, kw: str) -> None:
        super().__init__()
        self.t, self.end, self.kw = t, end, kw


def _replace_stubs(v: Any, done: dict[int, PolyObj], in_attrs: bool = True) -> Any:
    """The value with every _PolyStub swapped for its decoded object (lists, and, when
    ``in_attrs`` says some attribute of the file holds an object, attributes)."""
    if isinstance(v, _PolyStub):
        v = done[id(v)]
    if isinstance(v, IritList):
        v.items = [_replace_stubs(x, done, in_attrs) for x in v.items]
    if not in_attrs:
        return v
    tables = [v.attrs] if isinstance(v, IObj) else []
    if isinstance(v, PolyObj):
        if not isinstance(v.rec_attrs, RecordAttrs):  # (those hold numbers only)
            tables += list((v.rec_attrs or {}).values())
        tables += list((v.corner_attrs or {}).values())
    for table in tables:
        for key, (an, av) in list(table.items()):
            if isinstance(av, IObj):
                table[key] = (an, _replace_stubs(av, done, in_attrs))
    return v


def _strip_triangles(strips: PolyObj) -> PolyObj:
    """The triangles of triangle strips (records of n vertices: n - 2 triangles).

    Triangle j of a strip is vertices j, j+1, j+2, every other one turned so that
    all face the way the first does; the edges a strip's triangles share are
    internal (the strip is one piece of surface).  Attributes of a strip go to each
    of its triangles; per-vertex data (normals, attributes) to every corner on that
    vertex.
    """
    counts = strips.counts()
    ntri = counts - 2
    tri_strip = np.repeat(np.arange(len(counts)), ntri)
    j = np.arange(int(ntri.sum())) - np.repeat(np.cumsum(ntri) - ntri, ntri)
    first = strips.offsets[:-1][tri_strip] + j  # corner of vertex j in the strip
    odd = (j & 1).astype(bool)
    c = np.stack([first + odd, first + ~odd, first + 2], axis=1)  # corners of the strip
    last = j == ntri[tri_strip] - 1
    internal = np.zeros_like(c, dtype=bool)
    internal[:, 0] = j > 0  # the edge shared with the triangle before
    internal[odd, 2] = ~last[odd]  # the edge shared with the triangle after
    internal[~odd, 1] = ~last[~odd]
    corners = c.reshape(-1)
    rec_attrs = None
    if strips.rec_attrs:
        rec_attrs = {t: dict(strips.rec_attrs[int(r)]) for t, r in enumerate(tri_strip.tolist())
                     if int(r) in strips.rec_attrs}
    corner_attrs = None
    if strips.corner_attrs:
        keyed = np.isin(corners, np.fromiter(strips.corner_attrs, dtype=np.int64))
        corner_attrs = {int(k): dict(strips.corner_attrs[int(corners[k])])
                        for k in np.flatnonzero(keyed)}
    out = PolyObj(POLYGONS, strips.verts, np.arange(0, 3 * len(c) + 1, 3),
                  strips.index[corners],
                  normals=None if strips.normals is None else strips.normals[corners],
                  internal=internal.reshape(-1), rec_attrs=rec_attrs or None,
                  corner_attrs=corner_attrs or None)
    out.name, out.attrs = strips.name, strips.attrs
    return out


def _newell_planes(verts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Plane (a, b, c, d) of each polygon by Newell's method (unit normal, a.p + d = 0)."""
    m = len(counts)
    out = np.zeros((m, 4))
    if m == 0 or len(verts) == 0:
        return out
    start = np.concatenate([[0], np.cumsum(counts)[:-1]])
    nxt = np.arange(len(verts)) + 1
    last = start + counts - 1
    ok = counts > 0
    nxt[last[ok]] = start[ok]
    p, q = verts, verts[nxt]
    cr = np.cross(p, q)
    nz = np.flatnonzero(ok)
    n = np.zeros((m, 3))
    n[nz] = np.add.reduceat(cr, start[nz], axis=0)
    c = np.zeros((m, 3))
    c[nz] = np.add.reduceat(verts, start[nz], axis=0) / counts[nz, None]
    ln = np.linalg.norm(n, axis=1)
    n = np.where(ln[:, None] > 0, n / np.where(ln > 0, ln, 1)[:, None], 0.0)
    out[:, :3] = n
    out[:, 3] = -np.einsum("ij,ij->i", n, c)
    return out
