# Snakemake on a Slurm cluster (snakemake-executor-plugin-slurm): every job is an sbatch job,
# sized by the Snakefile (threads -> cpus-per-task, mem_mb, runtime in minutes).
# For your cluster, add its partition and account here (or pass --default-resources), e.g.
#   default-resources:
#     slurm_partition: "standard"
#     slurm_account: "my-project"
# Without them Slurm's default partition and your default account are used. Set the workflow's
# max_threads (workflow/config.yaml) to at most the cores of one node.
executor: slurm
jobs: 100
rerun-incomplete: true
# the shared file system may show a job's outputs to this host a little later
latency-wait: 60
# keep every job's Slurm log in .snakemake/slurm_logs/ (the plugin's clean-up of successful
# jobs' logs also removes their emptied directories while later jobs still write there)
slurm-keep-successful-logs: true
