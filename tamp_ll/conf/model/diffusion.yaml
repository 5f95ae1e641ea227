# Diffusion sampler hyperparameters (DESIGN.md §6, paper appendix A).
hidden_dim: 256             # MLP width, shared by the noise and aux heads
num_hidden_layers: 2
num_diffusion_steps: 100    # T
cosine_s: 0.008             # cosine schedule offset
beta_min: 1.0e-4            # betas clipped to [beta_min, beta_max]
beta_max: 0.9999
learning_rate: 1.0e-3       # Adam, PyTorch defaults otherwise
batch_size: 512             # one batch when there are fewer records
epochs: 1000                # a fit from scratch
replay_epochs: 100          # a replay update (for the lifelong stream, not built yet)
aux_loss_weight: 1.0        # loss = noise MSE + aux_loss_weight * aux MSE
time_embedding_dim: null    # null: the feature dimension (at least 8)
candidate_batch_size: 25    # one reverse pass draws this many candidates per (model, x)
