# NSRT baseline (Chitnis et al. 2022): Gaussian regressor + rejection classifier per typed operator.
hidden_dim: 256
num_hidden_layers: 2
learning_rate: 1.0e-3
batch_size: 512
regressor_epochs: 1000
classifier_epochs: 300
max_rejection_tries: 100
max_negatives_per_positive: 4   # failed samples kept per success, drawn at random
min_log_variance: -10.0
