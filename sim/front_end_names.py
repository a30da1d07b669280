"""The names of the perception front-ends (built by ``sim.frontends``), light to import: a command
line offers them as choices before PyBullet, torch or the trackers load."""

FRONT_ENDS = ("projected", "yolo", "kcf", "yolo_kcf")
