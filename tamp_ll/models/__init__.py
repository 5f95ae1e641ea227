"""Learned networks (diffusion, NSRT), their fitting, and the bank that holds them."""
