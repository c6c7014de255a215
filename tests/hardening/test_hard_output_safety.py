"""PostScript and SVG safety: hostile attribute values, names and titles give an
error or inert output; the output bytes hold nothing but drawing."""
from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from hard_helpers import quiet_interp, run_guarded

HOSTILE = [
    ") (x) print (",
    "%!PS\n(/etc/passwd) (r) file",
    "1 0 0 setrgbcolor } bind def quit {",
    "</svg><script>alert(1)</script>",
    '"/><script>alert(1)</script><x a="',
    "\n%%EOF\nshowpage\n",
    "1 2 3] 0 setdash (x) run [",
    "&lt;&#x3c;\u202e\x00\x1b[31m",
]

# Tokens a drawing EPS may hold: numbers, our procedure names, paint operators.
_PS_OPS = set("""m l s f L K LD KD F FK H HK X XK moveto lineto stroke fill closepath newpath arc
setgray setrgbcolor setlinewidth setdash setlinecap setlinejoin gsave grestore showpage
bind def save restore translate scale dup mul exch sub add begin end dict r x y roll
clip rectclip rectfill rectstroke concat""".split())
_FORBIDDEN_PS = ("file", "run", "deletefile", "renamefile", "exec", "quit", "print", "==",
                 "systemdict", "currentfile", "token", "setpagedevice", "(")


def _check_ps(data: bytes) -> None:
    text = data.decode("ascii")  # non-ASCII bytes would already be a failure
    for line in text.splitlines():
        if line.startswith("%"):
            continue  # a comment: inert whatever it says (it is one line by construction)
        assert "(" not in line and ")" not in line, f"string literal in {line!r}"
        for tok in re.findall(r"[^\s\[\]{}]+", line):
            if re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", tok):
                continue
            tok = tok.lstrip("/")
            assert tok in _PS_OPS, f"unexpected PostScript token {tok!r} in {line!r}"


# PDF content operators a drawing may hold, and the objects around them
_PDF_OPS = set("""q Q cm w J j d m l c h S f B n re W g G rg RG Do""".split())


def _check_pdf(data: bytes) -> None:
    """A PDF of ours: the objects we write and nothing else (no JavaScript, actions, forms
    or embedded files), every string hex, the content only numbers and paint operators."""
    import zlib
    assert data.startswith(b"%PDF-1.4\n")
    lowered = data.lower()
    for bad in (b"/js", b"/javascript", b"/aa", b"/openaction", b"/launch", b"/uri",
                b"/embeddedfile", b"/acroform", b"/xfa"):
        assert bad not in lowered, bad
    streams = list(re.finditer(rb"<<([^>]*)>>\nstream\n", data))
    assert streams
    # outside the streams, only dictionaries of names, numbers, references and hex strings
    outside = re.sub(rb"stream\n.*?\nendstream", b"", data, flags=re.S)
    assert b"(" not in outside.replace(b"(irilike illustrate)", b"").replace(b"(irilike)", b"") \
        .replace(b"(D:", b"<D:"), "a string literal outside our own"
    for m in streams:
        n = int(re.search(rb"/Length (\d+)", m.group(1)).group(1))
        body = data[m.end():m.end() + n]
        text = (zlib.decompress(body) if b"FlateDecode" in m.group(1) else body).decode("ascii")
        assert not re.search(r"\b(nan|inf|infinity)\b", text, re.IGNORECASE)
        for tok in re.findall(r"[^\s\[\]]+", text):
            if re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)", tok) or tok in ("/Pf", "/Ph", "/Pc"):
                continue
            assert tok in _PDF_OPS, f"unexpected PDF token {tok!r}"


def _check_svg(data: bytes) -> ET.Element:
    root = ET.fromstring(data)  # well-formed XML, or this raises
    for el in root.iter():
        tag = el.tag.split("}")[-1].lower()
        assert tag not in ("script", "foreignobject", "iframe", "object", "embed"), tag
        for k, v in el.attrib.items():
            k = k.split("}")[-1].lower()
            assert not k.startswith("on"), (tag, k)
            assert "javascript:" not in v.lower()
            assert k not in ("href",), (tag, k)
    assert b"<script" not in data.lower()
    return root


def _lit(s: str) -> str:
    return s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


OBJ = ("o = poly(list(point(-0.5, -0.5, 0), point(0.5, -0.5, 0), point(0.5, 0.5, 0),"
       " point(-0.5, 0.5, 0)), 1);")


@pytest.mark.parametrize("attr", ["dash", "rgb", "color", "width", "name"])
@pytest.mark.parametrize("value", HOSTILE)
def test_hostile_attribute_values(tmp_path, monkeypatch, attr, value):
    monkeypatch.chdir(tmp_path)
    interp, _, _ = quiet_interp()
    set_it = (f'l = list(o); setname(l, 0, "{_lit(value)}"); o = l;' if attr == "name"
              else f'attrib(o, "{attr}", "{_lit(value)}");')
    for out, check, pflags in (("o.eps", _check_ps, ""), ("o.svg", _check_svg, ""),
                               ("o.pdf", _check_pdf, "-d"), ("p.svg", _check_svg, "-L a4")):
        e = run_guarded(interp, OBJ + set_it + f'illustrate(o, "{out}", "", "{pflags}");')
        path = tmp_path / out
        if e is None:
            check(path.read_bytes())
        else:
            assert not path.exists() or check(path.read_bytes()) is None


@pytest.mark.parametrize("value", HOSTILE)
def test_hostile_output_file_name_as_title(tmp_path, monkeypatch, value):
    monkeypatch.chdir(tmp_path)
    interp, _, _ = quiet_interp()
    # The title is the output file's base name; '/' and NUL cannot be in a file name.
    name = value.replace("/", "_").replace("\x00", "_")
    for ext, check, pflags in ((".eps", _check_ps, ""), (".svg", _check_svg, ""), (".pdf", _check_pdf, ""),
                               (".p.svg", _check_svg, "-L tight")):
        fname = name + ext
        e = run_guarded(interp, OBJ + f'illustrate(o, "{_lit(fname)}", "", "{pflags}");')
        if e is None:
            data = (tmp_path / fname).read_bytes()
            check(data)
            if ext == ".svg":
                title = _check_svg(data).find("{http://www.w3.org/2000/svg}title")
                assert title is None or "<" not in (title.text or "") or "script" in name


def test_hostile_attributes_from_a_model_file(tmp_path):
    """A stranger's data file whose attributes try to inject PostScript or SVG."""
    hostile_ps = "1 0 0 setrgbcolor } bind def (/etc/passwd) (r) file {"
    hostile_svg = "</svg><script>alert(1)</script>"
    itd = (f'[OBJECT [DASH "{hostile_ps}"] [RGB "{hostile_svg}"] [WIDTH "{hostile_ps}"] EVIL\n'
           "    [POLYLINE 2\n        [-0.5 0 0]\n        [0.5 0.2 0]\n    ]\n]\n"
           f'[OBJECT [COLOR "{hostile_svg}"] OK\n'
           "    [POLYLINE 2\n        [-0.5 -0.3 0]\n        [0.5 -0.3 0]\n    ]\n]\n")
    src = tmp_path / "evil.itd"
    src.write_text(itd)
    for out, check, pflags in (("o.eps", _check_ps, ""), ("o.svg", _check_svg, ""), ("o.pdf", _check_pdf, ""),
                               ("p.svg", _check_svg, "-L a4")):
        p = subprocess.run([sys.executable, "-m", "irilike", "illustrate", str(src), "-o",
                            str(tmp_path / out), "--irit2ps", pflags], capture_output=True, text=True,
                           timeout=60)
        assert "Traceback" not in p.stderr
        if p.returncode == 0:
            check((tmp_path / out).read_bytes())
        else:
            assert p.stderr.strip(), "an error needs a message"


def test_plain_drawing_passes_the_checkers(tmp_path, monkeypatch):
    """The checkers accept what irilike writes for an ordinary object (so they test
    something real rather than rejecting everything)."""
    monkeypatch.chdir(tmp_path)
    interp, _, _ = quiet_interp()
    src = OBJ + ('attrib(o, "dash", "[0.02 0.01] 0"); attrib(o, "rgb", "255,0,0");'
                 'illustrate(o, "p.eps", "", "-d"); illustrate(o, "p.svg", "", "");'
                 'illustrate(o, "p.pdf", "-p", "-c -d -p h 0.05"); illustrate(o, "q.svg", "", "-c -L a4");')
    assert run_guarded(interp, src) is None
    pdf = (tmp_path / "p.pdf").read_bytes()
    _check_pdf(pdf)
    assert b"/Ph Do" not in pdf      # compressed: the checker looked inside the stream
    plot = _check_svg((tmp_path / "q.svg").read_bytes())
    assert any(el.get("stroke") == "rgb(255,0,0)" for el in plot.iter())
    ps = (tmp_path / "p.eps").read_bytes()
    _check_ps(ps)
    assert b"setdash" in ps and b"stroke" in ps or b" s\n" in ps
    _check_svg((tmp_path / "p.svg").read_bytes())
