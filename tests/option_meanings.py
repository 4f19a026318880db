#!/usr/bin/python3
"""One meaning per option name across all tools (issue 29, item 3).

    option_meanings.py [BINDIR]      (default: the repository's bin/)

Runs `BINDIR/TOOL --help` for every executable in BINDIR except unit-tests (and bench-*),
reads each "Options:" section (name, short name, metavariable, description, default in trailing
[brackets]), and for every option name that two or more tools declare compares each pair:
  metavariable  the same metavariable, or both flags;
  default       both have a default or neither does; where both do, of the same type
                (number, word, list, or a rule in words such as "(default: see above)");
  meaning       for the options of MEANINGS below, each description states the table's meaning
                and none states a different one ("relative" for an absolute --tol);
  short name    one short name per long name (-o is --output everywhere).
Prints one line per conflict,
    OPTION: TOOL_A (META_A, default A) vs TOOL_B (META_B, default B): what differs
then "allowed: ..." for each conflict ALLOWED exempts, and last
    N options shared by M tools, K conflicts
Exit status 1 when K > 0 (an allow-list entry that no longer matches the help texts counts),
or when a tool's --help fails or has no options; else 0. Standard library only.
"""
import os
import re
import subprocess
import sys
from itertools import combinations

# Options whose meaning must be identical in every tool, with the words that define it, as
# the help texts say it today. says: every pattern must occur in the description; differs:
# (what it would mean instead, pattern): a description matching one states another meaning.
MEANINGS = {
    # aqs-shear "r < sigma + TOL"; fabric, percolate "contact tolerance beyond contact, in
    # length units"; force-balance "r < (d_i + d_j)/2 + TOL, in length units".
    "--tol": ("contact tolerance: an absolute distance (length units) added to the contact distance",
              [r"\+ TOL|in length units|beyond contact"],
              [("relative", r"\brelative\b|\bfraction\b"),
               ("a factor on the diameters", r"1 \+ TOL|\bx TOL\b|\btimes\b")]),
    # gen-hs "random seed (recorded in the output)"; ls-compress "random seed of the initial velocities".
    "--seed": ("seed of the random number generator", [r"\brandom seed\b"], []),
    # Particle tools "output format: h5md, xyz ... or auto (by extension: ...)"; gofr, fabric,
    # percolate "output format: auto (.json -> json, else csv)"; force-balance "auto: by
    # extension"; freevol "or auto (.h5 -> h5md, ...)". (The extensions are one function,
    # choose_output_format in lib/table.cpp, whatever each help lists.)
    "--format": ("format of the file written to -o; auto: chosen by its extension",
                 [r"\bauto\b", r"output format|by extension|\.\w+ ->"],
                 [("the input's format", r"\binput format\b|\bread\b")]),
    # gofr, fabric, percolate, freevol "frames to use from each file: last or all";
    # force-balance "frames to analyse: last or all".
    "--frames": ("which frames of each input file are used: last or all",
                 [r"\bframes to (use|analyse)\b", r"\blast\b", r"\ball\b"],
                 [("a frame index", r"\bindex\b|0-based")]),
    # dem-friction, dem-compress "Coulomb friction coefficient"; force-balance "at this friction coefficient".
    "--mu": ("Coulomb friction coefficient", [r"\bfriction coefficient\b"],
             [("a friction angle", r"\bangle\b"), ("rolling friction", r"\brolling\b")]),
    # dem-friction, dem-compress "normal damping rate (the paper: 0, 3, 30)".
    "--zeta-n": ("normal damping rate of the contact dashpot", [r"\bnormal damping rate\b"],
                 [("a restitution coefficient or damping ratio", r"restitution|damping ratio")]),
    # dem-friction, dem-compress "time step (default ...; refused above the stability bound)".
    "--dt": ("integration time step, in simulation time", [r"\btime step\b"],
             [("a strain step", r"\bstrain\b")]),
    # dem-friction "duration of the dynamics"; ls-compress "stop at simulation time T" (its
    # clock starts at 0 in every run: a duration too).
    "--time": ("length of the run in simulation time", [r"\bduration\b|\bsimulation time\b"],
               [("wall-clock time", r"\bwall\b|\bseconds\b"), ("a number of steps", r"\bsteps\b")]),
    # dem-friction, dem-compress "time between recorded rows"; aqs-shear (no time in AQS)
    # says "record the time series every K steps": the conflict this table exists to show.
    "--record-every": ("simulation time between recorded rows", [r"\btime between\b"],
                       [("a number of steps", r"\bsteps\b")]),
    # gen-hs "target packing fraction"; ls-compress "stop when the packing fraction reaches PHI".
    "--phi": ("the packing fraction the run makes (a target, not a filter)", [r"\bpacking fraction\b"],
              [("a filter", r"\bonly\b|\bselect|\bfilter")]),
    # aqs-shear "strain step"; dem-friction "affine shear strain step applied before the dynamics".
    "--dgamma": ("affine shear strain step", [r"\bstrain step\b"], [("a strain rate", r"\brate\b")]),
    # aqs-shear "Verlet skin (performance only: ...)"; dem-* "neighbour-list skin (performance only)".
    "--skin": ("neighbour-list skin, performance only", [r"\bskin\b", r"\bperformance only\b"], []),
}

# Conflicts that must stay: (option, tool, tool (in name order), what: metavariable|default|meaning, words of the
# first tool's help, words of the second's, why). The quotes are checked against the help texts:
# an entry whose words are gone (or whose conflict is gone) is itself reported.
# The reasons, one per kind of exemption; the entries below name the pairs they cover.
MU_SEARCH = ("Coulomb friction coefficient (0: frictionless) [1]",
             "find the least friction coefficient that balances (the default)",
             "force-balance without --mu searches for the least mu, so its --mu can have no default; a DEM run needs one")
# aqs-shear's --tol labels only the contact number it monitors along the run (the steady-state
# detector reads it), at the paper's 1e-5; an analysis's tolerance defines its result and is
# chosen per protocol (gofr --find-tol), hence required there (issue 5).
AQS_TOL = "geometric contact tolerance: r < sigma + TOL [1e-5]"
AQS_TOL_WHY = "aqs-shear's --tol only labels the monitored contact number; an analysis's defines its result (issue 5)"
ANALYSIS_TOL = "contact tolerance beyond contact, in length units (required"
ALLOWED = (
    [("--mu", dem, "force-balance", "default") + MU_SEARCH for dem in ("dem-compress", "dem-friction")]
    + [("--tol", "aqs-shear", tool, "default", AQS_TOL, ANALYSIS_TOL, AQS_TOL_WHY)
       for tool in ("fabric", "force-balance", "percolate")]
    + [("--time", "dem-friction", "ls-compress", "default",
        "duration of the dynamics [100]", "a requested limit (--phi, --cycles, --time, --max-collisions)",
        "ls-compress ends when it jams, --time is an optional extra limit; dem-friction's dynamics end only at --time")]
)

OPTION = re.compile(r"^\s{2,}(?:(-\w), )?(--[A-Za-z0-9][\w-]*)(?: ([A-Z][A-Z0-9_]*)(?=\s|$))?\s*(.*)$")
ALIAS = re.compile(r"\s*\(also (--[\w-]+)\)\s*$")
BRACKET = re.compile(r"\s*\[([^\[\]]*)\]\s*$")
WORDS_DEFAULT = re.compile(r"\((default\b[^()]*)\)")
NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


class Opt:
    def __init__(self, tool, name, short, meta, desc):
        self.tool, self.name, self.short, self.meta = tool, name, short, meta
        self.desc = desc
        self.alias = None
        m = ALIAS.search(desc)
        if m:
            self.alias, desc = m.group(1), desc[:m.start()]
        self.default = None  # text, or None
        self.required = "(required)" in desc
        if meta:  # a flag takes no value, so has no default ("in [sigma, 1.1 sigma]" is prose)
            m = BRACKET.search(desc)
            w = WORDS_DEFAULT.search(desc)
            if m:
                self.default = m.group(1)
            elif w:
                self.default = w.group(1)

    def default_type(self):
        d = self.default
        if d is None:
            return None
        if d.startswith("default: ") and "," not in d and " " not in d[9:]:
            d = d[9:]  # "[default: all]" is the word all
        if NUMBER.match(d):
            return "number"
        if re.match(r"^[\w.+-]+(,[\w.+-]+)+$", d):
            return "list"
        if re.match(r"^[\w.+/-]+$", d) or d == "-":
            return "word"
        return "rule in words"

    def show(self):
        meta = self.meta or "flag"
        if self.default is not None:  # "(default as dem-friction's)" shows as "default as dem-friction's"
            return "%s (%s, default %s)" % (self.tool, meta, re.sub(r"^default:? ", "", self.default))
        return "%s (%s, %s)" % (self.tool, meta, "required" if self.required else "no default")


def parse_help(tool, text):
    """The options of one --help text: [Opt], continuation lines joined to their option."""
    opts, inside, last = [], False, None
    for line in text.splitlines():
        if not inside:
            inside = line.strip() == "Options:"
            continue
        if not line.strip() or re.match(r"^[A-Z][\w ]*:$", line):
            break
        m = OPTION.match(line)
        if m:
            last = [m.group(1), m.group(2), m.group(3), m.group(4).strip()]
            opts.append(last)
        elif last is not None:
            last[3] += " " + line.strip()
    out = []
    for short, name, meta, desc in opts:
        o = Opt(tool, name, short, meta, desc)
        out.append(o)
        if o.alias:
            out.append(Opt(tool, o.alias, None, meta, desc))
    return out


def reading(name, opt):
    """How opt's description reads against MEANINGS[name]: None (the table's meaning), or what
    it says instead."""
    meaning, says, differs = MEANINGS[name]
    for what, pattern in differs:
        m = re.search(pattern, opt.desc)
        if m:
            return "says '%s' (%s)" % (m.group(0), what)
    missing = [p for p in says if not re.search(p, opt.desc)]
    if missing:
        return "does not say it (no /%s/)" % missing[0]
    return None


def differences(a, b):
    """[(what, text)] of the pair a, b (the same option name in two tools)."""
    out = []
    if a.meta != b.meta:
        out.append(("metavariable", "metavariable %s vs %s" % (a.meta or "none (flag)", b.meta or "none (flag)")))
    ta, tb = a.default_type(), b.default_type()
    if (ta is None) != (tb is None):
        out.append(("default", "a default in one, none in the other"))
    elif ta != tb:
        out.append(("default", "default of type %s vs %s" % (ta, tb)))
    if a.short != b.short:
        out.append(("short name", "short name %s vs %s" % (a.short or "none", b.short or "none")))
    if a.name in MEANINGS:
        ra, rb = reading(a.name, a), reading(b.name, b)
        if ra or rb:
            meaning = MEANINGS[a.name][0]
            out.append(("meaning", "meaning (%s): %s %s, %s %s" % (
                meaning, a.tool, ra or "says it", b.tool, rb or "says it")))
    return out


def main():
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    bindir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(repo, "bin")
    tools = sorted(t for t in os.listdir(bindir)
                   if t != "unit-tests" and not t.startswith("bench-")
                   and os.path.isfile(os.path.join(bindir, t)) and os.access(os.path.join(bindir, t), os.X_OK))
    failed, helps, by_name = False, {}, {}
    for tool in tools:
        try:
            p = subprocess.run([os.path.join(bindir, tool), "--help"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, universal_newlines=True, timeout=30)
        except (subprocess.TimeoutExpired, OSError) as e:
            print("%s: --help could not run: %s" % (tool, e))
            failed = True
            continue
        opts = parse_help(tool, p.stdout)
        if p.returncode != 0 or not opts:
            print("%s: --help exited %d with %d options parsed" % (tool, p.returncode, len(opts)))
            failed = True
            continue
        helps[tool] = " ".join(p.stdout.split())
        for o in opts:
            by_name.setdefault(o.name, {})[tool] = o
    shared = {n: t for n, t in by_name.items() if len(t) >= 2}
    # One short name means one long name too (-o is --output in every tool).
    shorts = {}
    for n, t in by_name.items():
        for o in t.values():
            if o.short:
                shorts.setdefault(o.short, {}).setdefault(n, o)
    allowed = {(n, a, b, what): (qa, qb, why) for n, a, b, what, qa, qb, why in ALLOWED}
    used, conflicts, exempt = set(), [], []
    for name in sorted(shared):
        for a, b in combinations(sorted(shared[name]), 2):
            oa, ob = shared[name][a], shared[name][b]
            kept = []
            for what, text in differences(oa, ob):
                key = (name, a, b, what)
                if key in allowed:
                    used.add(key)
                    exempt.append("allowed: %s: %s vs %s: %s: %s" % (name, oa.show(), ob.show(), text, allowed[key][2]))
                else:
                    kept.append(text)
            if kept:
                conflicts.append("%s: %s vs %s: %s" % (name, oa.show(), ob.show(), "; ".join(kept)))
    for short in sorted(shorts):
        if len(shorts[short]) > 1:
            (n1, o1), (n2, o2) = sorted(shorts[short].items())[:2]
            conflicts.append("%s: %s (%s) vs %s (%s): one short name for two options" % (short, o1.tool, n1, o2.tool, n2))
    # An entry stays only while it exempts something and its quotes are still in the help texts.
    for key, (qa, qb, why) in sorted(allowed.items()):
        name, a, b, what = key
        if a not in helps or b not in helps:
            continue  # not these tools (a test's bin directory)
        gone = [(t, q) for t, q in ((a, qa), (b, qb)) if q not in helps[t]]
        if gone:
            conflicts.append("%s: %s vs %s: allow-list entry (%s) quotes words no longer in %s --help: '%s'"
                             % (name, a, b, what, gone[0][0], gone[0][1]))
        elif key not in used:
            conflicts.append("%s: %s vs %s: allow-list entry (%s) exempts nothing: remove it" % (name, a, b, what))
    for line in conflicts + exempt:
        print(line)
    print("%d options shared by %d tools, %d conflicts" % (len(shared), len(helps), len(conflicts)))
    return 1 if conflicts or failed else 0


if __name__ == "__main__":
    sys.exit(main())
