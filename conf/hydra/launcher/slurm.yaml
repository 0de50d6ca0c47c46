# @package hydra.launcher
# SLURM preset for the study's sweeps (hydra-submitit-launcher). Needs a shared file system for the repository,
# outputs/ (job directories and the result cache). Use: python -m pipeline.matrix launcher=slurm
# or python -m pipeline.simulate -m hydra/launcher=slurm k_joint=soft,stiff ...
defaults:
  - submitit_slurm
timeout_min: 20          # a job's start; the cells sweeper adds hydra.sweeper.minutes_per_cell (1) for every cell
                         # of its chunk (one sled run takes seconds: room for a slow node)
cpus_per_task: 1
tasks_per_node: 1
mem_gb: 2
nodes: 1
array_parallelism: 64
partition: ${oc.env:SLURM_PARTITION,null}
account: ${oc.env:SLURM_ACCOUNT,null}
