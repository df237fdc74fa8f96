"""What every stage shares: :mod:`.config` (reading and validating config/config.yaml),
:mod:`.settings` (its sections as frozen dataclasses, parsed once), :mod:`.netcdf`
(self-describing, atomically written results), :mod:`.checks` (input validation),
:mod:`.progress` (progress lines of long runs), :mod:`.compare` (two results trees compared
variable by variable).
"""
