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
