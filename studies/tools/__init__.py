"""The diagnostics: command lines that explain a study's results or build what the studies stand on
(``chasebench why-lost``, ``python -m studies.tools.why_lost``, one per module).

- ``why_lost``: why episodes were lost (the target left the view, or perception missed it);
- ``reward_breakdown``: each controller's return and reward terms under the training reward;
- ``action_table``: what the 13 discrete actions cost a controller;
- ``calibrate_sensing``: the projected perception's error model fitted to the real detector;
- ``identify_autopilot``: the autopilot's velocity loops fitted to simulated step responses;
- ``make_dataset``: the detector's rendered training and test sets;
- ``evaluate_detector``: detector weights on held-out sets.
"""
