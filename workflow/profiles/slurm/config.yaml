# Snakemake profile for a SLURM cluster, through Snakemake's SLURM executor plugin.
# The plugin (snakemake-executor-plugin-slurm) is in environment.lock, so `make setup`
# installs it; then, from the repository root on the cluster's login node:
#     snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
# Each GA run and study arm is one SLURM job; the learning-test jobs (half a minute each
# at the paper scale) go ten to one SLURM job (group "learn", below). A job runs its lives
# on threads (`--threads`), and asks for up to 4 CPUs (the rule's `threads:`, which the
# plugin passes as --cpus-per-task; see workflow/rules/resources.smk). Lower that with
# `max-threads: N` here. Its memory (--mem) is the rule's `mem_mb`, else the default
# below. Its wall-time request comes from the rule (three times an estimate from the
# config and the threads, at least 10 minutes). The longest jobs are submitted first (the
# rules' `priority:`). Fill in your account and partition below (or drop the lines your
# cluster does not need).
# Not tried here: our machines have no SLURM (see the README).
executor: slurm
jobs: 60
latency-wait: 60
retries: 1
printshellcmds: true
# ten learning-test jobs to a SLURM job, side by side on one thread each: 5 submissions of
# 10 CPUs instead of 50 of 5 (a group job asks for the sum of the CPUs and memory of the
# jobs it runs at once, and the longest runtime)
group-components:
  - learn=10
# A rule that asks for all the cores Snakemake was given (threads: 1024) would ask SLURM
# for 1024 CPUs: the step's timing (`tdcbim bench`, 1 and 2 threads) gets 2. A sweep
# point's rules are sweep_<point>_<rule> (docs/cluster.md), each job its own SLURM job.
set-threads:
  - learn=1
  - study_bench=2
default-resources:
  slurm_account: "YOUR_ACCOUNT"
  slurm_partition: "YOUR_PARTITION"
  mem_mb: 1000
  runtime: 30
