#!/bin/bash
# A Monte Carlo campaign as a Slurm job array (docs/montecarlo.md, "Job arrays"): one array task
# per shard of a plan made by `kosmodyn montecarlo plan SCENARIO --shards S --out PLAN`.
#   PLAN=/scratch/fig5 sbatch --array=0-$((S-1)) montecarlo_array.sbatch
#   kosmodyn montecarlo merge /scratch/fig5          # when the array has finished
# A task that is requeued or run twice resumes its shard and does only what is missing.
#SBATCH --job-name=kosmodyn-mc
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
: "${PLAN:?set PLAN to the plan folder}"
KOSMODYN=${KOSMODYN:-kosmodyn}
exec "$KOSMODYN" montecarlo shard "$PLAN" --index "$SLURM_ARRAY_TASK_ID" --threads "${SLURM_CPUS_PER_TASK:-1}"
