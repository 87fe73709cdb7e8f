#!/usr/bin/env bash
# End-to-end test of a sharded campaign on a real Slurm: a one-node cluster on this
# machine (munged, slurmctld, slurmd, all started here and stopped on exit), a small
# `bearing map` submitted by `bearing campaign slurm` as a 4-task job array plus its
# dependent merge job, and the merged map compared byte for byte with the same map
# run in one process.
#
#   scripts/slurm_e2e.sh            # uses target/release/bearing (cargo build --release)
#   BEARING=/path/to/bearing scripts/slurm_e2e.sh
#
# Installs Debian's slurm-wlm and munge when they are missing (as root). Where the
# daemons cannot be started (not root, no packages, a sandbox that forbids them) it
# says so and exits 0, except under CI (CI set), where that is a failure (exit 1).
# Everything lives in a temporary directory: its own munge key and socket, its own
# slurm.conf (SLURM_CONF) on ports 16817/16818, state, spool and logs; nothing of a
# system Slurm or munge is touched. Prints "PASS: slurm end-to-end" on success.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
BEARING=${BEARING:-$root/target/release/bearing}
if [[ ! -x $BEARING ]]; then
    echo "build first: cargo build --release (or set BEARING)" >&2
    exit 1
fi
BEARING=$(cd "$(dirname "$BEARING")" && pwd)/$(basename "$BEARING")
# Bounded waits: the daemons' start and the jobs' run.
START_S=${SLURM_E2E_START_S:-60}
RUN_S=${SLURM_E2E_RUN_S:-600}

# A run that cannot set up Slurm: a skip, or in CI a failure.
cannot() {
    echo "slurm end-to-end cannot run: $*" >&2
    if [[ -n ${CI:-} ]]; then
        echo "FAIL: CI must run the Slurm end-to-end test (see .ci/run)" >&2
        exit 1
    fi
    echo "SKIP: slurm end-to-end (not in CI)"
    exit 0
}

if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
    if [[ $(id -u) -ne 0 ]]; then
        cannot "slurm-wlm and munge are not installed and this is not root"
    fi
    echo "installing slurm-wlm and munge (Debian packages)"
    apt-get update -qq || cannot "apt-get update failed"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null ||
        cannot "apt-get install slurm-wlm munge failed"
fi
if [[ $(id -u) -ne 0 ]]; then
    cannot "the one-node cluster runs its daemons as root (SlurmUser=root)"
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/bearing-slurm-e2e.XXXXXX")
chmod 700 "$work"
mkdir -p "$work"/{state,spool,munge,run}
started=()

# Stop the daemons this script started (by the pids they wrote), newest first.
stop() {
    local i pidf pid
    for ((i = ${#started[@]} - 1; i >= 0; i--)); do
        pidf=${started[i]}
        if [[ -s $pidf ]]; then
            pid=$(cat "$pidf")
            kill "$pid" 2>/dev/null || true
            for _ in $(seq 50); do
                kill -0 "$pid" 2>/dev/null || break
                sleep 0.1
            done
            kill -9 "$pid" 2>/dev/null || true
        fi
    done
    if [[ -z ${KEEP:-} ]]; then rm -rf "$work"; else echo "kept $work"; fi
}
trap stop EXIT

# Show the daemons' logs when something goes wrong.
logs() {
    for f in "$work"/munged.log "$work"/slurmctld.log "$work"/slurmd.log; do
        [[ -f $f ]] && { echo "--- $f"; tail -n 20 "$f"; }
    done
    return 0
}

# munge: its own key and socket.
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
socket=$work/run/munge.socket
munged --force --key-file="$work/munge/munge.key" --socket="$socket" \
    --pid-file="$work/run/munged.pid" --log-file="$work/munged.log" \
    --seed-file="$work/munge/munged.seed" 2>>"$work/munged.log" ||
    { logs; cannot "munged did not start"; }
started+=("$work/run/munged.pid")

node=e2e
cpus=$(nproc)
cat >"$work/slurm.conf" <<EOF
# One-node cluster of scripts/slurm_e2e.sh: this machine, $cpus CPUs, on localhost.
ClusterName=bearing-e2e
SlurmctldHost=localhost
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
NodeName=$node NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=e2e Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf

slurmctld -f "$SLURM_CONF" 2>>"$work/slurmctld.log" || { logs; cannot "slurmctld did not start"; }
started+=("$work/run/slurmctld.pid")
slurmd -f "$SLURM_CONF" -N "$node" 2>>"$work/slurmd.log" || { logs; cannot "slurmd did not start"; }
started+=("$work/run/slurmd.pid")

up=
for _ in $(seq $((START_S * 2))); do
    state=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
    if [[ $state == idle* || $state == mix* ]]; then
        up=1
        break
    fi
    sleep 0.5
done
[[ -n $up ]] || { logs; cannot "the node did not come up within ${START_S} s (state: ${state:-none})"; }
echo "slurm up: node $node ($cpus CPUs), partition e2e; work dir $work"

# The map: 5 speeds x 4 gap rows, rows with chaotic cells (2500-3500 rpm).
map=(map speed gap --x-from 2500 --x-to 3500 --x-step 250 --y-from 5 --y-to 35 --y-step 10
    --transient-s 0.05)
cd "$work"
"$BEARING" "${map[@]}" --threads 1 --out "$work/whole.csv" 2>/dev/null
"$BEARING" campaign slurm --shards 4 --partition e2e --time 00:10:00 --cpus-per-task 1 \
    --out "$work/camp" -- "$BEARING" "${map[@]}" --out "$work/merged.csv"
said=$(sh "$work/camp/submit.sh")
echo "$said"
read -r array merge < <(sed -E 's/.*job array ([0-9]+).*merge job ([0-9]+).*/\1 \2/' <<<"$said")
[[ -n ${merge:-} ]] || { echo "FAIL: no job ids in: $said" >&2; exit 1; }

done_=
for _ in $(seq $((RUN_S * 2))); do
    if [[ -z $(squeue -h -j "$array,$merge" 2>/dev/null) ]]; then
        done_=1
        break
    fi
    sleep 0.5
done
fail() {
    echo "FAIL: $*" >&2
    scontrol show job "$array" 2>/dev/null | grep -E 'JobId|JobState|ExitCode' >&2 || true
    scontrol show job "$merge" 2>/dev/null | grep -E 'JobId|JobState|ExitCode' >&2 || true
    for f in "$work"/camp/logs/*; do [[ -f $f ]] && { echo "--- $f"; cat "$f"; } >&2; done
    logs >&2
    exit 1
}
[[ -n $done_ ]] || fail "the jobs did not finish within ${RUN_S} s"
mstate=$(scontrol show job "$merge" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1)
[[ $mstate == JobState=COMPLETED ]] || fail "merge job $merge: $mstate"
ntasks=$(ls "$work"/camp/parts/part-*-of-4.json 2>/dev/null | wc -l)
[[ $ntasks -eq 4 ]] || fail "$ntasks parts written, not 4"
cmp "$work/whole.csv" "$work/merged.csv" || fail "the merged map differs from the one-process map"
cmp "$work/whole.json" "$work/merged.json" || fail "the merged provenance differs"
echo "4 array tasks ($array) and the merge ($merge) completed; merged.csv and merged.json \
are byte-identical to the one-process run"
echo "PASS: slurm end-to-end"
