# `make workflow`: this machine's cores, resuming what an interrupted run left incomplete.
cores: 2
rerun-incomplete: true
