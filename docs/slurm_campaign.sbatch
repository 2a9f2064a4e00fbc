#!/bin/bash
# A Monte-Carlo campaign on a Slurm cluster with the MPI build of interceptsim
# (docs/scenarios.md, "Scale-out on MPI"). Every rank flies its share of the runs on its own threads; rank 0 alone
# writes OUT/runs.csv, OUT/traces/, OUT/summary.json, OUT/scenario.resolved.yaml — the same
# bytes as one process would write.
#
# Submit from the repository root, which every node must see (a shared file system: all ranks
# read the scenario, vehicle and policy files; rank 0 writes OUT):
#
#   sbatch docs/slurm_campaign.sbatch scenarios/paper_balloon_15ms.yaml out/paper_balloon_15ms 10000
#
# A job that hit its time limit or was requeued continues where it stopped: --resume keeps the
# finished rows of OUT/runs.csv (and starts afresh when OUT has no runs.csv yet).
#
# Size it to the cluster: 4 nodes x 2 ranks x 16 threads here.
#SBATCH --job-name=isim-campaign
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=2
#SBATCH --cpus-per-task=16
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=isim-campaign-%j.log
set -euo pipefail

SCENARIO=${1:?usage: sbatch docs/slurm_campaign.sbatch SCENARIO.yaml OUT_DIR [RUNS_PER_CELL]}
OUT=${2:?usage: sbatch docs/slurm_campaign.sbatch SCENARIO.yaml OUT_DIR [RUNS_PER_CELL]}
RUNS=${3:-}

# Site-specific: make Open MPI's runtime available on the nodes, e.g.
# module load openmpi

args=(batch "$SCENARIO" --out "$OUT" --jobs "$SLURM_CPUS_PER_TASK" --resume)
if [ -n "$RUNS" ]; then args+=(--runs "$RUNS"); fi

# srun starts the ranks through PMIx (interceptsim sees PMIX_RANK and joins MPI). Where srun has
# no PMIx plug-in (`srun --mpi=list`), Open MPI's mpirun reads the allocation itself:
#   mpirun -n "$SLURM_NTASKS" --map-by "slot:PE=$SLURM_CPUS_PER_TASK" build/bin/interceptsim "${args[@]}"
srun --mpi=pmix --cpus-per-task="$SLURM_CPUS_PER_TASK" build/bin/interceptsim "${args[@]}"
