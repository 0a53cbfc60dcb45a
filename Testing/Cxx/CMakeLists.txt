# VTK-level tests (added below)
