# Defaults of workflow/Snakefile; override with --config key=value.

# statistics profile: quick or paper (the same as `make figures PROFILE=...`)
profile: paper
# a (run, alpha) job is split into shards of about this many collisions (at most one per trajectory)
shard_collisions: 2.0e+8
# threads of one simulate or reduce job (capped by its trajectories and by --cores)
max_threads: 8
# per thread, N = 500-2000, measured with `simulate --threads 1` on a 2-core host (portable
# build); a shard's runtime request is its collisions at this rate times runtime_safety
collisions_per_s:
  edmd: 2.9e+5
  dsmc: 3.3e+6
runtime_safety: 3
# a shard's memory request: 200 MB plus this per thread and per 1000 particles (22 MB seen at N = 500)
mem_mb_per_thread_per_1000_particles: 50
# also render and check the report (paper/build/index.html)
paper: true
