# The paper's cable demonstration: mount the cable on a U clip, then on a C clip.
version: 1
task: cable
description: Two robots are mounting a cable onto several clips. The leader holds the cable and carries it to each clip; the follower joins the grasp at the clip, and both insert.
objects:
  - {name: cable, type: cable, fixture_position: [0.55, -0.35, 0.04], description: the blue curve in the view is the cable}
  - {name: clip1, type: clip, kind: U, position: [0.55, -0.15, 0.0], yaw_deg: 0, description: a U-type clip}
  - {name: clip2, type: clip, kind: C, position: [0.55, 0.10, 0.0], yaw_deg: 0, description: a C-type clip}
goal: [clip1, clip2]
physics: {seed: 0}
