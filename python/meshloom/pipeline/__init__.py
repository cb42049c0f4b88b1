"""End-to-end runs that compose the areas: TOML job files of structured blocks (jobs) and their
files (job_files), structured grids to files (grid_files), the airfoil and cascade grids with their
reports and pictures (airfoil_run, cascade_run), the image-to-surface vessel workflow (vessel_surface) and
its files (vessel_run), a segmentation with loop removal and its report (segment_run), the demo
(demo) and the comparison figures of example cases (case_figures). The command line calls these;
the areas never import this package."""
