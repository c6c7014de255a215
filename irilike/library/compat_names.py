"""Names of IRIT functions, so that a script calling one we lack gets
"an IRIT function irilike does not support yet" instead of "undefined"."""
from __future__ import annotations

_IRIT_FUNCTIONS = """
abs acos adapiso adwidth aoffset arc arc360 area asin atan atan2 attrib awidth bbox beep
bfzeros blhermite boolone boolsum box bsp2bzr bzr2bsp cbezier cbspline ccinter ccrvtr cderive
cdivide ceditpt ceval cextremes cfncrvtr chdir cinflect cinterp circle circpoly clntrim cmesh
cmorph cmoments cmultires cnormal coerce color comment compose con2 cone contour convex coord
cpattr cpoly cpolyrgn cppoly crc creparam crefine cregion craise crvlndst crvptdst csurface
ctangent ctlpt cylin cylinsrf cubicpln cnrmlcrv cnvxhull cpinclud cpolyrgn crvkernel dist2ff
divide dstptln dstptpln edge2d edge3d error evaluate exit extrude fforder ffctlpts ffcompat
ffextreme ffgtype ffkntvec ffmatch ffmerge ffmsize ffpttype ffsplit floor fmod free gbox
getattr getline gpolygon gpolyline help homomat hermite iritstate include interact isgeom
iritboolsum irtlist kvopen kvfloat kvperiodic list load logfile lnterp ln log matposdir
mergepoly mrchcube mesh msleep milisleep nil nref nth offset pause pcircle pdomain planeclip
plane point poly power printf prisa pyramid random rmattr rotv2v rotvec rotx roty rotz
rotz2v ruledsrf save scale sderive sdivide seditpt seval sfromcrvs silhouette sinterp sizeof
snoc snormal sin cos tan sqrt exp sphere spheresrf sraise sreparam srefine sregion stangent
strimsrf surfprev surfrev sweepsrf swpsclsrf swpcircsrf symbdiff symbprod symbsum systime
tbezier tbspline tcrvtr tderive teval texture thisobj time torus torussrf trans triangl
trimsrf tseval vector view viewclear viewobj viewstate viewanim varlist zrotv cnvrtcrvtopolygon
cnvrtpolytoptlist getisocurvetubes planesrf cone2srf setname max min sqr normalize interppoint
""".split()

IRIT_FUNCTIONS = frozenset(n.lower() for n in _IRIT_FUNCTIONS)


def is_irit_function(name: str) -> bool:
    return name.lower() in IRIT_FUNCTIONS


def startup_helpers() -> set[str]:
    """Lower-case names of the functions stdlib/init.irs defines (start-up helpers)."""
    import os

    from ..lang import ast
    from ..lang.errors import IritError, Source
    from ..lang.parser import parse
    from .setup import stdlib_dir

    path = os.path.join(stdlib_dir(), "init.irs")
    try:
        with open(path, encoding="utf-8") as f:
            stmts = parse(Source(path, f.read()))
    except (OSError, IritError):
        return set()
    return {s.name.lower() for s in stmts if isinstance(s, ast.Assign) and isinstance(s.value, ast.FuncDef)}


def compat_report(text: str, name: str) -> tuple[str, int]:
    """What a script calls: built-ins we have, its own functions, IRIT's we lack.

    Returns the report text and the number of missing IRIT functions.
    """
    from ..lang import ast
    from ..lang.builtins import REGISTRY
    from ..lang.errors import Source
    from ..lang.parser import parse

    stmts = parse(Source(name, text))
    calls: dict[str, tuple[str, int]] = {}
    defined: set[str] = set()

    def visit(node: ast.Node) -> None:
        if isinstance(node, ast.Call):
            low = node.name.lower()
            if low not in calls:
                calls[low] = (node.name, node.span.line)
            for a in node.args:
                visit(a)
        elif isinstance(node, ast.Assign):
            if isinstance(node.value, ast.FuncDef):
                defined.add(node.name.lower())
            visit(node.value)
        elif isinstance(node, ast.Binary):
            visit(node.left)
            visit(node.right)
        elif isinstance(node, ast.Unary):
            visit(node.operand)
        elif isinstance(node, ast.Seq):
            for n in node.items:
                visit(n)
        elif isinstance(node, ast.FuncDef):
            for n in node.body:
                visit(n)

    for s in stmts:
        visit(s)
    helpers = startup_helpers()
    control = {"for", "if", "while", "free"}
    have, own, missing, unknown = [], [], [], []
    for low, (spelled, line) in sorted(calls.items()):
        if low in control:
            continue
        if low in defined:
            own.append(spelled)
        elif low in REGISTRY or low in helpers:
            have.append(spelled)
        elif low in IRIT_FUNCTIONS:
            missing.append(f"{spelled} (first at line {line})")
        else:
            unknown.append(f"{spelled} (first at line {line})")
    out = [f"{name}: {len(have)} built-ins available, {len(own)} defined by the script, "
           f"{len(missing)} IRIT functions missing, {len(unknown)} unknown names"]
    if missing:
        out.append("missing IRIT functions: " + ", ".join(missing))
    if unknown:
        out.append("unknown (maybe defined by an included file): " + ", ".join(unknown))
    if have:
        out.append("available: " + ", ".join(have))
    return "\n".join(out) + "\n", len(missing)
