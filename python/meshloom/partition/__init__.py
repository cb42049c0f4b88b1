"""Connectivity tables, reordering and partitioning of unstructured meshes for parallel solvers.
Not built yet: this package is where that work lands (issue 17)."""
