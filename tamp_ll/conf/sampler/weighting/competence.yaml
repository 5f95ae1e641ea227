# Issue 16: each component weighed by its measured success on the planner's own outcomes
# (Beta-Bernoulli per domain, typed operator and component; samplers/competence.py).
_target_: tamp_ll.samplers.competence.CompetenceWeighting
outcome: pass              # pass (the step passed) | plan (ended in the returned plan) | mix (half each)
rule: thompson             # thompson (rates drawn with the planner's generator) | ucb (mean + ucb_scale sd)
floor: 0.05                # every component's least share
base_floor: 0.2            # the base's least share until a component's mean beats the base's
prior: [1.0, 1.0]          # Beta(alpha, beta) before any evidence
ucb_scale: 1.0
combine_geometric: false   # true: the mass above the floors split by rate x the geometric weight
at_update: keep            # a model update: reset | decay | keep the evidence of the models it changed
decay: 0.5                 # at_update=decay: evidence x this
merge_every: 10            # problems per chunk: planned from the evidence at the chunk's start
count_cost: true           # a call of c samples counts c trials (hand-crafted internal tries fail)
