#!/usr/bin/python3
"""What a failed study is missing, and why: the failed jobs of a Snakemake log, each with the
output it did not make and the one-line error of its tool (the last "TOOL: error: ..." line of
the job's log), printed and written as a Markdown table. Called by the Snakefile's `onerror`;
also usable alone:

    scripts/failure_report.py .snakemake/log/2026-...snakemake.log [results/failures.md]
"""
import os
import re
import sys


def failed_jobs(snakemake_log):
    """[(rule, outputs, logs)] of every "Error in rule" block of a Snakemake log."""
    jobs, cur = [], None
    with open(snakemake_log, errors="replace") as f:
        for line in f:
            m = re.match(r"Error in rule (\S+):", line)
            if m:
                cur = {"rule": m.group(1), "output": "", "log": ""}
                jobs.append(cur)
                continue
            if cur is None:
                continue
            if not line.strip():
                cur = None
                continue
            m = re.match(r"\s+(output|log): (.*)", line)
            if m:
                cur[m.group(1)] = m.group(2).split(" (check log")[0].strip()
    return jobs


def tool_error(log_paths):
    """The last 'TOOL: error: ...' line of the job's logs, else their last non-JSON line."""
    last = ""
    for path in log_paths.split(", "):
        if not path or not os.path.exists(path):
            continue
        with open(path, errors="replace") as f:
            lines = [l.rstrip("\n") for l in f if l.strip()]
        errors = [l for l in lines if re.match(r"[\w.-]+: error: ", l)]
        plain = [l for l in lines if not l.lstrip().startswith("{")]
        last = (errors or plain or lines or [""])[-1]
    return last


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    jobs = failed_jobs(argv[1])
    if not jobs:
        return 0
    rows = [(j["rule"], j["output"], j["log"], tool_error(j["log"])) for j in jobs]
    print("\nshearjam: %d job(s) failed; missing analyses:" % len(rows), file=sys.stderr)
    for rule, output, log, error in rows:
        print("  %s -> %s\n      %s\n      (log: %s)" % (rule, output or "?", error or "no error line", log or "none"),
              file=sys.stderr)
    if len(argv) > 2:
        os.makedirs(os.path.dirname(argv[2]) or ".", exist_ok=True)
        with open(argv[2], "w") as f:
            f.write("# Failed jobs of the last run\n\n| rule | missing output | error | log |\n|---|---|---|---|\n")
            for rule, output, log, error in rows:
                f.write("| %s |\n" % " | ".join(c.replace("|", "\\|") for c in (rule, output, error, log)))
        print("  (also in %s)" % argv[2], file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
