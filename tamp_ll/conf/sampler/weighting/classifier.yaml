# Ablation: an MLP (256-256, dropout 0.5, 100 epochs, batch 32) trained on which component
# produced each valid sample of a reference run on the same problems (null: the same sampler
# with the uniform weighting) picks the component per call, by its probabilities.
_target_: tamp_ll.samplers.weighting.ClassifierWeighting
reference: null
hidden_dim: 256
dropout: 0.5
epochs: 100
batch_size: 32
learning_rate: 1.0e-3
seed: 0
