#!/bin/sh
# A single-node Slurm cluster on this machine, for trying and testing sweep.sbatch: munge,
# slurmctld and slurmd from Debian's packages (apt-get install slurm-wlm munge), every file
# under one directory, run as root.
#
#   host-sim/campaigns/slurm/single-node.sh start DIR   # then: export SLURM_CONF=DIR/slurm.conf
#   host-sim/campaigns/slurm/single-node.sh stop DIR
set -eu
cmd=${1:?start or stop}
dir=$(mkdir -p "${2:?state directory}" && cd "$2" && pwd)
case $cmd in
start)
    host=$(hostname -s)
    cpus=$(nproc)
    mkdir -p "$dir/munge" "$dir/spool" "$dir/state" "$dir/log"
    chown munge:munge "$dir/munge"
    # munged wants its directories to be its own and not writable by others.
    runuser -u munge -- /usr/sbin/munged --socket="$dir/munge/munge.socket" \
        --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
        --seed-file="$dir/munge/munged.seed" --key-file=/etc/munge/munge.key
    cat > "$dir/slurm.conf" <<CONF
ClusterName=hostsim
SlurmctldHost=$host
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$dir/slurm.conf"
    /usr/sbin/slurmctld -f "$SLURM_CONF"
    /usr/sbin/slurmd -f "$SLURM_CONF"
    # Wait until the node takes jobs.
    i=0
    until sinfo -h -o %T 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'; do
        i=$((i + 1))
        if [ $i -gt 60 ]; then
            echo "single-node.sh: the node did not come up in 30 s; logs in $dir/log" >&2
            sinfo >&2 || true
            exit 1
        fi
        sleep 0.5
    done
    echo "single-node.sh: up; export SLURM_CONF=$SLURM_CONF"
    ;;
stop)
    for file in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
        [ -f "$file" ] || continue
        pid=$(cat "$file")
        kill "$pid" 2>/dev/null || continue
        # Wait (up to 10 s) until it has gone, so a new cluster can take the ports.
        i=0
        while kill -0 "$pid" 2>/dev/null && [ $i -lt 20 ]; do
            sleep 0.5
            i=$((i + 1))
        done
    done
    ;;
*)
    echo "usage: single-node.sh start|stop DIR" >&2
    exit 2
    ;;
esac
