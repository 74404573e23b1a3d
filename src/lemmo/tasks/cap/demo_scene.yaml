# The paper's cap demonstration: pick a cap from the table and tighten it onto the bottle.
version: 1
task: cap
description: One robot picks a cap from the table and tightens it onto the bottle.
objects:
  - {name: bottle, type: bottle, position: [0.55, 0.10, 0.0], description: the bottle standing on the table}
  - {name: cap, type: cap, role: inner, position: [0.50, -0.15, 0.0], yaw_deg: 90, description: the cap lying on the table}
physics: {seed: 0}
