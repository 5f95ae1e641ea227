"""pybullet household families (BEHAVIOR-style, paper §5.2); see docs/household.md."""
