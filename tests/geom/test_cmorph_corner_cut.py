"""cmorph's corner-cutting methods (IRIT's methods 1 to 4)."""
from __future__ import annotations

import numpy as np
import pytest

from irilike.geom import freeform as ff
from irilike.geom import nurbs as nb
from irilike.geom.freeform import morph
from irilike.model.geom import Curve
from irilike.model.values import CtlPt


def _arches() -> tuple[Curve, Curve]:
    def pts(xy):
        return [CtlPt("E2", list(p)) for p in xy]
    a = ff.cbspline(3, pts([(-0.1, 0.0), (-0.4, 0.5), (-0.6, 0.0), (-0.8, 0.3)]), "open")
    b = ff.cbspline(3, pts([(0.1, 0.0), (0.4, -0.5), (0.8, 0.1), (1.0, 0.6)]), "open")
    return a, b


@pytest.mark.parametrize("keep_length,filt", [(False, False), (True, False), (False, True),
                                              (True, True)])
def test_sequence_runs_from_c1_to_c2_through_a_line(keep_length, filt) -> None:
    a, b = _arches()
    seq = ff.cmorph_corner_cut(a, b, 0.01, keep_length, filt)
    assert len(seq) > 5
    assert np.allclose(seq[0].ctlpts, a.ctlpts) and np.allclose(seq[-1].ctlpts, b.ctlpts)
    # somewhere in the middle the control polygon is (nearly) straight
    def off_line(p: np.ndarray) -> float:
        p = np.pad(p, ((0, 0), (0, 3 - p.shape[1])))
        d = (p[-1] - p[0]) / np.linalg.norm(p[-1] - p[0])
        r = p - p[0]
        return float(np.max(np.linalg.norm(r - np.outer(r @ d, d), axis=1)))
    # (the tangent filter removes exactly those near-line middle curves)
    assert (min(off_line(c.ctlpts) for c in seq) < 0.01) != filt
    # neighbours move at most twice the step per control point (L1)
    lim = 0.01 * a.n
    steps = [np.abs(p.ctlpts - q.ctlpts).sum() for p, q in zip(seq, seq[1:])]
    assert max(steps) <= 2 * lim + 1e-9


def test_length_matching_gives_the_middle_line_the_mean_length() -> None:
    a, b = _arches()
    seq = ff.cmorph_corner_cut(a, b, 0.01, True, False)
    def bend(c: Curve) -> float:
        u, v = c.ctlpts[1] - c.ctlpts[0], c.ctlpts[-1] - c.ctlpts[0]
        return abs(u[0] * v[1] - u[1] * v[0])
    mid = min(seq, key=bend)
    cut1 = morph._cut_to_line(nb.pad3(a.ctlpts), 0.01)[-1]
    cut2 = morph._cut_to_line(nb.pad3(b.ctlpts), 0.01)[-1]
    want = np.sqrt(np.linalg.norm(cut1[-1] - cut1[0]) * np.linalg.norm(cut2[-1] - cut2[0]))
    assert np.linalg.norm(mid.ctlpts[-1] - mid.ctlpts[0]) == pytest.approx(want, rel=0.05)


def test_bad_input_is_refused() -> None:
    a, b = _arches()
    with pytest.raises(ff.FreeformError, match="step"):
        ff.cmorph_corner_cut(a, b, 0.0, False, False)
    with pytest.raises(ff.FreeformError, match="step"):
        ff.cmorph_corner_cut(a, b, 0.7, False, False)
    circ = ff.circle((0.0, 0.0, 0.0), 1.0)
    with pytest.raises(ff.FreeformError, match="non-rational"):
        ff.cmorph_corner_cut(circ, circ, 0.01, False, False)
