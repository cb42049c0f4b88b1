"""End-to-end runs that compose the areas: TOML job files of structured blocks (jobs), the demo
(demo), the image-to-surface vessel workflow (vessel), the comparison figures of example cases
(case_figures). The command line calls these; the areas never import this package."""
