"""The names of the executors a study runs on (``studies.harness.executors``), light to import: a
command line offers them as choices before the episode code loads."""

EXECUTORS = ("local", "ray")
