# The CUDA backend: written with its own issue.
