"""Workspace files (.iws): a session's variables, exactly, in one file.

The file is a zip archive: ``workspace.json`` describes each variable's value as
a tree (numbers, strings, lists, attributes, the model's objects slot by slot)
whose arrays are the members ``arrays/<n>.npy``, written by numpy without
pickling.  User functions are kept as their source text.  Reading builds only
the model's own classes from data and hands functions back as text for the
caller to compile, so a workspace never runs code while it is read.

Why not IRIT's .itd: it would come back close but not the same.  It writes each
polygon's own vertices (a shared vertex array comes back unshared), has no place
for the faces' provenance a Boolean keeps (so the next Boolean would mark other
edges internal) and no way to write '"' in a string.
"""
from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ..lang.errors import IritError
from ..model.geom import PolyObj
from ..model.recattrs import RecordAttrs
from ..model.values import UNDEF, IObj, Undefined
from .atomic import atomic_file

FORMAT = "irilike workspace"
VERSION = 1
MANIFEST = "workspace.json"

# the classes a workspace may hold, by name (nothing else is ever built from a file)
_CLASSES: dict[str, type] = {}


def _register() -> None:
    from ..model import geom, values
    for mod in (values, geom):
        for v in vars(mod).values():
            if isinstance(v, type) and issubclass(v, IObj) and v.__module__ == mod.__name__:
                _CLASSES[v.__name__] = v
    _CLASSES["RecordAttrs"] = RecordAttrs


_register()


@dataclass(frozen=True, slots=True)
class FunctionText:
    """A user function as the file holds it: its definition's text and its name."""

    source: str
    name: str = ""


class Unsavable(Exception):
    """A value a workspace cannot hold (the message says what it is)."""


def _slots(cls: type) -> list[str]:
    out: list[str] = []
    for c in reversed(cls.__mro__):
        for s in getattr(c, "__slots__", ()):
            if s not in out and not s.startswith("_") and s != "__weakref__":
                out.append(s)
    return out


def saved_class(t: type) -> type | None:
    """The model class a value of class ``t`` is saved as: ``t`` itself, or a base class
    of it when ``t`` adds only private state (a Boolean result still held by manifold3d,
    geom.booleans.LazySolid, is saved as the PolyObj it stands for); None if neither."""
    if _CLASSES.get(t.__name__) is t:
        return t
    base = next((c for c in t.__mro__[1:] if _CLASSES.get(c.__name__) is c), None)
    return base if base is not None and _slots(base) == _slots(t) else None


class _Encoder:
    def __init__(self) -> None:
        self.arrays: list[np.ndarray] = []

    def enc(self, v: Any) -> Any:
        t = type(v)
        if v is None or t is bool or t is int or t is str:
            return v
        if t is float:
            if v - v != 0.0:
                raise Unsavable("a number that is not finite")
            return v
        if t is list:
            return {"list": [self.enc(x) for x in v]}
        if t is tuple:
            return {"tuple": [self.enc(x) for x in v]}
        if t is dict:
            return {"dict": [[self.enc(k), self.enc(x)] for k, x in v.items()]}
        if isinstance(v, np.ndarray):
            if v.dtype.kind not in "biuf":
                raise Unsavable(f"an array of {v.dtype}")
            self.arrays.append(v)
            return {"array": len(self.arrays) - 1}
        if isinstance(v, np.generic):
            return {"scalar": self.enc(np.asarray(v))}
        if isinstance(v, Undefined):
            return {"undefined": True}
        if getattr(t, "TYPE_NAME", None) == "function":
            src = getattr(v, "source", "")
            if not src:
                raise Unsavable("a function whose source text is not known")
            return {"function": src, "name": str(getattr(v, "name", ""))}
        name = t.__name__
        if _CLASSES.get(name) is not t:
            base = saved_class(t)
            if base is None:
                raise Unsavable(f"a {getattr(t, 'TYPE_NAME', name)}")
            t, name = base, base.__name__
        return {"object": name, "slots": {s: self.enc(getattr(v, s)) for s in _slots(t) if hasattr(v, s)}}


def encode_value(value: Any) -> tuple[Any, list[np.ndarray]]:
    """One value as (its JSON tree, the arrays it refers to); Unsavable if it cannot be."""
    e = _Encoder()
    return e.enc(value), e.arrays


def write_workspace(path: str, variables: list[tuple[str, Any]]) -> tuple[int, list[str]]:
    """Write the (name, value) pairs to ``path`` atomically; returns the file's size and the
    names left out with why (values a workspace cannot hold)."""
    e = _Encoder()
    entries: list[list[Any]] = []
    skipped: list[str] = []
    for name, value in variables:
        mark = len(e.arrays)
        try:
            entries.append([name, e.enc(value)])
        except Unsavable as why:
            del e.arrays[mark:]
            skipped.append(f"{name} ({why})")
    manifest = json.dumps({"format": FORMAT, "version": VERSION, "variables": entries},
                          separators=(",", ":"), allow_nan=False)
    with atomic_file(path) as f:
        with zipfile.ZipFile(f, "w") as z:
            z.writestr(MANIFEST, manifest, compress_type=zipfile.ZIP_DEFLATED)
            for i, a in enumerate(e.arrays):
                buf = io.BytesIO()
                np.save(buf, np.ascontiguousarray(a), allow_pickle=False)
                z.writestr(f"arrays/{i}.npy", buf.getvalue(), compress_type=zipfile.ZIP_STORED)
        size = f.tell()
    return size, skipped


def is_workspace(path: str) -> bool:
    """Whether ``path`` is a workspace file (a zip holding the manifest)."""
    try:
        with zipfile.ZipFile(path) as z:
            return MANIFEST in z.namelist()
    except (OSError, zipfile.BadZipFile):
        return False


class _Decoder:
    def __init__(self, z: zipfile.ZipFile, path: str,
                 function: Callable[[FunctionText], Any]) -> None:
        self.z = z
        self.path = path
        self.function = function
        self.names = set(z.namelist())

    def bad(self, what: str) -> IritError:
        return IritError(f"{self.path} is not a usable workspace file: {what}")

    def array(self, i: Any) -> np.ndarray:
        member = f"arrays/{i}.npy"
        if type(i) is not int or member not in self.names:
            raise self.bad(f"it refers to a missing array {i!r}")
        with self.z.open(member) as fh:
            try:
                a = np.load(io.BytesIO(fh.read()), allow_pickle=False)
            except ValueError as e:
                raise self.bad(f"array {i}: {e}") from None
        if a.dtype.kind not in "biuf":
            raise self.bad(f"array {i} holds {a.dtype}")
        return a

    def dec(self, v: Any) -> Any:
        if v is None or type(v) in (bool, int, float, str):
            return v
        if type(v) is not dict or len(v) not in (1, 2):
            raise self.bad(f"unexpected entry {str(v)[:60]}")
        if "list" in v:
            return [self.dec(x) for x in self._seq(v["list"])]
        if "tuple" in v:
            return tuple(self.dec(x) for x in self._seq(v["tuple"]))
        if "dict" in v:
            out: dict[Any, Any] = {}
            for kv in self._seq(v["dict"]):
                if type(kv) is not list or len(kv) != 2:
                    raise self.bad("a malformed table")
                out[self.dec(kv[0])] = self.dec(kv[1])
            return out
        if "array" in v:
            return self.array(v["array"])
        if "scalar" in v:
            return self.dec(v["scalar"])[()]
        if "undefined" in v:
            return UNDEF
        if "function" in v:
            name = v.get("name", "")
            if type(v["function"]) is not str or type(name) is not str:
                raise self.bad("a function without text")
            return self.function(FunctionText(v["function"], name))
        if "object" in v:
            cls = _CLASSES.get(v["object"]) if type(v["object"]) is str else None
            slots = v.get("slots")
            if cls is None or type(slots) is not dict:
                raise self.bad(f"unknown object kind {str(v['object'])[:40]!r}")
            obj: Any = object.__new__(cls)
            names = _slots(cls)
            for s in names:
                if s not in slots:
                    raise self.bad(f"a {v['object']} without its {s}")
                object.__setattr__(obj, s, self.dec(slots[s]))
            for c in cls.__mro__:  # caches start empty
                for s in getattr(c, "__slots__", ()):
                    if s.startswith("_") and s != "__weakref__":
                        object.__setattr__(obj, s, None)
            _check(obj, self)
            return obj
        raise self.bad(f"unexpected entry {str(v)[:60]}")

    def _seq(self, v: Any) -> list:
        if type(v) is not list:
            raise self.bad("a malformed list")
        return v


def _check(obj: Any, d: _Decoder) -> None:
    """The invariants later code relies on, so a damaged file fails here, by name."""
    if isinstance(obj, IObj):
        if type(obj.attrs) is not dict or not (obj.name is None or type(obj.name) is str):
            raise d.bad("an object with malformed attributes or name")
    if isinstance(obj, PolyObj):
        v, off, ix = obj.verts, obj.offsets, obj.index
        ok = (isinstance(v, np.ndarray) and v.ndim == 2 and v.shape[1] == 3
              and isinstance(off, np.ndarray) and off.ndim == 1 and len(off) >= 1
              and isinstance(ix, np.ndarray) and ix.ndim == 1 and off[0] == 0 and off[-1] == len(ix)
              and bool(np.all(np.diff(off) >= 0)) and (len(ix) == 0 or (ix.min() >= 0 and ix.max() < len(v))))
        if not ok:
            raise d.bad("a polygonal object whose arrays do not agree")


def read_workspace(path: str, function: Callable[[FunctionText], Any]) -> list[tuple[str, Any]]:
    """The (name, value) pairs of a workspace file; ``function`` turns each function's text
    into the value to hold (the caller compiles it).  IritError for anything else."""
    try:
        z = zipfile.ZipFile(path)
    except FileNotFoundError:
        raise IritError(f"no such workspace file '{path}'") from None
    except (OSError, zipfile.BadZipFile) as e:
        raise IritError(f"{path} is not a workspace file ({e})") from None
    with z:
        d = _Decoder(z, path, function)
        if MANIFEST not in d.names:
            raise IritError(f"{path} is not a workspace file (it has no {MANIFEST})")
        try:
            doc = json.loads(z.read(MANIFEST).decode("utf-8"))
        except (ValueError, UnicodeDecodeError) as e:
            raise d.bad(f"its {MANIFEST} is not JSON ({e})") from None
        except RecursionError:
            raise d.bad("nested too deeply") from None
        if type(doc) is not dict or doc.get("format") != FORMAT:
            raise d.bad("it does not say it is one")
        if doc.get("version") != VERSION:
            raise d.bad(f"version {doc.get('version')!r} (this irilike reads version {VERSION})")
        out: list[tuple[str, Any]] = []
        try:
            for entry in d._seq(doc.get("variables")):
                if type(entry) is not list or len(entry) != 2 or type(entry[0]) is not str:
                    raise d.bad("a malformed variable entry")
                out.append((entry[0], d.dec(entry[1])))
        except RecursionError:
            raise d.bad("nested too deeply") from None
        except zipfile.BadZipFile as e:
            raise d.bad(str(e)) from None
    return out
