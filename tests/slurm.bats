#!/usr/bin/env bats
# A real SLURM run: a one-node cluster on this machine (munged, slurmctld, slurmd started
# here with a generated slurm.conf in a temp dir, stopped at the end), the study's tiny config
# through profiles/slurm (sbatch, status.py, scancel), and a job killed at its time limit
# reported as failed and rerun. Skips only when slurm-wlm or munge are not installed.
bats_require_minimum_version 1.5.0

setup_file() {
  load helpers
  for c in munged slurmctld slurmd sbatch scontrol scancel; do
    command -v $c >/dev/null || PATH=$PATH:/usr/sbin command -v $c >/dev/null ||
      skip "slurm-wlm and munge are not installed (apt-get install slurm-wlm munge)"
  done
  command -v /usr/bin/snakemake >/dev/null || skip "snakemake not installed"
  export C="$BATS_FILE_TMPDIR/cluster"
  mkdir -p "$C"/{munge,state,spool,log}
  head -c 1024 /dev/urandom > "$C/munge/munge.key"
  chmod 400 "$C/munge/munge.key"
  /usr/sbin/munged --key-file="$C/munge/munge.key" --socket="$C/munge/munge.socket" \
    --pid-file="$C/munge/munged.pid" --log-file="$C/log/munged.log" --seed-file="$C/munge/seed" -f
  local host port=$((20000 + RANDOM % 20000))
  host=$(hostname -s)
  cat > "$C/slurm.conf" <<CONF
ClusterName=sjtest
SlurmctldHost=$host
AuthType=auth/munge
AuthInfo=socket=$C/munge/munge.socket
CredType=cred/munge
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$C/state
SlurmdSpoolDir=$C/spool
SlurmctldPidFile=$C/slurmctld.pid
SlurmdPidFile=$C/slurmd.pid
SlurmctldLogFile=$C/log/slurmctld.log
SlurmdLogFile=$C/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=600
KillWait=5
OverTimeLimit=0
MpiDefault=none
NodeName=$host CPUs=2 RealMemory=2000 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$C/slurm.conf"
  /usr/sbin/slurmctld -c
  /usr/sbin/slurmd
  for k in $(seq 30); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 1; done
  sinfo -h -o %T | grep -q idle || { cat "$C"/log/*.log >&3; false; }
}

teardown_file() {
  [[ -n ${C:-} && -d $C ]] || return 0
  scancel --user="$(id -un)" 2>/dev/null || true
  # Stop exactly the daemons started above, by their pid files.
  for p in "$C/slurmd.pid" "$C/slurmctld.pid" "$C/munge/munged.pid"; do
    [[ -s $p ]] && kill "$(cat "$p")" 2>/dev/null || true
  done
  for p in "$C/slurmd.pid" "$C/slurmctld.pid" "$C/munge/munged.pid"; do
    for k in $(seq 20); do [[ -s $p ]] && kill -0 "$(cat "$p")" 2>/dev/null || break; sleep 0.5; done
  done
}

setup() {
  load helpers
  W="$BATS_TEST_TMPDIR/w"
  mkdir -p "$W"
  cp -r "$REPO/Snakefile" "$REPO/rules" "$REPO/config" "$REPO/scripts" "$REPO/report" "$REPO/profiles" "$W/"
  ln -s "$REPO/bin" "$W/bin"
  cd "$W"
}

@test "slurm: the tiny config's states through profiles/slurm (sbatch jobs, status.py, a local rule)" {
  run -0 timeout 120 /usr/bin/snakemake --profile profiles/slurm --configfile config/test.yaml \
    --latency-wait 5 --jobs 4 results/fluid/n~64/phi~0.30/seed~1.xyz results/fluid/n~64/phi~0.45/seed~2.xyz
  # the MC states went through sbatch (one SLURM log each), the export was a local rule
  [[ $(ls logs/slurm/*.out | wc -l) -eq 2 ]]
  [[ $output == *"Submitted job"*"with external jobid"* ]]
  run -0 scontrol show job -o
  [[ $(grep -c "JobName=sj-fluid .*JobState=COMPLETED" <<< "$output") -eq 2 ]]
  [[ $output != *"JobName=sj-export_xyz"* ]]   # localrules: not queued
  run -0 $PY -c "
import ase.io, numpy as np
for phi, name in [(0.30, 'phi~0.30/seed~1'), (0.45, 'phi~0.45/seed~2')]:
    a = ase.io.read('results/fluid/n~64/%s.xyz' % name)
    assert len(a) == 64 and abs(64 * np.pi / 6 / a.cell.volume - phi) < 1e-12
print('ok')"
  assert_output ok
}

@test "slurm: a job killed at its time limit is reported failed by status.py and rerun" {
  # A rule that outlives its 1-minute limit on the first attempt and is quick on the second.
  cat > Snakefile <<'SMK'
rule slow_once:
    output: "done.txt"
    resources: runtime=1, mem_mb=100
    shell: "if [ -e first-attempt ]; then echo ok > {output}; else touch first-attempt; sleep 300; fi"
SMK
  run -0 timeout 170 /usr/bin/snakemake --profile profiles/slurm --latency-wait 5 --jobs 1 done.txt
  [[ -s done.txt ]]
  [[ $output == *"Error executing rule slow_once"* ]]
  [[ $output == *"Trying to restart job"* ]]
  run -0 scontrol show job -o
  [[ $output == *"JobName=sj-slow_once"*"JobState=TIMEOUT"* && $output == *"JobName=sj-slow_once"*"JobState=COMPLETED"* ]]
}
