"""Linear models of the tracking loops (python-control): what explains a controller's results."""
