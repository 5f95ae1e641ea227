# The paper's claims, here: each claim's status is a judgement on its evidence rows, and
# every number of those rows is computed by `python -m tamp_ll.analysis.pages` from the
# committed job folders of the study it names.
claims:
  - claim: Offline, learned diffusion samplers beat uniform, and the mixtures are the best of them (the paper's Fig. `3`)
    status: Partly
    why: >
      Every learned diffusion sampler beats uniform at every K; the NSRT baseline does not.
      The mixtures are the cheapest at the paper's test-set size, but within one s.e. of
      generic and specialized at the largest K, and the mixture is worse than its best
      component on some domains (see the study page's per-domain table).
    evidence:
      - {kind: offline_ratio, study: study_small_eval50, sampler: mixture, k: 50}
      - {kind: offline_ratio, study: study_small_eval50, sampler: cd_mixture, k: 50}
      - {kind: offline_ratio, study: study_small_eval50, sampler: generic, k: 50}
      - {kind: offline_ratio, study: study_small_eval50, sampler: mixture, k: 500}
      - {kind: offline_ratio, study: study_small_eval50, sampler: cd_mixture, k: 500}
      - {kind: offline_ratio, study: study_small_eval50, sampler: generic, k: 500}
      - {kind: offline_ratio, study: study_small_eval50, sampler: specialized, k: 500}
      - {kind: offline_ratio, study: study_small_eval50, sampler: nsrt, k: 50}
      - {kind: offline_ratio, study: study_small_eval50, sampler: nsrt, k: 500}
  - claim: Sharing data across domains helps when data are few (cd_mixture best at the smallest K)
    status: Mixed
    why: >
      Pooled data make the mixture a little cheaper at the smallest K but hurt the generic
      model; under `features=scene` pooling helps at both K (one trial, see `study_small_scene`).
    evidence:
      - {kind: offline_ratio, study: study_small_eval50, sampler: cd_mixture, k: 50}
      - {kind: offline_ratio, study: study_small_eval50, sampler: mixture, k: 50}
      - {kind: offline_ratio, study: study_small_eval50, sampler: cd_generic, k: 50}
      - {kind: offline_ratio, study: study_small_eval50, sampler: generic, k: 50}
  - claim: Lifelong (planar), the mixture is the only method that beats uniform
    status: Does not hold as stated
    why: >
      Mixture + replay is the cheapest, but retrain, specialized + replay and finetune beat
      uniform too; generic + replay and NSRT + replay do not. At the paper's full protocol
      the stream gains far less than the same amount of data gives offline.
    evidence:
      - {kind: lifelong_ratio, study: lifelong_small, method: mixture+replay}
      - {kind: lifelong_ratio, study: lifelong_small, method: mixture+retrain}
      - {kind: lifelong_ratio, study: lifelong_small, method: specialized+replay}
      - {kind: lifelong_ratio, study: lifelong_small, method: mixture+finetune}
      - {kind: lifelong_ratio, study: lifelong_small, method: generic+replay}
      - {kind: lifelong_ratio, study: lifelong_small, method: nsrt+replay}
      - {kind: lifelong_ratio, study: lifelong_paper, method: mixture+replay}
  - claim: Finetuning forgets and does worse
    status: Does worse; forgets no more than replay does, on three seeds
    why: >
      Finetune spends more than replay over the stream. With the forgetting evaluation run for
      replay and retrain too, on the same seeds, old domains get dearer by the end under
      finetune and under replay alike, within one s.e. of each other; retrain's do not. The
      finetune runs start their old domains dearer: its models are worse right after each
      block, not only at the end.
    evidence:
      - {kind: forgetting, study: forgetting_control, method: mixture+finetune}
      - {kind: forgetting, study: forgetting_control, method: mixture+replay}
      - {kind: forgetting, study: forgetting_control, method: mixture+retrain}
      - {kind: lifelong_ratio, study: lifelong_small, method: mixture+finetune, versus: mixture+replay}
  - claim: Replay with a tenth of the epochs matches retraining
    status: Holds
    why: Replay's spend is within one s.e. of retrain's at a fraction of the gradient steps (see the study page).
    evidence:
      - {kind: lifelong_ratio, study: lifelong_small, method: mixture+replay, versus: mixture+retrain}
  - claim: Household (the paper's BEHAVIOR), the lifelong learner improves on its hand-crafted samplers
    status: Holds, on two seeds
    why: >
      The geometric mixture with replay solves more than the hand-crafted samplers at fewer
      samples, at the paper's epochs and at the short ones; the best household variant is the
      best of several tried on the same two seeds. These runs predate the rest rule of the
      household physics (`docs/household.md`, "At rest") and have not been rerun since.
    evidence:
      - {kind: lifelong_solved, study: lifelong_household_paper_epochs, method: mixture+replay}
      - {kind: lifelong_solved, study: lifelong_household_paper_epochs, method: handcrafted}
      - {kind: lifelong_ratio, study: lifelong_household_paper_epochs, method: mixture+replay, versus: handcrafted}
      - {kind: lifelong_solved, study: lifelong_household_pinned, method: "mixture@competence_plan+replay [scene]"}
      - {kind: lifelong_ratio, study: lifelong_household_pinned, method: "mixture@competence_plan+replay [scene]", versus: handcrafted}
  - claim: Lifelong (planar), generic models shared across the stream's domains serve the new object types (the paper uses the generic and uniform samplers at `0.5` each for a type it has not seen)
    status: Not at the paper's protocol, on two seeds; within one s.e. on the short stream
    why: >
      With every domain's models its own (`lifelong.model_scope=domain`, an option beside the
      paper's sharing), the paper's protocol spends less on both seeds, at well under half the
      gradient steps: a new domain's first cycle is uniform's instead of dearer, and the later
      cycles are cheaper too (see the study page's by-cycle table). The fix is partial: the
      later cycles still show no trend, and the stream stays well above what the same amount
      of data gives offline. On the short stream, with two updates of a domain's own data,
      sharing is a little cheaper, within one s.e.
    evidence:
      - {kind: lifelong_ratio, study: lifelong_paper, method: "mixture+replay [per-domain models]", versus: mixture+replay}
      - {kind: lifelong_ratio, study: lifelong_paper, method: "mixture+replay [per-domain models]"}
      - {kind: lifelong_ratio, study: lifelong_paper, method: mixture+replay}
      - {kind: lifelong_ratio, study: lifelong_small, method: "mixture+replay [per-domain models]", versus: mixture+replay}
      - {kind: lifelong_ratio, study: lifelong_small, method: "mixture+replay [per-domain models]"}
  - claim: Household, of the scene group's three changes the target-frame NavigateTo params pay, the pre-check does not (not a claim of the paper; issue `34`)
    status: Holds, on two seeds
    why: >
      Measured apart on the pinned protocol with mixture + replay: the scene features alone
      (NavigateTo in the world frame, no pre-check) spend what the `operator` features spend
      and solve a little more, within one s.e.; NavigateTo's params in the target's frame make
      the whole saving; the pre-check on top of them loses solved problems (its extra samples
      are within about one s.e.), so the group as it was (`[scene]`) credited the target frame
      with less than it gives. The best of these is no better than the best household variant
      of claim `6`, within one s.e.
    evidence:
      - {kind: lifelong_ratio, study: lifelong_household_pinned, method: "mixture+replay [scene[nav_params=world]] [no pre-check]", versus: mixture+replay}
      - {kind: lifelong_ratio, study: lifelong_household_pinned, method: "mixture+replay [scene] [no pre-check]", versus: "mixture+replay [scene[nav_params=world]] [no pre-check]"}
      - {kind: lifelong_ratio, study: lifelong_household_pinned, method: "mixture+replay [scene]", versus: "mixture+replay [scene] [no pre-check]"}
      - {kind: lifelong_solved, study: lifelong_household_pinned, method: "mixture+replay [scene[nav_params=world]] [no pre-check]"}
      - {kind: lifelong_solved, study: lifelong_household_pinned, method: "mixture+replay [scene] [no pre-check]"}
      - {kind: lifelong_solved, study: lifelong_household_pinned, method: "mixture+replay [scene]"}
      - {kind: lifelong_solved, study: lifelong_household_pinned, method: mixture+replay}
