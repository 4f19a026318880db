#!/usr/bin/env python3
"""Snakemake 7 cluster-status script for SLURM: prints running, success or failed for the job
id Snakemake got from sbatch --parsable. Asks scontrol first (it knows a job until MinJobAge
after its end, also without accounting), then sacct. A job SLURM killed at its time limit
(TIMEOUT), for lack of memory, or cancelled is failed, so Snakemake reports it and, with
restart-times, resubmits it instead of waiting forever."""
import subprocess
import sys
import time

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED", "REQUEUE_HOLD",
           "REQUEUE_FED", "RESIZING", "SIGNALING", "STAGE_OUT", "STOPPED", "RESV_DEL_HOLD"}
SUCCESS = {"COMPLETED"}


def state_from_scontrol(job):
    try:
        out = subprocess.run(["scontrol", "show", "job", "-o", job], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired):
        return None
    for field in out.split():
        if field.startswith("JobState="):
            return field.split("=", 1)[1]
    return None


def state_from_sacct(job):
    try:
        out = subprocess.run(["sacct", "-j", job, "-X", "-n", "-P", "-o", "State"], capture_output=True, text=True,
                             timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired):
        return None
    states = [line.split()[0] for line in out.splitlines() if line.strip()]
    return states[-1] if states else None   # "CANCELLED by 123" -> CANCELLED


def main():
    job = sys.argv[1].split(";")[0].strip()   # --parsable prints "id" or "id;cluster"
    state = None
    for attempt in range(3):               # the controller may be busy: ask again before giving up
        state = state_from_scontrol(job) or state_from_sacct(job)
        if state:
            break
        time.sleep(2)
    if state is None:
        print("failed")                    # unknown to SLURM: never waiting forever
    elif state in RUNNING:
        print("running")
    elif state in SUCCESS:
        print("success")
    else:                                  # FAILED, TIMEOUT, CANCELLED, OUT_OF_MEMORY, NODE_FAIL, ...
        print("failed")


if __name__ == "__main__":
    main()
