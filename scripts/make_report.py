#!/usr/bin/python3
"""A self-contained HTML report of a study run, built offline: every figure (PNG embedded,
PDF linked) with its caption from report/*.rst, Table I, the grid table, the summary (our
Table I against the paper's in standard errors, the per-rule benchmarks, the cost of
config/paper.yaml) and the run's configuration and provenance.

Why not only `snakemake --report`: Debian's Snakemake 7.21 downloads React, Vega, Tailwind
and licence texts while building its report, so it fails on an offline node. This one needs
the Python standard library and docutils (a Snakemake dependency) only. `snakemake --report`
still works where there is network; the `report:` directives of the rules feed it.
"""
import base64
import csv
import html
import os
import re
import subprocess
import sys

import yaml
import sjio


def rst_to_html(text, config=None):
    """Captions are reStructuredText with Jinja fields (as for snakemake --report), filled in
    from the run's config."""
    try:
        import jinja2
        text = jinja2.Template(text).render(snakemake=type("S", (), {"config": config or {}}))
    except ImportError:
        text = re.sub(r"\{\{.*?\}\}", "?", text, flags=re.S)
    try:
        from docutils.core import publish_parts
        return publish_parts(text, writer_name="html", settings_overrides={"report_level": 5})["fragment"]
    except ImportError:
        return "<p>%s</p>" % html.escape(text)


def inline_md(s):
    s = html.escape(s)
    s = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", s)
    return re.sub(r"`(.+?)`", r"<code>\1</code>", s)


def md_to_html(text):
    """The Markdown our scripts write: headings, pipe tables, paragraphs, bold, code."""
    out, para, table = [], [], []

    def flush():
        if para:
            out.append("<p>%s</p>" % inline_md(" ".join(para)))
            para.clear()
        if table:
            rows = [r for r in table if not re.match(r"^\|[-:| ]+\|$", r)]
            cells = [[c.strip() for c in r.strip().strip("|").split("|")] for r in rows]
            body = "".join("<tr>%s</tr>" % "".join("<%s>%s</%s>" % (t, inline_md(c), t) for c in row)
                           for i, row in enumerate(cells) for t in ["th" if i == 0 else "td"])
            out.append("<table>%s</table>" % body)
            table.clear()

    for line in text.splitlines():
        if line.startswith("|"):
            if para:
                flush()
            table.append(line)
            continue
        if table:
            flush()
        m = re.match(r"^(#+)\s+(.*)", line)
        if m:
            flush()
            k = min(len(m.group(1)) + 2, 6)   # below the page's <h1> and its section <h2>
            out.append("<h%d>%s</h%d>" % (k, inline_md(m.group(2)), k))
        elif not line.strip():
            flush()
        else:
            para.append(line.strip())
    flush()
    return "\n".join(out)


def fmt_cell(v):
    try:
        x = float(v)
    except ValueError:
        return html.escape(v)
    if v.lstrip("-").isdigit():
        return v
    return "%.4g" % x


def csv_to_html(path, verbatim=("n", "phi", "dgamma", "mu", "damping", "configurations")):
    """Measured columns to 4 significant digits; the grid's key columns as spelled in paths."""
    rows = list(csv.reader(l for l in open(path) if not l.startswith("#")))
    if not rows:
        return "<p>(empty)</p>"
    head = "<tr>%s</tr>" % "".join("<th>%s</th>" % html.escape(c) for c in rows[0])
    keep = [c in verbatim for c in rows[0]]
    body = "".join("<tr>%s</tr>" % "".join("<td>%s</td>" % (html.escape(c) if k else fmt_cell(c))
                                           for c, k in zip(r, keep)) for r in rows[1:])
    return "<table>%s%s</table>" % (head, body)


def provenance(root):
    def run(*cmd):
        try:
            return subprocess.run(cmd, cwd=root, capture_output=True, text=True, timeout=10).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    commit = run("git", "rev-parse", "--short", "HEAD") or "(not a git checkout)"
    dirty = " (with uncommitted changes)" if run("git", "status", "--porcelain", "--untracked-files=no") else ""
    tool = run(os.path.join(root, "bin", "aqs-shear"), "--version")
    return commit + dirty, tool


STYLE = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}
th{background:#eee}figure{margin:2em 0;border-top:1px solid #ccc;padding-top:1em}img{max-width:100%}
pre{background:#f6f6f6;padding:1em;overflow-x:auto;font-size:85%}nav a{margin-right:1em}"""


def build(figures, captions, table1_md, grid_csv, summary_md, config, output, root="."):
    commit, tool = provenance(root)
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>shearjam study report</title>",
             "<style>%s</style></head><body>" % STYLE, "<h1>shearjam study report</h1>"]
    n, seeds = config["initial_states"]["n"], config["initial_states"]["seeds"]
    parts.append("<p>N = %d, %d seeds per density; commit %s; %s. Offline report "
                 "(<code>scripts/make_report.py</code>); the figures' PDFs are beside this file in "
                 "<code>figures/</code>.</p>" % (n, seeds, html.escape(commit), html.escape(tool or "tools not found")))
    parts.append("<nav><a href='#figures'>Figures</a><a href='#table1'>Table I</a><a href='#grid'>Grid</a>"
                 "<a href='#summary'>Summary, benchmarks, cost</a><a href='#config'>Configuration</a></nav>")
    wf = os.path.join(root, "report", "workflow.rst")
    if os.path.exists(wf):
        parts.append(rst_to_html(open(wf).read(), config))
    parts.append("<h2 id='figures'>Figures</h2>")
    for png in figures:
        name = os.path.splitext(os.path.basename(png))[0]
        data = base64.b64encode(open(png, "rb").read()).decode()
        cap = captions.get(name)
        cap_html = rst_to_html(open(cap).read()) if cap and os.path.exists(cap) else ""
        pdf = os.path.splitext(png)[0] + ".pdf"
        rel = os.path.relpath(pdf, os.path.dirname(output))
        link = " <a href='%s'>PDF</a>" % html.escape(rel) if os.path.exists(pdf) else ""
        parts.append("<figure id='%s'><figcaption><b>%s</b>%s%s</figcaption><img src='data:image/png;base64,%s' "
                     "alt='%s'></figure>" % (name, name, link, cap_html, data, name))
    parts.append("<h2 id='table1'>Table I</h2>" + md_to_html(open(table1_md).read()))
    parts.append("<h2 id='grid'>Grid table</h2>")
    cap = os.path.join(root, "report", "grid.rst")
    if os.path.exists(cap):
        parts.append(rst_to_html(open(cap).read()))
    parts.append(csv_to_html(grid_csv))
    parts.append("<h2 id='summary'>Summary</h2>" + md_to_html(open(summary_md).read()))
    parts.append("<h2 id='config'>Configuration</h2><pre>%s</pre>" % html.escape(yaml.safe_dump(dict(config), sort_keys=False)))
    parts.append("</body></html>")
    tmp = output + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(parts))
    os.replace(tmp, output)


if "snakemake" in globals():
    sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file
    figs = list(snakemake.input.figures)
    caps = {os.path.splitext(os.path.basename(f))[0]: os.path.join("report", os.path.splitext(os.path.basename(f))[0] + ".rst")
            for f in figs}
    build(figs, caps, snakemake.input.table1, snakemake.input.grid, snakemake.input.summary,
          snakemake.config, snakemake.output[0])
elif __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", default="results")
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("-o", "--output", default="results/report-offline.html")
    a = ap.parse_args()
    import glob
    figs = sorted(glob.glob(os.path.join(a.results, "figures", "*.png"))) + \
        sorted(glob.glob(os.path.join(a.results, "eos", "*.png")))
    caps = {os.path.splitext(os.path.basename(f))[0]: os.path.join("report", os.path.splitext(os.path.basename(f))[0] + ".rst")
            for f in figs}
    try:
        build(figs, caps, os.path.join(a.results, "table1.md"), os.path.join(a.results, "grid.csv"),
              os.path.join(a.results, "summary.md"), yaml.safe_load(open(a.config)), a.output)
    except OSError as e:
        sys.exit("make_report: error: %s" % e)
