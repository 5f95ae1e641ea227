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
