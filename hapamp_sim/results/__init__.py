"""Results: the signals container, analysis, report and figures, the run folder."""
