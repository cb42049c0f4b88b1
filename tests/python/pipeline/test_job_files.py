"""The files of a TOML job (pipeline/job_files.py): where they go and what is written."""
from importlib import resources

import pytest

import meshloom
from meshloom import io
from meshloom.pipeline.job_files import job_grid_file, write_job
from meshloom.pipeline.jobs import load_job, run_job

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def channel():
    job_file = resources.files("meshloom") / "data" / "jobs" / "channel.toml"
    with resources.as_file(job_file) as path:
        job = load_job(path)
    return job, run_job(job)


def test_the_output_table_names_the_grid_file(tmp_path, channel):
    job, _ = channel
    assert job_grid_file(job) == job.folder / "channel.x"
    assert job_grid_file(job, tmp_path) == tmp_path / "channel.x"
    bare = tmp_path / "bare.toml"
    bare.write_text("[[block]]\nmethod='example'\nexample='triangle'\n")
    assert job_grid_file(load_job(bare), tmp_path / "out") == tmp_path / "out" / "bare.x"  # the job file's name


def test_write_job_writes_grid_quality_report_and_the_jobs_picture(tmp_path, channel):
    job, grid = channel
    said = []
    run = write_job(grid, job, "plot3d-ascii", folder=tmp_path, say=said.append)
    assert run.grid_file == tmp_path / "channel.x" and run.report_file == tmp_path / "channel-quality.txt"
    assert [b.points.shape for b in io.read_plot3d(run.grid_file)] == [(61, 41, 2), (31, 41, 2)]
    report = run.report_file.read_text()
    assert report.startswith("# quality of channel.x") and "block 'bump'" in report and "max gap" in report
    assert run.pictures == [tmp_path / "channel.png"] and run.pictures[0].read_bytes()[:8] == PNG  # [output] plot
    assert said == [f"wrote {run.grid_file} (2 block(s), 1 connection(s)) and {run.report_file}",
                    f"wrote {tmp_path / 'channel.png'}"]


def test_a_picture_given_replaces_the_jobs_and_the_report_stays_in_the_folder(tmp_path, channel):
    job, grid = channel
    moved = load_job(job.source)
    moved.output = dict(moved.output, file="deep/grid.vtm")
    run = write_job(grid, moved, "vtm", folder=tmp_path, plot=tmp_path / "pics.png")
    assert run.grid_file == tmp_path / "deep" / "grid.vtm" and len(io.read_grid(run.grid_file)) == 2
    assert run.report_file == tmp_path / "grid-quality.txt"  # in the folder, not beside the grid
    assert run.pictures == [tmp_path / "pics.png"] and not (tmp_path / "channel.png").exists()


def test_a_job_of_several_blocks_is_not_one_vts(tmp_path, channel):
    job, grid = channel
    with pytest.raises(meshloom.InputError, match=".vts holds one block, the job has 2: use vtm"):
        write_job(grid, job, "vts", folder=tmp_path)
    assert not (tmp_path / "channel.x").exists()
