# The paper's sampler features: the robot, the carried object and the operator's own objects
# (domains/planar/features.py: OperatorFeatures; household: domains/household/features.py). The default.
name: operator
