#!/usr/bin/python3
"""Every option name a tool looks up is one it declares (issue 14: a misspelt lookup such as
cli.real("tl") would otherwise show only as an internal error when that line runs).

    option_names.py [REPO]

Reads the sources, runs nothing. For each tools/X.cpp:
  declared  the Cli built-ins, .option/.flag/.physics_option/.physics_flag/.alias names,
            output_options() (output, format), input_options() (allow-incomplete), and
            what the lib/ functions the tool calls declare (dem_model_options);
  looked up the literal names in cli.str/real/integer/has/on("NAME") and
            positive_real/positive_integer(cli, "NAME") in the tool, plus those looked up by
            every lib/ function the tool calls (read_input: allow-incomplete, contact_tolerance:
            tol, aqs_run_settings: the aqs-shear options it reads from the recorded values, ...).
Prints one line per name looked up but not declared ("TOOL: --NAME looked up at FILE:LINE,
never declared") and exits 1 if there is any; else one line with the counts, exit 0.
"""
import os
import re
import sys

BUILTINS = {"help", "version", "log-format", "progress", "no-progress", "reproducible"}
DECLARE = re.compile(r'\.(?:option|flag|physics_option|physics_flag|alias)\(\s*"([^"]+)"')
# Lookups by a Cli (tools and lib/cli.cpp) and, in lib/, of a tool's recorded option values
# (aqs_run.cpp reads the effective options of the run chain by name).
LOOKUP = re.compile(r'\bcli\.(?:str|real|integer|has|on)\(\s*"([^"]+)"\)'
                    r'|\bpositive_(?:real|integer)\(\s*cli\s*,\s*"([^"]+)"\)')
LIB_LOOKUP = re.compile(LOOKUP.pattern +
                        r'|\b(?:real|integer)\(\s*"([^"]+)"\)'
                        r'|\bvalue_(?:real|integer|text)\(\s*values\s*,\s*"([^"]+)"\)'
                        r'|\bvalues\.at\(\s*"([^"]+)"\)')
# A function definition at the start of a line: "type name(...) ... {" (class members too).
DEFINITION = re.compile(r'^[A-Za-z][\w:<>,&* ]*?\b(\w+)\s*\([^;{]*\)\s*(?:const\s*)?\{', re.M)


def line_of(text, pos):
    return text.count("\n", 0, pos) + 1


def names(pattern, text):
    for m in pattern.finditer(text):
        yield next(g for g in m.groups() if g), m.start()


def function_bodies(text):
    """(name, start, end) of each top-level function body, by brace matching."""
    for m in DEFINITION.finditer(text):
        depth, k = 0, m.end() - 1
        while k < len(text):
            depth += {"{": 1, "}": -1}.get(text[k], 0)
            if depth == 0:
                break
            k += 1
        yield m.group(1), m.start(), k


def lib_lookups(repo):
    """Function name -> [(option name, file, line)] for lib/ functions that look options up,
    themselves or through other lib/ functions they call (read_input -> refuse_incomplete)."""
    found, bodies = {}, {}
    lib = os.path.join(repo, "lib")
    for f in sorted(os.listdir(lib)):
        if not f.endswith(".cpp"):
            continue
        text = open(os.path.join(lib, f)).read()
        for fn, start, end in function_bodies(text):
            bodies[fn] = bodies.get(fn, "") + text[start:end]
            for name, pos in names(LIB_LOOKUP, text[start:end]):
                found.setdefault(fn, []).append((name, "lib/" + f, line_of(text, start + pos)))
    # Parse helpers take the name from the caller (checked at the call), and Run's built-ins
    # are declared by every Cli.
    for generic in ("positive_real", "positive_integer", "value_real", "value_integer", "value_text", "Run"):
        found.pop(generic, None)
    changed = True
    while changed:
        changed = False
        for fn, body in bodies.items():
            for callee in list(found):
                if callee != fn and re.search(r"\b%s\s*\(" % re.escape(callee), body):
                    for use in found[callee]:
                        if use not in found.setdefault(fn, []):
                            found[fn].append(use)
                            changed = True
    return found


def lib_declarations(repo):
    """Function name -> option names it declares, for lib/ functions that declare options on the
    Cli they are given (dem_model_options: the contact-model options of both DEM tools)."""
    found = {}
    lib = os.path.join(repo, "lib")
    for f in sorted(os.listdir(lib)):
        if f.endswith(".cpp"):
            text = open(os.path.join(lib, f)).read()
            for fn, start, end in function_bodies(text):
                declared = {n for n, _ in names(DECLARE, text[start:end])}
                if declared:
                    found.setdefault(fn, set()).update(declared)
    return found


def main():
    repo = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    helpers = lib_lookups(repo)
    declaring = lib_declarations(repo)
    tools_dir = os.path.join(repo, "tools")
    problems, checked, tools = [], 0, 0
    for f in sorted(os.listdir(tools_dir)):
        if not f.endswith(".cpp"):
            continue
        tools += 1
        tool = f[:-4]
        text = open(os.path.join(tools_dir, f)).read()
        declared = set(BUILTINS) | {n for n, _ in names(DECLARE, text)}
        if "output_options()" in text:
            declared |= {"output", "format"}
        if "input_options()" in text:
            declared |= {"allow-incomplete"}
        for fn, decl in declaring.items():
            if re.search(r"\b%s\s*\(" % re.escape(fn), text):
                declared |= decl
        wanted = [(n, "tools/" + f, line_of(text, p)) for n, p in names(LOOKUP, text)]
        for fn, uses in helpers.items():
            if re.search(r"\b%s\s*\(" % re.escape(fn), text):
                wanted += uses
        for name, where, line in wanted:
            checked += 1
            if name not in declared:
                problems.append("%s: --%s looked up at %s:%d, never declared" % (tool, name, where, line))
    for p in problems:
        print(p)
    if problems:
        return 1
    print("%d option lookups in %d tools, every one declared" % (checked, tools))
    return 0


if __name__ == "__main__":
    sys.exit(main())
