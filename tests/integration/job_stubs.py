"""Stubs of the design job's stages for tests that check another part of the job."""


def no_studies(monkeypatch) -> None:
    """The job's studies replaced by their "not computed" outcome (each study None, as when
    it fails) and no (m, S) map in a second process: for tests of the NLPs, the comparison
    rows or a failure elsewhere; the default design job (test_design.py) runs them in full."""
    from limstab.design import job

    monkeypatch.setattr(job, "start_map", lambda case, parallel, say: (None, lambda: None))
    monkeypatch.setattr(job, "run_studies", lambda case, bodies, say, map_result, failures: {
        "mass": None, "centre": None, "map": None})
