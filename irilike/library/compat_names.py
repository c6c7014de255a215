"""Names of IRIT functions, so that a script calling one we lack gets
"an IRIT function irilike does not support yet" instead of "undefined"
(and likewise for IRIT's predefined constants)."""
from __future__ import annotations

# IRIT built-ins (the function sections of the IRIT user manual) plus a few
# names scripts call that come from its start-up file; lower case, sorted.
_IRIT_FUNCTIONS = """
abs acos adapiso adwidth algsum analyfit animeval antipodal aoffset arc arc360 area asin atan
atan2 attrib attrprop attrvprop awidth bbox beep beltcurve bfzeros blhermite blossom blshermite
boolone boolsum boundary box bsctconcn2 bsctconcon bsctconcyl bsctconln bsctconpl bsctconpt
bsctconspr bsctcylcyl bsctcylpl bsctcylpt bsctcylspr bsctplnln bsctplnpt bsctsprln bsctsprpl
bsctsprpt bsctsprspr bscttrspt bscttrsspr bsp2bzr bzr2bsp calphasector canglemap carclen carea
carngmnt2 carrangmnt cbezier cbiarcs cbisector2d cbisector3d cbspline ccinter ccrvtr ccrvtr1pt
ccrvtreval cderive cdivide ceditpt cenvoff ceval cextremes cfncrvtr chdir ciextreme cinflect
cinteg cinterp circle circpoly clntclose clntcrsr clntexec clntread clntrim clntwrite cmesh
cmoebius cmoments cmorph cmultires cnormal cnrmlcrv cnvrtcrvtopolygon cnvrtpolytoptlist cnvxhull
coerce color comment compose con2 cone cone2srf conicsec contour convex coord cos coveriso
coverpt cpattr cpinclud cpinclude cpoly cpolyrgn cpower cppoly craise crc crc2crvtan creduce
crefine cregion creparam crossec crv2tans crvkernel crvlndst crvptdst crvpttan cspiral csurface
ctangent ctlpt ctrimsrf cubiccrvs cubicpln cviewmap cvisible cylin cylinsrf czeros dist2ff
divide dstlnln dstptln dstptpln duality edge2d edge3d ellipse3pt error evaluate evolute exec
exit exp extrude ffcmpcrv ffcompat ffctlpts ffextreme ffgtype ffkntvec ffmatch ffmerge ffmesh
ffmsize fforder ffpoles ffptdist ffpttype ffsplit fitpmodel fixplgeom fixplnrml floor fmod
fnfree for free function gbox getattr getisocurvetubes getline getname gginter gpointlist
gpolygon gpolyline hausdorff help hermite homomat if iloffset implctrans implcttrans include
insertpoly instance interact interppoint iquery iritboolsum iritstate irtlist isgeom isocline
knotclean knotremove kvfloat kvopen kvperiodic linterp list ln lnterp load loffset log logfile
map3pt2eql matdecomp matdecomp2 matposdir matrecomp max maxedgelen mbezier mbisector mbspline
mderive mdivide mergeplln mergepoly mesh meshsize meval mfrommesh mfrommv milisleep min mmerge
moffset moment mpower mpromote mraise mrchcube mrefine mregion mreparam mreverse mscirc mscone
msleep mssphere mvcontact mvexplicit mvinter mzero nccntrpath ncpcktpath nil normalize nref
nrmlcone nth offset orthotomc pattrib pause pcircle pcrvtr pdecimate pdomain pimprtnc pinterp
plane planeclip planesrf pln3pts pmorph pnormal point polarsil poly polyholes power ppinclude
ppinter ppropftch printer printf printfile prisa procedure projmat pt3bary pthmspr ptlnpln
ptptln ptregister pts2plln pts2plys ptslnln pyramid quadcrvs quadric random raytraps reset
rflctln rflctmat rmattr rotv2v rotvec rotx roty rotz rotz2v rotz2v2 rrinter ruledfit ruledsrf
ruledtv saccess saspctgrph sasympeval save sbezier sbisector sbspline scale scrvtr scrvtreval
sddmmap sderive sdivide seditpt selfinter setcover setname seval sflecnodal sfocal sfromcrvs
sgauss silhouette sin sinterp sintpcrvs sizeof skel2dint smean smerge smesh smoebius smoments
smoothnrml smorph snoc snormal snrmlsrf sparabolc sphere spheresrf splitlst spower sqr sqrt
sradcrvtr sraise srayclip srefine sregion sreparam sreverse srf2tans srf3tans srffform srfkernel
srflndst srfptdst srinter ssinter ssintr2 stangent strimsrf strivar surfprev surfrev surfrev2
surfrevax2 surfrevaxs svisible svolume sweepsrf swpcircsrf swpsclsrf swungasum symbcprod
symbdiff symbdprod symbiprod symbprod symbsum system systime tan tbezier tboolone tboolsum
tbspline tcrvtr tderive tdivide teditpt teval textgeom texture textwarp tfromsrfs thisobj time
tinterp tmorph tnscrcr toffset torus torussrf traise trans trefine tregion treparam triangl
trimsrf trmsrfs tsbezier tsbspline tsderive tseval tsgregory tsnormal tvload tvprev tvrev
tvzrjacob uvpoly varlist vector view viewanim viewclear viewdisc viewexit viewobj viewremove
viewsave viewset viewstate volume while zcollide zrotv
""".split()
# more built-ins of IRIT 11 that its manual does not list (its function table has them)
_IRIT_FUNCTIONS_MORE = """
bfrom2img bfrom3img c2rectrgn cbsp_fit chelix cnc2quad crvdiamtr csine csrfproj cvoronoicell
decompose ffcmpcrvs ffrigidsim idynmem mfrom2img mfrom3img mindist2ff mtrisector munivzero
pktri3crcs pktri6crcs ptscrcr sinteg skelndint sprbisect sshell ssilinfl sumbilic tintpsrfs
uvecsonspr
""".split()
# functions IRIT's own start-up file defines (in its scripting language); ours,
# stdlib/init.irs, defines some of them, and a call to one of the others is a call
# to an IRIT function we lack, not to an unknown name
_IRIT_STARTUP = """
arrow3d bivariate2bezier boxsrf clntanim clntclear clntcloneobj clntdclear clntdisc clnteditcrv
clnteditobj clnteditsrf clntexit clntgetobj clnthigh1 clnthigh2 clntimgsave clntmsave
clntpickcrsr clntpickdone clntpickname clntpickobj clntremove clntstate clntunhigh clntview
cntrintr cnvrtpolytocrv cnvrtpolytotube createbboxbox curvearrowend flatsrf
freealluserdeffuncs freeuserdeffuncs genplgonstopllns genpllnstoplgons genrandomcolor
getctlmeshpts getisocurves gridxy gridxyz makekvmarkers makepolynsides processobjsmaxedgelen
putcrvmarkers rotline rotvec2z rotz2vec setnormalsinobjlist setnormalsinpoly
setnormalsinpolyobj transpgrid transpgridaux transpgridticks univariate2bezier viewcloneobj
vieweditcrv vieweditobj vieweditsrf viewimgsave viewmsave
""".split()

IRIT_FUNCTIONS = frozenset(_IRIT_FUNCTIONS + _IRIT_FUNCTIONS_MORE + _IRIT_STARTUP)

# IRIT's predefined constants and system variables (object types, colours,
# point types, knot-vector and parametrisation kinds, machine ids, ...).
_IRIT_CONSTANTS = """
amiga apollo axes bezier_type black blue bspline_type clients_all col ctlpt_type curve_type cyan
cygwin depth drawctlpt e1 e2 e3 e4 e5 e6 e7 e8 e9 false flat4ply geom_circular geom_const
geom_develop_srf geom_extrusion geom_linear geom_planar geom_ruled_srf geom_spherical
geom_srf_of_rev geom_sweep green hp ibmos2 kv_disc_open kv_float kv_open kv_periodic linux
list_type machine macosx magenta matrix_type model_type msdos multivar_type numeric_type off on
p1 p2 p3 p4 p5 p6 p7 p8 p9 param_centrip param_chord param_nielfol param_uniform pi plane_type
point_type poly_approx_opt poly_approx_tol poly_approx_tri poly_approx_uv poly_merge_coplanar
poly_type power_type prsp_mat red resolution row sgi string_type sun surface_type trimsrf_type
trisrf_type trivar_type true undef_type unix vector_type view_mat white windows yellow
""".split()

IRIT_CONSTANTS = frozenset(_IRIT_CONSTANTS)


def is_irit_function(name: str) -> bool:
    return name.lower() in IRIT_FUNCTIONS


def is_irit_constant(name: str) -> bool:
    return name.lower() in IRIT_CONSTANTS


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
