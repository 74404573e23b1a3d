"""A run's folder and report: `run` (runs/<UTC time>/ with atomic writes), `plots` (F/T plots with the learned
thresholds, segmentation timeline, execution video), `html` (the static report.html, from
`templates/report.html.j2`), `demo` (the pictures and the page of one `lemmo demo` run)."""
