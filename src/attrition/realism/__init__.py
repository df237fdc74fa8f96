"""The realism stage: does D survive a physical contact (:mod:`attrition.realism.contact`)?"""
