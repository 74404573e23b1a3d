# The peg demonstration: a peg into a tight round hole (searched for first), then a peg into a loose square hole.
version: 1
task: peg
description: One robot picks pegs from a tray and inserts each into its hole in the board, in order.
objects:
  - {name: hole1, type: hole, kind: tight, shape: round, peg: peg1, position: [0.59, -0.04, 0.0], description: the tight round hole}
  - {name: hole2, type: hole, kind: loose, shape: square, peg: peg2, position: [0.59, 0.08, 0.0], description: the loose square hole}
  - {name: peg1, type: peg, shape: round, length_m: 0.05, position: [0.42, -0.06, 0.0], description: the round peg in the tray}
  - {name: peg2, type: peg, shape: square, length_m: 0.05, position: [0.42, 0.06, 0.0], description: the square peg in the tray}
physics: {seed: 0}
