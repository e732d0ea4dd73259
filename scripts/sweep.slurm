#!/bin/bash
# A sweep on a Slurm cluster: one MPI rank per task, rank 0 hands out the grid's points and writes
# the files. Submit from the checkout (ipomdpc built with MPI: cmake finds OpenMPI, see
# docs/sweeps.md):   sbatch scripts/sweep.slurm
# Resubmitting the same script after a timeout or a lost node resumes from the journal in --out.
#SBATCH --job-name=ipomdpc-sweep
#SBATCH --ntasks=32
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=sweep-%j.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
# Debian's Open MPI is built with PMIx: srun starts the ranks itself (--mpi=pmix). Where srun has
# no PMIx plugin, use `mpirun -np "$SLURM_NTASKS"` instead (it reads the allocation).
srun --mpi=pmix build/ipomdpc sweep models/victim_search.ipomdp \
  -D persist=0.5:0.95:10 -D seize_cost=0:2:9 -D victim_reward=10 \
  --solver sarsop --time-limit 30 --runs 2000 --out sweep-victim-search
