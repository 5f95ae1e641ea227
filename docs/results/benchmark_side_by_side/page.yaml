title: Side-by-side planning benchmark (`make bench`, its side-by-side section)
command: |
  python -m tamp_ll.run experiment=benchmark 'benchmark.sections=[side_by_side]' benchmark.side_by_side_baseline=false
about: >
  Uniform, the mixture, the `reuse_unchosen` mixture and the outcome-aware mixture on the same
  books bank and problems, interleaved repeats, median of three. It ran while two lifelong
  runs shared the two cores, so absolute times are inflated; ratios within it compare.
views:
  - title: The benchmark's own table
    kind: include
    command: python -m tamp_ll.run experiment=benchmark 'benchmark.sections=[side_by_side]'
    files: [benchmark.md]
  - title: Where the time goes
    kind: include
    command: python -m tamp_ll.run experiment=benchmark 'benchmark.sections=[side_by_side]'
    note: >
      From the same run's `benchmark.json`: each sampler's planning time split into drawing
      (`sampling`) and simulating (`simulation`), in seconds over the problems of the first
      repeat, and the candidate cache's reverse passes and candidates drawn.
    files: [benchmark.json]
    keys:
      - side_by_side.samplers.uniform.time_breakdown_s.sampling
      - side_by_side.samplers.uniform.time_breakdown_s.simulation
      - side_by_side.samplers.mixture.time_breakdown_s.sampling
      - side_by_side.samplers.mixture.time_breakdown_s.simulation
      - side_by_side.samplers.mixture_reuse.time_breakdown_s.sampling
      - side_by_side.samplers.mixture_reuse.time_breakdown_s.simulation
      - side_by_side.samplers.mixture.candidate_cache.reverse_passes
      - side_by_side.samplers.mixture_reuse.candidate_cache.reverse_passes
      - side_by_side.samplers.mixture.candidate_cache.candidates_drawn
      - side_by_side.samplers.mixture_reuse.candidate_cache.candidates_drawn
