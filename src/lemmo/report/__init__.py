"""A run's folder and report: `run` (runs/<UTC time>/ with atomic writes), `plots` (F/T plots with the learned
thresholds, segmentation timeline, execution video), `html` (the static report.html)."""
