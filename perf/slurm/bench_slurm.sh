#!/usr/bin/env bash
# 8 simulator sessions tracked twice on this machine: one `gazeflow batch -j 2` process, then
# a 4-task `gazeflow slurm` array (2 sessions a task, 1 CPU a task) on a one-node Slurm started
# here (munged + slurmctld + slurmd, as tests/host/run/slurm_cluster.h does; root only).
# Prints JSON: wall time and aggregate fps of each, and the scheduler's overhead.
#
#   perf/slurm/bench_slurm.sh [--seconds S] [--out FILE]   (default 3 s a session; FILE: also
#                                                          write the JSON there)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
gazeflow=$root/build/gazeflow
seconds=3
out=
while [ $# -gt 0 ]; do
  case $1 in
    --seconds) seconds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench_slurm.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ "$(id -u)" -eq 0 ] || { echo "bench_slurm.sh: slurmd runs as root only" >&2; exit 1; }
work=$(mktemp -d /tmp/gzbench-slurm.XXXXXX)
cleanup() {
  SLURM_CONF=$work/slurm.conf scontrol shutdown >/dev/null 2>&1 || true
  sleep 1
  for p in slurmd slurmctld munged; do [ -f "$work/$p.pid" ] && kill "$(cat "$work/$p.pid")" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

for i in 1 2 3 4 5 6 7 8; do
  "$gazeflow" synth --scenario driving --seconds "$seconds" --seed "$i" --out "$work/in/s$i" >/dev/null
done
echo "s*" > "$work/in/sessions.txt"
frames=$(( $(ls "$work"/in/s*/right | grep -c png) ))

t0=$(date +%s.%N)
"$gazeflow" batch --manifest "$work/in/sessions.txt" -o "$work/batch" -j 2 --backend cpu >/dev/null 2>&1
t1=$(date +%s.%N)

head -c 1024 /dev/urandom > "$work/munge.key"; chmod 400 "$work/munge.key"
munged -f --key-file="$work/munge.key" -S "$work/munge.sock" --log-file="$work/munged.log" \
  --pid-file="$work/munged.pid" --seed-file="$work/munged.seed"
port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
cat > "$work/slurm.conf" <<CONF
ClusterName=gazeflowbench
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$(port)
SlurmdPort=$(port)
AuthType=auth/munge
AuthInfo=socket=$work/munge.sock
CredType=cred/munge
StateSaveLocation=$work
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
mkdir -p "$work/spool"
slurmctld -i -f "$SLURM_CONF"; slurmd -N localhost -f "$SLURM_CONF"
for _ in $(seq 300); do [ "$(sinfo -h -o %t)" = idle ] && break; sleep 0.1; done

t2=$(date +%s.%N)
job=$("$gazeflow" slurm --manifest "$work/in/sessions.txt" -o "$work/slurm" --sessions-per-task 2 \
      --cpus-per-task 1 --backend cpu --submit 2>/dev/null)
while [ -n "$(squeue -h -j "$job" -o %i 2>/dev/null)" ]; do sleep 0.2; done
t3=$(date +%s.%N)
"$gazeflow" slurm --collect "$work/slurm" >/dev/null 2>&1 || { echo "bench_slurm.sh: the array did not finish every session" >&2; exit 1; }
tracked=$(python3 -c "import json; print(sum(json.load(open('$work/slurm/slurm/batch-%d.json' % i))['sessions'][j]['wall_s'] for i in range(4) for j in range(2)))")

json=$(python3 - "$t0" "$t1" "$t2" "$t3" "$frames" "$tracked" "$(nproc)" <<'PY'
import json, sys
t0, t1, t2, t3, frames, tracked, cores = map(float, sys.argv[1:])
b, s = t1 - t0, t3 - t2
print(json.dumps({
  "what": "8 simulator sessions: one gazeflow batch -j 2 vs a 4-task gazeflow slurm array "
          "(2 sessions a task, 1 CPU a task) on a one-node Slurm on the same machine",
  "cores": int(cores), "frames": int(frames),
  "batch": {"wall_s": round(b, 2), "fps_aggregate": round(frames / b, 2)},
  "slurm": {"wall_s": round(s, 2), "fps_aggregate": round(frames / s, 2),
            "tracking_s_summed_over_sessions": round(tracked, 2)},
  "slurm_vs_batch_wall_ratio": round(s / b, 3),
  "scheduler_overhead_s": round(s - b, 2)}, indent=2))
PY
)
echo "$json"
if [ -n "$out" ]; then echo "$json" > "$out.tmp.$$" && mv "$out.tmp.$$" "$out"; fi
